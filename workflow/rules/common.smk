# Shared helpers for the rule files: the validated study, cell patterns, code hashes.

from kat._numba_cache import source_hash
from kat.sim import SimParams, Task
from kat.study import NE_ARTIFACTS, NE_PATTERN, TD_ARTIFACTS, TD_PATTERN, Study

RESULTS = "results"
STUDY = Study.from_config(config)  # every config error is raised here, before any job starts

# Passed as a param so that editing the package reruns the rules that use it (Snakemake sees only a
# rule's own code, not the package it imports).
KAT_SOURCE = source_hash()[:16]

wildcard_constraints:
    method="|".join(["neat", "hyperneat"]),
    variant="os|ns|ons|gns|ogn",
    algorithm="sarsa|q",
    task=r"\d+v\d+",
    transfer="source|bt|nt",
    seed=r"\d\d+",


def task_names():
    """The configured baseline tasks, checked and normalised (a clear error for K < 3 or T < 2)."""
    return [Task.parse(t).name for t in config["tasks"]]


def sim_params():
    """The configured simulator parameters as a plain dict (defaults filled in, unknown keys refused)."""
    return SimParams.from_dict(config.get("sim", {})).to_dict()


def ne_run(artifact):
    return f"{RESULTS}/{NE_PATTERN}/{artifact}"


def td_run(artifact):
    return f"{RESULTS}/{TD_PATTERN}/{artifact}"


def ne_cell_outputs():
    return [f"{RESULTS}/{NE_PATTERN.format(**c)}/generations.parquet" for c in STUDY.ne_cells()]


def td_cell_outputs():
    return [f"{RESULTS}/{TD_PATTERN.format(**c)}/log.parquet" for c in STUDY.td_cells()]
