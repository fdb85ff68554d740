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
from collections import Counter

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


def _group(item: pytest.Item) -> str:
    """The xdist group of a test: its file, with the tests of test_workflow.py that share the tiny study
    apart from the others (each group runs on one worker, so a module fixture is built once)."""
    name = item.path.name
    if name == "test_workflow.py" and "tiny_study" in getattr(item, "fixturenames", ()):
        return f"{name}@tiny_study"
    return name


# Groups that never call a compiled kernel (the analysis on synthetic studies), a minute or more each:
# one worker starts with them while the other's first workflow compiles the kernels on a cold cache
# (about 2 minutes, which every workflow started meanwhile would only wait for).
WHILE_THE_KERNELS_COMPILE = ("test_analysis_claims.py", "test_analysis_figures.py")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark every test with its group (``--dist loadgroup``) and start the groups that hold ``slow``
    tests first, those with the most of them (test_workflow.py's two) earliest, so that the last group to
    finish is a short one; the order is otherwise the files'. xdist hands each of the two workers two
    groups at the start (the 1st and 3rd, the 2nd and 4th), so the 2nd and 4th places go to
    :data:`WHILE_THE_KERNELS_COMPILE`."""
    slow = Counter(_group(item) for item in items if item.get_closest_marker("slow"))
    for item in items:
        item.add_marker(pytest.mark.xdist_group(_group(item)))
    order = sorted(dict.fromkeys(_group(item) for item in items), key=lambda g: -slow[g])  # stable
    for place, group in zip((1, 3), WHILE_THE_KERNELS_COMPILE):
        if group in order and len(order) > place:
            order.remove(group)
            order.insert(place, group)
    rank = {group: i for i, group in enumerate(order)}
    items.sort(key=lambda item: rank[_group(item)])
