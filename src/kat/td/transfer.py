"""TD behaviour transfer (Algorithm 5, §3.3.4, §5.4): source-task weights initialise a target task's.

Both tasks' state vectors follow Table 5.1, so each variable is a (group, member) pair (see
:func:`kat.td.tiles.state_groups`) and each action is hold (0) or a pass to the k-th closest teammate.
A target variable and a target action *correspond* to the source's of the same group and member, or
of the same index. Two configurations:

* ``zero`` (the first of §5.4): the weights of corresponding (action, variable) tiles are copied; the
  tiles of new variables (e.g. teammate 4's distance) and of new actions (pass to teammate 4) are 0.
* ``related`` (the second, the thesis's choice and kat's default): new variables take the weights of
  the functionally related source variable, the last member of their group (teammate 4's distance
  tiles get teammate 3's, taker 3's those of taker 2), and new actions those of the last source action
  (pass to the farthest teammate), itself mapped variable by variable.
"""

from __future__ import annotations

import numpy as np

from kat.td.tiles import TileCoding

MAPPINGS = ("related", "zero")


def variable_map(source: TileCoding, target: TileCoding, mapping: str = "related") -> np.ndarray:
    """For each target variable, the index of the source variable whose tiles it receives (-1: none)."""
    _check_mapping(mapping)
    out = np.full(target.n_vars, -1, dtype=np.int64)
    for i, (g, m) in enumerate(zip(target.groups, target.members)):
        same_group = np.flatnonzero(source.groups == g)  # members in order 0, 1, ...
        if m < len(same_group):
            out[i] = same_group[m]
        elif mapping == "related" and len(same_group):
            out[i] = same_group[-1]
    return out


def action_map(n_source: int, n_target: int, mapping: str = "related") -> np.ndarray:
    """For each target action, the source action whose weights it receives (-1: none)."""
    _check_mapping(mapping)
    out = np.arange(n_target, dtype=np.int64)
    out[out >= n_source] = n_source - 1 if mapping == "related" else -1
    return out


def transfer_weights(source: TileCoding, source_weights: np.ndarray, target: TileCoding,
                     mapping: str = "related") -> np.ndarray:
    """Target weights (n_actions, n_features) initialised from ``source_weights`` by ``mapping``."""
    source_weights = np.asarray(source_weights, dtype=np.float64)
    if source_weights.shape != (source.task.n_actions, source.n_features):
        raise ValueError(f"source weights must have shape {(source.task.n_actions, source.n_features)}, "
                         f"got {source_weights.shape}")
    if source.n_tilings != target.n_tilings:
        raise ValueError(f"cannot map {source.n_tilings} tilings onto {target.n_tilings}")
    vmap = variable_map(source, target, mapping)
    amap = action_map(source.task.n_actions, target.task.n_actions, mapping)
    out = target.new_weights()
    for i, j in enumerate(vmap):
        if j < 0:
            continue
        if (source.n_tiles[j], source.lo[j], source.hi[j], source.width[j]) != (
                target.n_tiles[i], target.lo[i], target.hi[i], target.width[i]):
            raise ValueError(f"target variable {i} and source variable {j} are tiled differently")
        size = target.n_tilings * target.n_tiles[i]
        dst = slice(target.offsets[i], target.offsets[i] + size)
        src = slice(source.offsets[j], source.offsets[j] + size)
        for a, b in enumerate(amap):
            if b >= 0:
                out[a, dst] = source_weights[b, src]
    return out


def _check_mapping(mapping: str) -> None:
    if mapping not in MAPPINGS:
        raise ValueError(f"mapping must be one of {MAPPINGS}, got {mapping!r}")
