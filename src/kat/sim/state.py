"""Array layout of one episode's state, shared by the compiled kernels.

An episode is held in plain arrays so that compiled code (this package's kernels, and later the NEAT,
HyperNEAT and TD code) can run it without Python objects:

* ``world``  float64 (n + 1, 6): rows ``0..n-1`` players (keepers first), row ``n`` the ball;
  columns x, y, vx, vy, body-x, body-y (the body direction is a unit vector; unused for the ball).
* ``counters`` int64 (N_COUNTERS,): the integer episode state, indices ``C_*`` below.
* ``sums`` float64 (N_SUMS,): running sums of the per-cycle measures, indices ``S_*``.
* ``rng`` uint64 (4,): the episode's xoshiro256** stream.
"""

from __future__ import annotations

import numpy as np

X, Y, VX, VY, BX, BY = range(6)

C_CYCLE = 0  # cycles elapsed
C_TURNOVER = 1  # consecutive cycles of taker control
C_PASSES = 2
C_DECISIONS = 3
C_PASS_KICKER = 4  # pending pass: who kicked it (-1 none)
C_PASS_TARGET = 5  # ... to which keeper
C_PASS_CYCLE = 6  # ... in which cycle
C_END = 7  # 0 running, else END_* below
C_HOLDER = 8  # keeper with the ball this cycle (-1 none), set by begin_cycle
C_CONTROL = 9  # taker controlling the ball this cycle (-1 none)
C_FASTEST = 10  # keeper fastest to the ball this cycle
C_DECIDE = 11  # 1 when the holder must decide this cycle
N_COUNTERS = 12

S_DISPERSION = 0
S_BALL_CENTRE = 1
N_SUMS = 2

END_RUNNING = 0
END_OUT_OF_BOUNDS = 1
END_TURNOVER = 2
END_CAP = 3
END_REASONS = {END_OUT_OF_BOUNDS: "out_of_bounds", END_TURNOVER: "turnover", END_CAP: "cap"}

N_GRID = 25  # GetOpen points


def new_state(n_players: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Fresh (world, counters, sums, rng) arrays for an episode with ``n_players`` players."""
    return (
        np.zeros((n_players + 1, 6)),
        np.zeros(N_COUNTERS, dtype=np.int64),
        np.zeros(N_SUMS),
        np.zeros(4, dtype=np.uint64),
    )
