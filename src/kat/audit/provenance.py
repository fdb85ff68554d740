"""Provenance of workflow artifacts: a JSON sidecar beside every artifact, and the chain back.

Every artifact ``X`` gets ``X.prov.json``: the *stable record* (rule, cell coordinates, config slice,
kat version and source hash, git commit and dirty flag, key package versions, sha256 of every input)
plus the *volatile* fields (``output_sha256``, ``start``/``end`` in ISO-8601 UTC, ``host``). Parquet
artifacts also carry the stable record in their schema metadata, so a rerun of the same code on the same
inputs writes byte-identical files.

The git commit and dirty flag are in the stable record on purpose: they are the same for every rerun
from the same checkout state, and a Parquet file that travels without its sidecar should still name the
code that made it. The cost: rerunning after a commit (even one that touches only docs) changes the
bytes of the rerun artifacts, which is honest, since they now come from different code.

Paths in records are as the workflow gave them, i.e. relative to the workflow's working directory (or
absolute); :func:`chain` resolves them against ``root`` (default: the current
directory). The git state is that of the checkout the running kat package was imported from (the code
that made the artifact), wherever the workflow's working directory is (``snakemake -d``); a kat installed
from a wheel records none, and its source hash still names the code.
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import subprocess
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path

import kat
from kat.code_hash import source_hash
from kat.io import atomic_path

SIDECAR_SUFFIX = ".prov.json"
FORMAT = "kat-provenance/1"
PACKAGES = ("numpy", "numba", "llvmlite", "neat-python", "scipy", "pandas", "pyarrow", "snakemake",
            "seaborn", "matplotlib")

PathLike = str | os.PathLike


def sidecar_path(artifact: PathLike) -> Path:
    """``x.parquet`` -> ``x.parquet.prov.json``."""
    artifact = Path(artifact)
    return artifact.with_name(artifact.name + SIDECAR_SUFFIX)


def sha256_file(path: PathLike) -> str:
    """sha256 of a file's bytes; for a directory, over the sorted relative paths and hashes of its files."""
    path = Path(path)
    digest = hashlib.sha256()
    if path.is_dir():
        for item in sorted(p for p in path.rglob("*") if p.is_file()):
            digest.update(f"{item.relative_to(path).as_posix()}\0{sha256_file(item)}\0".encode())
        return digest.hexdigest()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


class HashCache:
    """sha256 of each file (:func:`sha256_file`), computed at most once per resolved path."""

    def __init__(self) -> None:
        self._seen: dict[Path, str] = {}

    def __call__(self, path: PathLike) -> str:
        key = Path(path).resolve()
        if key not in self._seen:
            self._seen[key] = sha256_file(path)
        return self._seen[key]


def git_state(directory: PathLike | None = None) -> tuple[str | None, bool | None]:
    """(HEAD commit, dirty) of the checkout containing ``directory``; (None, None) outside git."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=directory, capture_output=True, text=True,
                              check=True).stdout
    try:
        commit = git("rev-parse", "HEAD").strip()
        return commit, bool(git("status", "--porcelain").strip())
    except (OSError, subprocess.CalledProcessError):
        return None, None


def code_git_state() -> tuple[str | None, bool | None]:
    """(HEAD commit, dirty) of the checkout holding the imported kat package; (None, None) outside git."""
    return git_state(Path(kat.__file__).resolve().parent)


def package_versions() -> dict[str, str | None]:
    """Installed versions of the key packages (None when one is not installed)."""
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def _canonical(value):
    """``value`` as it reads back from JSON (tuples -> lists, Paths -> str; key order kept)."""
    return json.loads(json.dumps(value, default=str))


def config_digest(config: dict) -> str:
    """Short sha256 of a config slice's canonical JSON, to tell configs apart at a glance."""
    return hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()[:12]


def stable_record(rule: str, cell: dict, config: dict, inputs: list[PathLike], *,
                  root: PathLike | None = None, code: str | None = None) -> dict:
    """The part of the provenance that does not change between reruns of the same checkout on the same
    inputs; input paths are recorded as given and hashed relative to ``root`` (default: cwd). ``code``:
    the sha256 of the code the outputs depend on (a workflow rule's ``kat_source`` param, the kat
    modules its script imports; default: every module of the package)."""
    base = Path(root) if root is not None else Path.cwd()
    commit, dirty = code_git_state()
    return _canonical({
        "format": FORMAT,
        "rule": rule,
        "cell": cell,
        "config": config,
        "kat_version": kat.__version__,
        "kat_source_sha256": code or source_hash(),
        "git_commit": commit,
        "git_dirty": dirty,
        "packages": package_versions(),
        "inputs": [{"path": str(p), "sha256": sha256_file(base / p)} for p in inputs],
    })


def _iso(timestamp: float) -> str:
    return datetime.fromtimestamp(timestamp, UTC).isoformat(timespec="milliseconds")


def write_sidecar(output: PathLike, stable: dict, start: float, end: float) -> Path:
    """Write ``<output>.prov.json`` atomically: ``stable`` plus the output's hash, times and host.
    Call it only once ``output`` is complete."""
    record = {**stable, "output": str(output), "output_sha256": sha256_file(output),
              "start": _iso(start), "end": _iso(end), "host": socket.gethostname()}
    target = sidecar_path(output)
    with atomic_path(target) as tmp:
        tmp.write_text(json.dumps(record, indent=2) + "\n")
    return target


