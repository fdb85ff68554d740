"""Per-stage code hashes: what a workflow rule's outputs depend on within kat.

Snakemake sees a rule's own code, not the package its script imports. So each rule passes as a param
the hash of the kat modules its script imports, transitively: editing ``analysis/figures.py`` reruns
the analysis jobs only, editing the simulator reruns every job, and a run's checkpoint survives edits
of code the run does not import. The imports are read statically (``ast``), never executed, so building
the DAG imports nothing heavy. Every import counts, also those inside functions (lazy imports), and
importing ``kat.a.b`` counts ``kat`` and ``kat.a`` too (their ``__init__`` runs first).
"""

from __future__ import annotations

import ast
import hashlib
from collections.abc import Iterable
from functools import cache
from pathlib import Path

PACKAGE = "kat"
PACKAGE_DIR = Path(__file__).resolve().parent


def module_file(name: str, root: Path = PACKAGE_DIR) -> Path | None:
    """The source file of module ``name`` (``kat.x.y``) under the package ``root``, or None when
    ``name`` is not a kat module (another package, or an attribute such as ``kat.sim.SimParams``)."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = root.joinpath(*parts[1:])
    for candidate in (base / "__init__.py", base.with_suffix(".py")):
        if candidate.is_file():
            return candidate
    return None


def _package_of(path: Path, root: Path) -> list[str]:
    """The dotted package that holds ``path`` (for resolving relative imports)."""
    return [PACKAGE, *path.relative_to(root).parent.parts]


def imported_names(path: Path, root: Path = PACKAGE_DIR) -> set[str]:
    """Every dotted name ``path`` imports (``import a.b``, ``from a import b`` gives ``a`` and ``a.b``),
    relative imports resolved when ``path`` lies in the package."""
    tree = ast.parse(path.read_bytes(), str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if not path.resolve().is_relative_to(root):
                    continue
                package = _package_of(path.resolve(), root)
                package = package[: len(package) - node.level + 1]
                base = ".".join(package + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def _direct(path: Path, root: Path) -> frozenset[str]:
    stat = path.stat()
    return _direct_cached(path, root, stat.st_mtime_ns, stat.st_size)


@cache
def _direct_cached(path: Path, root: Path, mtime_ns: int, size: int) -> frozenset[str]:
    """The kat modules ``path`` imports itself (cached per file version)."""
    found = set()
    for name in imported_names(path, root):
        parts = name.split(".")
        # importing kat.a.b runs kat/__init__.py and kat/a/__init__.py first
        for i in range(1, len(parts) + 1):
            if module_file(".".join(parts[:i]), root) is not None:
                found.add(".".join(parts[:i]))
    return frozenset(found)


def closure(entries: Iterable[str | Path], root: Path = PACKAGE_DIR) -> list[str]:
    """The kat modules that the files or modules ``entries`` import, transitively (sorted names; a
    module entry is included itself, a script file is not)."""
    todo: list[Path] = []
    seen: set[str] = set()
    for entry in entries:
        if isinstance(entry, str) and not entry.endswith(".py"):
            seen.add(entry)
            file = module_file(entry, root)
            if file is None:
                raise ValueError(f"{entry} is not a module of {PACKAGE}")
            todo.append(file)
        else:
            todo.append(Path(entry))
    while todo:
        for name in _direct(todo.pop().resolve(), root):
            if name not in seen:
                seen.add(name)
                todo.append(module_file(name, root))
    return sorted(seen)


def code_hash(entries: Iterable[str | Path], root: Path = PACKAGE_DIR) -> str:
    """sha256 over the relative paths and bytes of :func:`closure` (``entries``): the code a rule's
    outputs, or a run's checkpoint, depend on."""
    digest = hashlib.sha256()
    for name in closure(entries, root):
        file = module_file(name, root)
        digest.update(file.relative_to(root).as_posix().encode() + b"\0")
        digest.update(file.read_bytes() + b"\0")
    return digest.hexdigest()
