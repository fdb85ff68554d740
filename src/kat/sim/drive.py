"""Playing a kat policy through :class:`KeepawayEnv`, one decision at a time, exactly as the batch kernel
plays it: the same observations, and the same draws from the episode's stream for the random policy.

Used by the Gymnasium/PettingZoo environments (a kat baseline or champion as the agent) and by replays.
"""

from __future__ import annotations

import numpy as np

from kat.policies.decide import decide, needs_bev, needs_view13
from kat.policies.table import Policy, PolicyTable
from kat.sim.env import KeepawayEnv
from kat.sim.observe import BEV_CELLS


class PolicyDriver:
    """The decisions of one kat policy (a :class:`Policy`, a one-policy table or a baseline name)."""

    def __init__(self, policy: Policy | PolicyTable | str) -> None:
        from kat.sim.batch import _as_table

        table = _as_table(policy)
        if len(table) != 1:
            raise ValueError(f"a driver plays one policy, got a table of {len(table)}")
        self.table = table
        self.name = policy if isinstance(policy, str) else getattr(policy, "name", "policy")
        self.kind = int(table.kinds[0])
        self._floats = table.floats[table.f_off[0]:table.f_off[1]]
        self._ints = table.ints[table.i_off[0]:table.i_off[1]]
        self._work = np.zeros(max(table.work, 1))
        self._view = np.zeros(13)
        self._bev = np.zeros(BEV_CELLS)

    def action(self, env: KeepawayEnv) -> int:
        """The policy's action for the pending decision of ``env`` (the random policy draws from the
        episode's own stream, as in :func:`kat.sim.evaluate`)."""
        task = env.task
        full = env.full_state()
        view = env.view13() if needs_view13(self.kind) else self._view
        if needs_bev(self.kind):
            bev, cells = env.bev()
        else:
            bev, cells = self._bev, np.zeros(task.keepers, dtype=np.int64)
        return int(decide(self.kind, self._floats, self._ints, full, view, bev, cells, task.keepers,
                          task.takers, env.rng, self._work))
