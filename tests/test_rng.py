"""Per-episode random streams: the compiled and plain-Python generators agree and are independent."""

from __future__ import annotations

import numba as nb
import numpy as np
import pytest

from kat.rng import PyRng, rng_randint, rng_uniform, stream_state, stream_state_into
from kat.sim.physics import disc_noise


@nb.njit(cache=True)
def _draws(state, n):
    out = np.zeros(n)
    for k in range(n):
        out[k] = rng_uniform(state, 0.0, 1.0)
    return out


@nb.njit(cache=True)
def _ints(state, n, m):
    out = np.zeros(n, dtype=np.int64)
    for k in range(n):
        out[k] = rng_randint(state, m)
    return out


@nb.njit(cache=True)
def _disc_lengths(state, n, r):
    out = np.zeros(n)
    for k in range(n):
        x, y = disc_noise(state, r)
        out[k] = np.sqrt(x * x + y * y)
    return out


def test_compiled_stream_state_matches_python():
    out = np.zeros(4, dtype=np.uint64)
    for seed, episode in [(0, 0), (1, 0), (0, 1), (123456789, 98765), (2**62, 7)]:
        stream_state_into(seed, episode, out)
        np.testing.assert_array_equal(out, stream_state(seed, episode))


def test_compiled_and_python_draws_agree():
    py = PyRng(5, 9)
    expected = [py.uniform() for _ in range(1000)]
    np.testing.assert_array_equal(_draws(stream_state(5, 9), 1000), expected)
    py = PyRng(5, 10)
    np.testing.assert_array_equal(_ints(stream_state(5, 10), 500, 6), [py.randint(6) for _ in range(500)])


def test_streams_differ_by_seed_and_episode():
    a = _draws(stream_state(1, 0), 50)
    assert not np.array_equal(a, _draws(stream_state(2, 0), 50))
    assert not np.array_equal(a, _draws(stream_state(1, 1), 50))


def test_uniform_draws_are_uniform():
    x = _draws(stream_state(3, 4), 200_000)
    assert x.min() >= 0.0 and x.max() < 1.0
    assert abs(x.mean() - 0.5) < 0.005
    counts = np.bincount(_ints(stream_state(3, 5), 60_000, 6), minlength=6)
    assert counts.min() > 9000 and counts.max() < 11000


def test_kick_noise_lies_in_the_disc_with_uniform_length():
    lengths = _disc_lengths(stream_state(7, 7), 50_000, 0.15)
    assert lengths.max() <= 0.15
    assert lengths.mean() == pytest.approx(0.075, abs=0.002)  # U(0, r) length


def test_negative_seed_is_refused():
    with pytest.raises(ValueError, match="non-negative"):
        stream_state(-1, 0)
