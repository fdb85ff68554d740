# Shared helpers for the rule files.

from kat.sim import SimParams, Task
from kat._numba_cache import source_hash


def task_names():
    """The configured tasks, checked and normalised (raises a clear error for K < 3 or T < 2)."""
    return [Task.parse(t).name for t in config["tasks"]]


def sim_params():
    """The configured simulator parameters as a plain dict (defaults filled in, unknown keys refused)."""
    return SimParams.from_dict(config.get("sim", {})).to_dict()


# Passed as a param so that editing the package reruns the rules that use it.
KAT_SOURCE = source_hash()[:16]
