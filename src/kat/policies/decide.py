"""The compiled decision dispatch: given a policy's kind and parameters and the holder's observations,
return the action (0 hold, k pass to the k-th closest teammate)."""

from __future__ import annotations

import numba as nb
import numpy as np

from kat.policies import kinds
from kat.policies.baselines import handcoded_action
from kat.policies.network import network_action
from kat.policies.substrate import substrate_action
from kat.rng import rng_randint


@nb.njit(cache=True, nogil=True)
def needs_view13(kind: int) -> bool:
    """Whether the policy kind reads the fixed 13-value view."""
    return kind == kinds.NEAT


@nb.njit(cache=True, nogil=True)
def needs_bev(kind: int) -> bool:
    """Whether the policy kind reads the bird's-eye view (and the keepers' cells)."""
    return kind == kinds.HYPERNEAT


@nb.njit(cache=True, nogil=True)
def decide(kind: int, floats: np.ndarray, ints: np.ndarray, full: np.ndarray, view: np.ndarray,
           bev: np.ndarray, cells: np.ndarray, n_keepers: int, n_takers: int, rng: np.ndarray,
           work: np.ndarray) -> int:
    """The action of policy (kind, floats, ints) for the observations of the keeper with the ball;
    ``work`` is scratch space of the table's work size."""
    if kind == kinds.HOLD:
        return 0
    if kind == kinds.RANDOM:
        return rng_randint(rng, n_keepers)
    if kind == kinds.HANDCODED:
        return handcoded_action(full, n_keepers, n_takers)
    if kind == kinds.NEAT:
        return network_action(floats, ints, view, work, 3)
    if kind == kinds.NEAT_FULL:
        return network_action(floats, ints, full, work, n_keepers)
    if kind == kinds.HYPERNEAT:
        return substrate_action(floats, ints, bev, cells, n_keepers, work)
    raise ValueError("unknown policy kind")
