"""Provenance sidecars, Parquet metadata, verification, chains and ``kat provenance``."""

from __future__ import annotations

import argparse
import json
import subprocess
from datetime import datetime
from pathlib import Path

import pandas as pd
import pytest

import kat
from kat.audit import provenance as prov
from kat.audit.verify import check_artifact
from kat.cli import add_provenance_parser
from kat.code_hash import source_hash
from kat.io import atomic_path, read_parquet_metadata, write_parquet

RUN_CELLS = [{"method": "neat", "task": "3v2", "seed": 1}, {"method": "neat", "task": "3v2", "seed": 2}]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A workflow working directory outside any git checkout."""
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def git(repo, *args):
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false", *args],
                   cwd=repo, check=True, capture_output=True)


def write_run(cell: dict, inputs: list[str]) -> str:
    out = "results/runs/seed~{seed}/progress.parquet".format(**cell)
    with prov.record(out, "ne_source", cell, {"generations": 3, "seed": cell["seed"]}, inputs) as stable:
        write_parquet(pd.DataFrame({"gen": [0, 1, 2], "fitness": [cell["seed"], 2.0, 3.0]}), out, stable)
    return out


def build_study() -> dict[str, str]:
    """config -> two runs -> aggregate -> table, all relative to the current directory."""
    cfg = "config.yaml"
    with open(cfg, "w") as handle:
        handle.write("generations: 3\n")
    runs = [write_run(cell, [cfg]) for cell in RUN_CELLS]
    agg = "results/aggregate/progress.parquet"
    with prov.record(agg, "aggregate", {}, {"kind": "progress"}, runs) as stable:
        write_parquet(pd.concat([pd.read_parquet(r) for r in runs]), agg, stable)
    table = "results/tables/final.csv"
    with prov.record(table, "table", {}, {"table": "final"}, [agg]), atomic_path(table) as tmp:
        pd.read_parquet(agg).groupby("gen").mean().to_csv(tmp)
    return {"config": cfg, "runs": runs, "aggregate": agg, "table": table}


def test_sidecar_holds_every_required_field(workdir):
    paths = build_study()
    run = paths["runs"][0]
    side = json.loads(prov.sidecar_path(run).read_text())
    assert prov.sidecar_path(run).name == "progress.parquet.prov.json"
    assert side["rule"] == "ne_source" and side["cell"] == RUN_CELLS[0]
    assert side["config"] == {"generations": 3, "seed": 1}
    assert side["kat_version"] == kat.__version__ and side["kat_source_sha256"] == source_hash()
    assert (side["git_commit"], side["git_dirty"]) == prov.code_git_state()  # kat's checkout, not the cwd
    assert set(side["packages"]) == set(prov.PACKAGES) and side["packages"]["pandas"] == pd.__version__
    assert side["inputs"] == [{"path": "config.yaml", "sha256": prov.sha256_file("config.yaml")}]
    assert side["output"] == run and side["output_sha256"] == prov.sha256_file(run)
    start, end = datetime.fromisoformat(side["start"]), datetime.fromisoformat(side["end"])
    assert start.utcoffset().total_seconds() == 0 and start <= end
    assert side["host"]
    # the Parquet schema metadata is exactly the stable part
    volatile = {"output", "output_sha256", "start", "end", "host"}
    assert read_parquet_metadata(run) == {k: v for k, v in side.items() if k not in volatile}


def test_parquet_is_byte_identical_across_reruns_at_different_times(workdir, monkeypatch):
    build_study()
    clock = iter([1000.0, 1001.0, 5000.0, 5002.0])
    monkeypatch.setattr(prov.time, "time", lambda: next(clock))
    run = write_run(RUN_CELLS[0], ["config.yaml"])
    first, first_side = Path(run).read_bytes(), json.loads(prov.sidecar_path(run).read_text())
    write_run(RUN_CELLS[0], ["config.yaml"])
    second_side = json.loads(prov.sidecar_path(run).read_text())
    assert Path(run).read_bytes() == first
    assert first_side["start"] != second_side["start"] and first_side["end"].startswith("1970-01-01T00:16:41")


def test_git_state_reads_the_checkout_holding_a_directory(workdir):
    git(workdir, "init", "-q")
    (workdir / "code.py").write_text("x = 1\n")
    git(workdir, "add", "code.py")
    git(workdir, "commit", "-q", "-m", "first")
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=workdir, capture_output=True, text=True).stdout
    assert prov.git_state(workdir) == (head.strip(), False)
    (workdir / "code.py").write_text("x = 2\n")
    assert prov.git_state(workdir) == (head.strip(), True)
    assert prov.git_state(workdir.parent)[0] is None  # outside the checkout


def test_the_commit_recorded_is_the_codes_wherever_the_working_directory_is(workdir):
    """A workflow run with ``-d`` outside the repository (or in another one) still names the commit of
    the kat that ran, as the claims report does (the Snakefile's checkout)."""
    git(workdir, "init", "-q")
    (workdir / "other.py").write_text("y = 1\n")
    git(workdir, "add", "other.py")
    git(workdir, "commit", "-q", "-m", "another repository")
    record = prov.stable_record("r", {}, {}, [])
    assert (record["git_commit"], record["git_dirty"]) == prov.code_git_state()
    assert record["git_commit"] != prov.git_state(workdir)[0]
    assert prov.code_git_state() == prov.git_state(Path(kat.__file__).resolve().parent)


def test_no_sidecar_when_the_body_raises(workdir):
    out = workdir / "x.parquet"
    with pytest.raises(RuntimeError), prov.record(out, "r", {}, {}, []):
        out.write_text("half")
        raise RuntimeError("job failed")
    assert not prov.sidecar_path(out).exists()


def test_verify_detects_changed_input_changed_output_and_missing_files(workdir):
    paths = build_study()
    agg, runs = paths["aggregate"], paths["runs"]
    assert check_artifact(agg) == [] and check_artifact(paths["table"]) == []
    write_parquet(pd.DataFrame({"gen": [9]}), runs[0])  # an input changes
    assert [(f.kind, f.path) for f in check_artifact(agg)] == [("stale_input", agg)]
    assert runs[0] in check_artifact(agg)[0].detail
    with open(agg, "ab") as handle:  # the output changes
        handle.write(b"junk")
    assert "altered" in {f.kind for f in check_artifact(agg)}
    (workdir / runs[1]).unlink()
    assert ("missing", runs[1]) in {(f.kind, f.path) for f in check_artifact(agg)}
    assert [f.kind for f in check_artifact("config.yaml")] == ["no_sidecar"]
    assert [f.kind for f in check_artifact("nowhere.parquet")] == ["missing"]


def test_chain_follows_two_levels_to_every_run_and_seed(workdir):
    paths = build_study()
    tree = prov.chain(paths["table"])
    assert tree.rule == "table" and tree.flags == []
    (agg,) = tree.inputs
    assert agg.path == paths["aggregate"] and agg.rule == "aggregate"
    assert [(r.path, r.rule, r.seed, r.cell["method"]) for r in agg.inputs] == [
        (paths["runs"][0], "ne_source", 1, "neat"), (paths["runs"][1], "ne_source", 2, "neat")]
    assert [leaf.path for r in agg.inputs for leaf in r.inputs] == ["config.yaml", "config.yaml"]
    assert all(n.flags == [] for n in tree.walk())
    summary = prov.summary(tree)
    assert summary["runs"] == 2 and summary["seeds"] == [1, 2] and summary["problems"] == 0
    assert summary["commits"] == [code_commit_label()] and summary["configs"] == 4


def code_commit_label() -> str:
    """How the tree names the commit of the kat that runs these tests."""
    commit, dirty = prov.code_git_state()
    return "no git" if commit is None else commit[:10] + ("+dirty" if dirty else "")


def test_chain_resolves_recorded_paths_against_root(workdir, monkeypatch):
    paths = build_study()
    monkeypatch.chdir(workdir.parent)
    tree = prov.chain(workdir / paths["table"], root=workdir)
    assert len(list(tree.walk())) == 6 and prov.problems_of(tree) == []
    assert prov.problems_of(prov.chain(workdir / paths["table"]))  # wrong root: inputs missing


def run_cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="kat")
    add_provenance_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["provenance", *argv])
    return args.func(args)


def test_cli_prints_the_tree_and_exits_1_on_a_mismatch(workdir, capsys):
    paths = build_study()
    assert run_cli([paths["table"]]) == 0
    text = capsys.readouterr().out
    for part in [paths["aggregate"], *paths["runs"], "rule ne_source", "seed 1", "seed 2", "method=neat",
                 f"commit {code_commit_label()}", "2 runs; seeds 1, 2", "0 problems"]:
        assert part in text
    assert run_cli([paths["table"], "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["summary"]["seeds"] == [1, 2] and data["tree"]["inputs"][0]["rule"] == "aggregate"

    write_parquet(pd.DataFrame({"gen": [9]}), paths["runs"][1])
    assert run_cli([paths["table"], "--root", str(workdir)]) == 1
    line = next(x for x in capsys.readouterr().out.splitlines() if paths["runs"][1] in x)
    assert "[HASH MISMATCH]" in line
    (workdir / paths["runs"][0]).unlink()
    assert run_cli([paths["table"]]) == 1
    assert "[MISSING]" in capsys.readouterr().out
    assert run_cli(["config.yaml"]) == 1
    assert "[NO SIDECAR]" in capsys.readouterr().out
