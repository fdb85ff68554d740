"""Per-stage code hashes: which kat modules each workflow script imports, read statically."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from kat.code_hash import ImportCache, closure, code_hash, imported_names, module_file

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "kat"
SCRIPTS = ROOT / "workflow" / "scripts"


def test_analysis_scripts_do_not_depend_on_the_runs_and_run_scripts_do_not_depend_on_the_analysis():
    for script in ("analysis_table.py", "analysis_figure.py", "analysis_claims.py"):
        modules = closure([SCRIPTS / script])
        assert "kat.analysis.data" in modules
        # kat.sim.task runs kat/sim/__init__.py, whose exports count: a simulator edit reruns everything
        assert "kat.sim.physics" in modules
        assert not [m for m in modules if m.startswith(("kat.ne", "kat.td"))], script
    for script in ("ne_run.py", "td_run.py", "baselines.py", "aggregate.py"):
        modules = closure([SCRIPTS / script])
        assert "kat.sim.physics" in modules and "kat" in modules, script
        assert not [m for m in modules if m.startswith("kat.analysis")], script
    # the NE and TD runs share the simulator, not each other's code
    assert not [m for m in closure([SCRIPTS / "ne_run.py"]) if m.startswith("kat.td")]
    assert not [m for m in closure([SCRIPTS / "td_run.py"]) if m.startswith("kat.ne")]
    assert "kat.analysis.figures" in closure([SCRIPTS / "analysis_figure.py"])
    assert "kat.analysis.figures" not in closure([SCRIPTS / "analysis_table.py"])


def test_lazy_package_exports_and_function_level_imports_count():
    # kat.sim loads its exports on first use; its TYPE_CHECKING imports name them, so they count
    assert {"kat.sim.batch", "kat.sim.env", "kat.sim.physics"} <= set(closure(["kat.sim"]))
    # kat.ne.run imports the HyperNEAT substrate inside functions
    assert "kat.policies.substrate" in closure(["kat.ne.run"])
    # importing kat.a.b runs kat/__init__.py and kat/a/__init__.py
    assert {"kat", "kat.td", "kat.td.run"} <= set(closure(["kat.td.run"]))


def test_names_that_are_not_modules_are_left_out():
    assert module_file("kat.sim.SimParams") is None and module_file("numpy") is None
    assert module_file("kat.sim") == PACKAGE / "sim" / "__init__.py"
    with pytest.raises(ValueError, match="not a module"):
        closure(["kat.nothing_here"])


def test_relative_imports_are_resolved(tmp_path):
    pkg = tmp_path / "kat"
    (pkg / "a").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a" / "__init__.py").write_text("from . import b\n")
    (pkg / "a" / "b.py").write_text("from ..c import x\n")
    (pkg / "c.py").write_text("x = 1\n")
    assert "kat.c" in imported_names(pkg / "a" / "b.py", pkg)
    assert closure(["kat.a"], pkg) == ["kat", "kat.a", "kat.a.b", "kat.c"]


def test_the_hash_changes_exactly_when_a_module_of_the_closure_changes(tmp_path):
    copy = tmp_path / "kat"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    script = SCRIPTS / "analysis_table.py"
    before = {name: code_hash([SCRIPTS / name], copy) for name in ("analysis_table.py", "ne_run.py")}
    assert before["analysis_table.py"] == code_hash([script], PACKAGE)
    with (copy / "analysis" / "tables_chapters.py").open("a") as handle:
        handle.write("\n# an edit\n")
    assert code_hash([script], copy) != before["analysis_table.py"]
    assert code_hash([SCRIPTS / "ne_run.py"], copy) == before["ne_run.py"]
    with (copy / "sim" / "physics.py").open("a") as handle:
        handle.write("\n# an edit\n")
    assert code_hash([SCRIPTS / "ne_run.py"], copy) != before["ne_run.py"]


def test_the_on_disk_cache_of_imported_names_gives_what_parsing_gives(tmp_path):
    cache_file = tmp_path / "cache" / "imports.json"
    cache = ImportCache(cache_file)
    files = sorted(PACKAGE.rglob("*.py"))[:20]
    parsed = [imported_names(f) for f in files]
    assert [cache.get(f, PACKAGE) for f in files] == parsed and cache.changed
    cache.save()
    again = ImportCache(cache_file)
    assert [again.get(f, PACKAGE) for f in files] == parsed and not again.changed  # all read from disk
    # a file's new bytes are parsed anew, not read from the cache
    pkg = tmp_path / "kat"
    (pkg / "a").mkdir(parents=True)
    (pkg / "a" / "b.py").write_text("from kat.x import y\n")
    assert again.get(pkg / "a" / "b.py", pkg) == {"kat.x", "kat.x.y"}
    (pkg / "a" / "b.py").write_text("from . import c\n")
    assert again.get(pkg / "a" / "b.py", pkg) == {"kat.a", "kat.a.c"}
    cache_file.write_text("{not json")
    assert ImportCache(cache_file).names == {}  # a damaged cache is an empty one
