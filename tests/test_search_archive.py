"""k-NN novelty (eq. 3.10-3.11) and the novelty archive (§3.4.2, Table 4.4)."""

import pickle

import numpy as np
import pytest

from kat.search import NoveltyArchive, euclidean_distances, mean_abs_distances, mean_knn_distance

# Four behaviours on the first axis: pairwise distances 0.1, 0.3, 0.6 / 0.2, 0.5 / 0.3.
LINE = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.3, 0, 0], [0.6, 0, 0]])


def test_defaults_from_table_4_4():
    a = NoveltyArchive()
    assert (a.k, a.max_size, a.max_added_per_generation, a.threshold) == (15, 1000, 10, 0.03)


def test_knn_novelty_without_archive():
    # k = 2: p0 (0.1+0.3)/2, p1 (0.1+0.2)/2, p2 (0.2+0.3)/2, p3 (0.3+0.5)/2.
    nov = NoveltyArchive(k=2).novelty(LINE, euclidean_distances)
    np.testing.assert_allclose(nov, [0.2, 0.15, 0.25, 0.4])


def test_knn_novelty_with_archive():
    # Archive point at x = 1.0 adds distances 1.0, 0.9, 0.7, 0.4; only p3's neighbours change:
    # p3 nearest are 0.3 (p2) and 0.4 (archive) -> 0.35.
    a = NoveltyArchive(k=2, threshold=0.0)
    a.admit(np.array([[1.0, 0, 0]]), np.array([1.0]))
    nov = a.novelty(LINE, euclidean_distances)
    np.testing.assert_allclose(nov, [0.2, 0.15, 0.25, 0.35])


def test_fewer_than_k_neighbours_uses_all():
    # k = 15 but only 3 neighbours: p0 (0.1+0.3+0.6)/3, p1 (0.1+0.2+0.5)/3, p2 (0.3+0.2+0.3)/3,
    # p3 (0.6+0.5+0.3)/3.
    nov = NoveltyArchive().novelty(LINE, euclidean_distances)
    np.testing.assert_allclose(nov, [1.0 / 3, 0.8 / 3, 0.8 / 3, 1.4 / 3])


def test_single_individual_and_empty_population():
    a = NoveltyArchive()
    np.testing.assert_allclose(a.novelty(LINE[:1], euclidean_distances), [0.0])
    assert a.novelty(np.zeros((0, 3)), euclidean_distances).shape == (0,)
    a.admit(np.array([[0.0, 0.3, 0.4]]), np.array([1.0]))
    np.testing.assert_allclose(a.novelty(LINE[:1], euclidean_distances), [0.5])


def test_euclidean_versus_per_dimension_reading():
    # (0,0,0) vs (0.3,0.4,0): Euclidean 0.5, eq. 3.11 per-dimension mean (0.3+0.4+0)/3.
    pop = np.array([[0.0, 0, 0], [0.3, 0.4, 0]])
    np.testing.assert_allclose(NoveltyArchive().novelty(pop, euclidean_distances), [0.5, 0.5])
    np.testing.assert_allclose(NoveltyArchive().novelty(pop, mean_abs_distances), [0.7 / 3, 0.7 / 3])


def test_duplicates_are_neighbours_but_self_is_not():
    pop = np.array([[0.2, 0, 0], [0.2, 0, 0], [0.5, 0, 0]])
    # k = 1: p0 and p1 see each other at 0; p2 sees 0.3.
    np.testing.assert_allclose(NoveltyArchive(k=1).novelty(pop, euclidean_distances), [0.0, 0.0, 0.3])


def test_mean_knn_distance_validates():
    with pytest.raises(ValueError):
        mean_knn_distance(np.zeros((2, 3)))
    with pytest.raises(ValueError):
        mean_knn_distance(np.zeros((2, 2)), np.zeros((3, 1)))
    with pytest.raises(ValueError):
        mean_knn_distance(np.zeros((2, 2)), k=0)


def _rows(n):
    return np.arange(n, dtype=float)[:, None] * np.ones((1, 3))


def test_admission_threshold_is_strict_and_most_novel_first():
    a = NoveltyArchive()
    admitted = a.admit(_rows(4), np.array([0.03, 0.031, 0.5, 0.02]))
    assert admitted.tolist() == [2, 1]
    np.testing.assert_array_equal(np.array(a.items)[:, 0], [2.0, 1.0])
    assert a.admitted_novelty == [0.5, 0.031]
    assert a.admitted_generations == [0, 0]


def test_at_most_ten_per_generation():
    a = NoveltyArchive()
    nov = np.linspace(0.1, 1.5, 15)  # all above threshold, increasing with index
    assert a.admit(_rows(15), nov).tolist() == [14, 13, 12, 11, 10, 9, 8, 7, 6, 5]
    assert len(a) == 10


def test_ties_admit_lower_index_first():
    a = NoveltyArchive(max_added_per_generation=3)
    assert a.admit(_rows(4), np.array([0.5, 0.7, 0.5, 0.7])).tolist() == [1, 3, 0]


def test_size_cap_evicts_oldest_first():
    a = NoveltyArchive(max_size=5, max_added_per_generation=3, threshold=0.0)
    a.admit(_rows(3), np.array([0.3, 0.2, 0.1]))  # inserted as rows 0, 1, 2
    a.admit(_rows(6)[3:], np.array([0.1, 0.3, 0.2]))  # inserted as rows 4, 5, 3; row 0 evicted
    assert len(a) == 5
    np.testing.assert_array_equal(np.array(a.items)[:, 0], [1.0, 2.0, 4.0, 5.0, 3.0])
    assert a.admitted_generations == [0, 0, 1, 1, 1]
    a.admit(_rows(1) + 9, np.array([1.0]))
    np.testing.assert_array_equal(np.array(a.items)[:, 0], [2.0, 4.0, 5.0, 3.0, 9.0])
    assert a.generation == 3


def test_admitted_rows_are_copies():
    pop = _rows(2)
    a = NoveltyArchive(threshold=0.0)
    a.admit(pop, np.array([1.0, 1.0]))
    pop[:] = -1.0
    np.testing.assert_array_equal(np.array(a.items)[:, 0], [0.0, 1.0])


def test_step_scores_before_admitting():
    a = NoveltyArchive(k=2)
    nov, admitted = a.step(LINE, euclidean_distances)
    np.testing.assert_allclose(nov, [0.2, 0.15, 0.25, 0.4])
    assert admitted.tolist() == [3, 2, 0, 1]
    assert len(a) == 4


def test_state_round_trip():
    a = NoveltyArchive(k=2, max_size=6)
    a.step(LINE, euclidean_distances)
    a.step(LINE + 0.05, euclidean_distances)
    b = NoveltyArchive.from_state(pickle.loads(pickle.dumps(a.state())))
    assert (b.k, b.max_size, b.max_added_per_generation, b.threshold) == (2, 6, 10, 0.03)
    assert b.generation == a.generation == 2
    assert b.admitted_generations == a.admitted_generations
    assert b.admitted_novelty == a.admitted_novelty
    np.testing.assert_array_equal(np.array(b.items), np.array(a.items))
    probe = LINE[::-1] * 0.7
    dist = euclidean_distances
    np.testing.assert_array_equal(b.novelty(probe, dist), a.novelty(probe, dist))
    assert b.admit(probe, np.ones(4)).tolist() == a.admit(probe, np.ones(4)).tolist()


def test_state_length_mismatch_rejected():
    s = NoveltyArchive().state()
    s["items"] = [np.zeros(3)]
    with pytest.raises(ValueError):
        NoveltyArchive.from_state(s)
