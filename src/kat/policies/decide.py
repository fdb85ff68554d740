"""The compiled decision dispatch: given a policy's kind and parameters and the holder's observations,
return the action (0 hold, k pass to the k-th closest teammate)."""

from __future__ import annotations

import numba as nb
import numpy as np

from kat.policies import kinds
from kat.policies.baselines import handcoded_action
from kat.sim.rng import rng_randint


@nb.njit(cache=True, nogil=True)
def needs_view13(kind: int) -> bool:
    """Whether the policy kind reads the fixed 13-value view."""
    return False


@nb.njit(cache=True, nogil=True)
def needs_bev(kind: int) -> bool:
    """Whether the policy kind reads the bird's-eye view."""
    return False


@nb.njit(cache=True, nogil=True)
def decide(kind: int, floats: np.ndarray, ints: np.ndarray, full: np.ndarray, view: np.ndarray,
           bev: np.ndarray, cells: np.ndarray, n_keepers: int, n_takers: int, rng: np.ndarray) -> int:
    """The action of policy (kind, floats, ints) for the observations of the keeper with the ball."""
    if kind == kinds.HOLD:
        return 0
    if kind == kinds.RANDOM:
        return rng_randint(rng, n_keepers)
    if kind == kinds.HANDCODED:
        return handcoded_action(full, n_keepers, n_takers)
    raise ValueError("unknown policy kind")
