"""Test-session set-up shared by every test module, so that the suite runs safely on several pytest-xdist
workers at once (pyproject's ``addopts``: ``-n 2``).

Every worker gets a job-server socket directory of its own: a workflow that a test runs starts a job
server (the Snakefile's ``onstart:``) on the socket of this code version, and without this a second
worker's workflow would hand its jobs to the first worker's server, whose workflow stops it (killing
those jobs) when it ends.
"""

from __future__ import annotations

import os
import shutil
import tempfile

import pytest

_OWN_SERVER_DIR: list[str] = []


def pytest_configure(config: pytest.Config) -> None:
    """Point ``$KAT_SERVER_DIR`` at a fresh private directory (mode 0700, as the server requires) in
    this process, before any test starts a workflow; subprocesses inherit it."""
    folder = tempfile.mkdtemp(prefix="kat-serve-")
    _OWN_SERVER_DIR.append(folder)
    os.environ["KAT_SERVER_DIR"] = folder


def pytest_unconfigure(config: pytest.Config) -> None:
    for folder in _OWN_SERVER_DIR:
        shutil.rmtree(folder, ignore_errors=True)


# The files that take longest on a cold numba cache (`pytest --durations=60`, serial, cold) start first,
# so that the last to finish is a short one: first the two that compile the NE and the TD kernels in
# process, one per worker, then the tiny study (test_workflow.py's module fixture, a group of its own),
# whose Snakemake jobs would otherwise each compile the same kernels at once.
SLOWEST_FIRST = ("test_analysis_degenerate.py", "test_progress.py", "test_workflow.py@tiny_study",
                 "test_gym_env.py", "test_workflow.py", "test_analysis_figures.py", "test_substrate.py",
                 "test_analysis_tables.py", "test_analysis_claims.py", "test_resume.py", "test_serve.py",
                 "test_equivalence.py", "test_reference.py", "test_td_learn.py", "test_ne_learning.py")


def _group(item: pytest.Item) -> str:
    """The xdist group of a test: its file, with the tests of test_workflow.py that share the tiny study
    apart from the others (each group runs on one worker, so a module fixture is built once)."""
    name = item.path.name
    if name == "test_workflow.py" and "tiny_study" in getattr(item, "fixturenames", ()):
        return f"{name}@tiny_study"
    return name


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark every test with its group (``--dist loadgroup``) and start the slowest groups first."""
    rank = {group: i for i, group in enumerate(SLOWEST_FIRST)}
    for item in items:
        item.add_marker(pytest.mark.xdist_group(_group(item)))
    items.sort(key=lambda item: rank.get(_group(item), len(rank)))  # stable: file order otherwise
