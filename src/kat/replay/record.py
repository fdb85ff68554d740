"""Recording one episode for a replay: the world at every cycle (:func:`kat.sim.trace_episode`) and every
decision (who had the ball, what it did, to whom), the two checked against each other."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kat.sim.batch import trace_episode
from kat.sim.drive import PolicyDriver
from kat.sim.env import KeepawayEnv
from kat.sim.observe import full_state_into
from kat.sim.params import SimParams
from kat.sim.task import Task


@dataclass(frozen=True)
class Recording:
    """One episode: ``trace[c]`` is the world at the start of cycle c (and after the last one);
    decision d was taken in cycle ``decision_cycle[d]`` by keeper ``decision_holder[d]``: action
    ``decision_action[d]`` (0 hold, k pass) to keeper ``decision_receiver[d]`` (-1 for a hold)."""

    task: Task
    params: SimParams
    seed: int
    episode: int
    label: str
    trace: np.ndarray
    decision_cycle: np.ndarray
    decision_holder: np.ndarray
    decision_action: np.ndarray
    decision_receiver: np.ndarray
    end_reason: str
    hold_cycles: int  # the simulator's hold time (released regime: the trace's last cycle + 1)

    @property
    def last_cycle(self) -> int:
        """The trace's last cycle (the world after the last cycle played)."""
        return len(self.trace) - 1

    def moment(self, cycle: int) -> tuple[int, tuple[int, int] | None]:
        """(keeper holding the ball, or -1; (kicker, receiver) of a pass in flight, or None) at ``cycle``:
        the last decision's holder while the ball is in its kickable area, and its pass until the ball
        reaches the receiver or a taker."""
        d = int(np.searchsorted(self.decision_cycle, cycle, side="right")) - 1
        if d < 0:
            return -1, None
        holder, receiver = int(self.decision_holder[d]), int(self.decision_receiver[d])
        world = self.trace[cycle]
        near = np.hypot(*(world[: self.task.n_players, :2] - world[self.task.n_players, :2]).T)
        reach = self.params.kickable_distance
        if receiver >= 0:
            arrived = cycle > self.decision_cycle[d] and (near[receiver] <= reach
                                                          or near[self.task.keepers:].min() <= reach)
            return -1, None if arrived else (holder, receiver)
        return (holder if near[holder] <= reach + 0.1 else -1), None


def record_episode(task: Task | str, policy, seed: int, episode: int, params: SimParams | None = None,
                   label: str = "") -> Recording:
    """Play episode ``episode`` of ``seed`` under ``policy`` (a kat Policy or a baseline name)."""
    task = Task.parse(task)
    params = params or SimParams()
    driver = PolicyDriver(policy)
    env = KeepawayEnv(task, params, seed)
    mates = np.zeros(task.n_players, dtype=np.int64)
    takers = np.zeros(task.n_players, dtype=np.int64)
    full = np.zeros(task.n_state)
    rows = []
    pending = env.reset(episode)
    while pending:
        holder = env.holder
        action = driver.action(env)
        full_state_into(env.world, task.keepers, task.takers, holder, mates, takers, full)
        rows.append((env.cycle, holder, action, int(mates[action - 1]) if action > 0 else -1))
        pending = env.step(action)
    trace, result = trace_episode(task, driver.table, seed, episode, params)
    # the same episode both ways: same hold time and decisions (in the released regime the hold time
    # counts the referee's last check, one more than the cycles the trace holds)
    if int(result.hold_cycles[0]) != env.cycle or int(result.decisions[0]) != len(rows):
        raise RuntimeError("the decision-by-decision episode and its trace disagree")  # a simulator bug
    columns = np.array(rows, dtype=np.int64).reshape(-1, 4)
    return Recording(task, params, seed, episode, label or driver.name, trace, columns[:, 0],
                     columns[:, 1], columns[:, 2], columns[:, 3], env.result()["end_reason"],
                     int(result.hold_cycles[0]))
