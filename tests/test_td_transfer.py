"""Algorithm 5 in both configurations on small weight tables: which features and actions map to which."""

from __future__ import annotations

import numpy as np
import pytest

from kat.td.tiles import TileCoding
from kat.td.transfer import action_map, transfer_weights, variable_map

# 3v2 variables: K1..K3 to C (0-2), T1, T2 to C (3, 4), K1 to K2, K3 (5, 6), K1 to T1, T2 (7, 8),
# open distance of K2, K3 (9, 10), angle of K2, K3 (11, 12). 4v3 adds K4, T3 and teammate K4 everywhere.
RELATED_3V2_4V3 = [0, 1, 2, 2, 3, 4, 4, 5, 6, 6, 7, 8, 8, 9, 10, 10, 11, 12, 12]
ZERO_3V2_4V3 = [0, 1, 2, -1, 3, 4, -1, 5, 6, -1, 7, 8, -1, 9, 10, -1, 11, 12, -1]


def coding(task: str) -> TileCoding:
    return TileCoding.for_task(task, n_tilings=2)  # small tables: 2 tilings per variable


def labelled(source: TileCoding) -> np.ndarray:
    """Source weights that say where they come from: 1000 * (action + 1) + variable + tile / 1000."""
    w = source.new_weights()
    for v in range(source.n_vars):
        size = source.n_tilings * source.n_tiles[v]
        block = slice(source.offsets[v], source.offsets[v] + size)
        w[:, block] = 1000.0 * (np.arange(w.shape[0])[:, None] + 1) + v + np.arange(size) / 1000.0
    return w


def block(c: TileCoding, weights: np.ndarray, action: int, var: int) -> np.ndarray:
    return weights[action, c.offsets[var]:c.offsets[var] + c.n_tilings * c.n_tiles[var]]


@pytest.mark.parametrize("mapping,want", [("related", RELATED_3V2_4V3), ("zero", ZERO_3V2_4V3)])
def test_variable_map_3v2_to_4v3(mapping, want):
    assert variable_map(coding("3v2"), coding("4v3"), mapping).tolist() == want


def test_variable_map_to_6v5_uses_the_last_teammate_and_taker():
    vmap = variable_map(coding("3v2"), coding("6v5"), "related")
    # 6v5: K1..K6 to C (0-5), T1..T5 to C (6-10), K1 to K2..K6 (11-15), K1 to T1..T5 (16-20), ...
    assert vmap[:6].tolist() == [0, 1, 2, 2, 2, 2]
    assert vmap[6:11].tolist() == [3, 4, 4, 4, 4]
    assert vmap[11:16].tolist() == [5, 6, 6, 6, 6]
    assert vmap[16:21].tolist() == [7, 8, 8, 8, 8]
    assert vmap[-5:].tolist() == [11, 12, 12, 12, 12]


def test_action_map():
    assert action_map(3, 4, "related").tolist() == [0, 1, 2, 2]  # pass to K4 starts as pass to K3
    assert action_map(3, 6, "zero").tolist() == [0, 1, 2, -1, -1, -1]
    assert action_map(3, 3, "related").tolist() == [0, 1, 2]


@pytest.mark.parametrize("mapping", ["related", "zero"])
def test_transfer_copies_tile_blocks_as_mapped(mapping):
    src, dst = coding("3v2"), coding("4v3")
    w_src = labelled(src)
    w_dst = transfer_weights(src, w_src, dst, mapping)
    assert w_dst.shape == (4, dst.n_features)
    vmap = variable_map(src, dst, mapping)
    amap = action_map(3, 4, mapping)
    for a in range(4):
        for v in range(dst.n_vars):
            got = block(dst, w_dst, a, v)
            if vmap[v] < 0 or amap[a] < 0:
                assert not got.any(), (a, v)
            else:
                np.testing.assert_array_equal(got, block(src, w_src, amap[a], vmap[v]))


def test_related_examples_of_section_5_4():
    src, dst = coding("3v2"), coding("4v3")
    w_src = labelled(src)
    w_dst = transfer_weights(src, w_src, dst, "related")
    # dist(K4, K1) of the target takes dist(K3, K1) of the source, for every action
    for a in range(3):
        np.testing.assert_array_equal(block(dst, w_dst, a, 9), block(src, w_src, a, 6))
    # the angle of K4 takes that of K3
    np.testing.assert_array_equal(block(dst, w_dst, 1, 18), block(src, w_src, 1, 12))
    # the new action (pass to K4) starts as the pass to K3
    np.testing.assert_array_equal(w_dst[3], w_dst[2])
    # zero mapping: the new teammate's tiles and the new action are 0, the rest identical
    w_zero = transfer_weights(src, w_src, dst, "zero")
    assert not w_zero[3].any() and not block(dst, w_zero, 0, 9).any()
    np.testing.assert_array_equal(block(dst, w_zero, 2, 8), block(dst, w_dst, 2, 8))


def test_same_task_transfer_is_the_identity():
    c = coding("3v2")
    w = labelled(c)
    for mapping in ("related", "zero"):
        np.testing.assert_array_equal(transfer_weights(c, w, c, mapping), w)


def test_incompatible_tilings_are_refused():
    with pytest.raises(ValueError, match="tilings"):
        transfer_weights(coding("3v2"), coding("3v2").new_weights(), TileCoding.for_task("4v3"))
    with pytest.raises(ValueError, match="tiled differently"):
        wide = TileCoding.for_task("4v3", n_tilings=2, distance_width=4.0)
        transfer_weights(coding("3v2"), coding("3v2").new_weights(), wide)
    with pytest.raises(ValueError, match="shape"):
        transfer_weights(coding("3v2"), np.zeros((3, 5)), coding("4v3"))
    with pytest.raises(ValueError, match="mapping"):
        variable_map(coding("3v2"), coding("4v3"), "copy")