@contextmanager
def record(output: PathLike, rule: str, cell: dict, config: dict, inputs: list[PathLike], *,
           root: PathLike | None = None) -> Iterator[dict]:
    """Time the body, which writes ``output`` (using the yielded stable record as Parquet metadata), then
    write the sidecar; if the body raises, no sidecar is written."""
    start = time.time()
    stable = stable_record(rule, cell, config, inputs, root=root)
    yield stable
    write_sidecar(output, stable, start, time.time())


def read_sidecar(artifact: PathLike) -> dict | None:
    """The sidecar record of ``artifact`` (None if it has none)."""
    path = sidecar_path(artifact)
    return json.loads(path.read_text()) if path.is_file() else None


@dataclass
class Node:
    """One artifact in a provenance chain. ``flags`` holds ``missing`` / ``hash mismatch`` (its current
    bytes differ from what its consumer or its own sidecar recorded) / ``no sidecar`` (top only) /
    ``cycle``; inputs without a sidecar (raw files) are leaves with ``rule`` None."""

    path: str
    rule: str | None = None
    cell: dict = field(default_factory=dict)
    seed: int | None = None
    config: dict = field(default_factory=dict)
    config_digest: str | None = None
    commit: str | None = None
    dirty: bool | None = None
    flags: list[str] = field(default_factory=list)
    inputs: list[Node] = field(default_factory=list)

    def walk(self) -> Iterator[Node]:
        yield self
        for child in self.inputs:
            yield from child.walk()


def chain(path: PathLike, root: PathLike | None = None) -> Node:
    """The provenance tree of ``path``: its sidecar, then each recorded input (resolved against ``root``,
    default cwd), expanded recursively when it has a sidecar itself."""
    base = Path(root) if root is not None else Path.cwd()
    current_hash = HashCache()

    def build(shown: str, file: Path, expected: str | None, ancestors: frozenset[Path]) -> Node:
        node = Node(shown)
        if not file.exists():
            node.flags.append("missing")
            return node
        actual = current_hash(file)
        prov = read_sidecar(file)
        if expected is not None and actual != expected:
            node.flags.append("hash mismatch")
        if prov is None:
            if expected is None:
                node.flags.append("no sidecar")
            return node
        if actual != prov.get("output_sha256") and "hash mismatch" not in node.flags:
            node.flags.append("hash mismatch")
        node.rule, node.cell, node.config = prov.get("rule"), prov.get("cell") or {}, prov.get("config") or {}
        node.seed = node.cell.get("seed", node.config.get("seed"))
        node.config_digest = config_digest(node.config)
        node.commit, node.dirty = prov.get("git_commit"), prov.get("git_dirty")
        key = file.resolve()
        if key in ancestors:
            node.flags.append("cycle")
            return node
        for item in prov.get("inputs", []):
            node.inputs.append(build(item["path"], base / item["path"], item["sha256"], ancestors | {key}))
        return node

    return build(str(path), Path(path), None, frozenset())


def problems_of(tree: Node) -> list[Node]:
    """The nodes of ``tree`` flagged missing, hash mismatch or no sidecar."""
    return [n for n in tree.walk() if {"missing", "hash mismatch", "no sidecar"} & set(n.flags)]


def summary(tree: Node) -> dict:
    """Counts over the tree: distinct runs (artifacts with a seed), seeds, commits, configs, problems."""
    nodes = [n for n in tree.walk() if n.rule is not None]
    runs = {n.path for n in nodes if n.seed is not None}
    return {
        "artifacts": len({n.path for n in nodes}),
        "runs": len(runs),
        "seeds": sorted({n.seed for n in nodes if n.seed is not None}, key=str),
        "commits": sorted({_commit_label(n) for n in nodes}),
        "configs": len({n.config_digest for n in nodes}),
        "problems": len(problems_of(tree)),
    }


def _commit_label(node: Node) -> str:
    if node.commit is None:
        return "no git"
    return node.commit[:10] + ("+dirty" if node.dirty else "")


def _describe(node: Node) -> str:
    parts = [node.path]
    if node.rule is not None:
        parts.append(f"rule {node.rule}")
        coords = {k: v for k, v in node.cell.items() if k != "seed"}
        if coords:
            parts.append(" ".join(f"{k}={v}" for k, v in coords.items()))
        if node.seed is not None:
            parts.append(f"seed {node.seed}")
        keys = ",".join(sorted(node.config)) or "-"
        parts.append(f"config {node.config_digest} ({keys})")
        parts.append(f"commit {_commit_label(node)}")
    line = "  ".join(parts)
    return line + "".join(f"  [{flag.upper()}]" for flag in node.flags)


def format_tree(tree: Node) -> str:
    """The tree as indented lines, followed by a summary line."""
    lines: list[str] = []

    def emit(node: Node, depth: int) -> None:
        lines.append("  " * depth + ("<- " if depth else "") + _describe(node))
        for child in node.inputs:
            emit(child, depth + 1)

    emit(tree, 0)
    s = summary(tree)
    seeds, commits = ", ".join(map(str, s["seeds"])) or "-", ", ".join(s["commits"]) or "-"
    lines.append(f"{s['artifacts']} artifacts from {s['runs']} runs; seeds {seeds};"
                 f" {len(s['commits'])} commits ({commits}); {s['configs']} configs;"
                 f" {s['problems']} problems")
    return "\n".join(lines)


def record_outputs(outputs: list[PathLike], rule: str, cell: dict, config: dict, inputs: list[PathLike],
                   start: float, end: float, *, root: PathLike | None = None,
                   code: str | None = None) -> list[Path]:
    """Sidecars for every output of a finished job (one stable record shared by all of them)."""
    stable = stable_record(rule, cell, config, list(inputs), root=root, code=code)
    return [write_sidecar(out, stable, start, end) for out in outputs]
