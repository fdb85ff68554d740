"""The keepaway simulator: rcssserver-style physics, the keepaway referee and keepaway 0.6
behaviours, as compiled batch kernels (numba) with a plain-Python reference of the same rules.

Rules: docs/simulator.md. Entry points: :func:`evaluate` (a batch of episodes under fixed policies),
:class:`KeepawayEnv` (decision by decision, for learners), and the observation functions.

The names load on first use, so that reading parameters or tasks (``kat.sim.params``,
``kat.sim.task``, as the workflow does while building its DAG) does not compile or import numba.
"""

from typing import TYPE_CHECKING

from kat._lazy import lazy_exports

if TYPE_CHECKING:  # the exports, as imports (kat.code_hash reads these to hash what kat.sim runs)
    from kat.sim.batch import EpisodeResults, evaluate, trace_episode
    from kat.sim.env import KeepawayEnv
    from kat.sim.observe import bev, full_state, view13
    from kat.sim.params import SimParams
    from kat.sim.task import SOURCE_TASK, TARGET_TASKS, THESIS_TASKS, Task

__all__ = [
    "SOURCE_TASK",
    "TARGET_TASKS",
    "THESIS_TASKS",
    "EpisodeResults",
    "KeepawayEnv",
    "SimParams",
    "Task",
    "bev",
    "evaluate",
    "full_state",
    "trace_episode",
    "view13",
]

__getattr__ = lazy_exports(__name__, __file__)
