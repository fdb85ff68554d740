"""Behaviour vectors of thesis §3.4.2."""

import math

import numpy as np
import pytest

from kat.search import BehaviourBounds, behaviour_vectors


def test_defaults_are_documented_bounds():
    b = BehaviourBounds()
    assert b.passes_max == 20.0
    assert b.dispersion_max == pytest.approx(10 * math.sqrt(2))
    assert b.ball_centre_max == pytest.approx(10 * math.sqrt(2))


def test_normalised_by_bounds_and_clipped():
    h = 10 * math.sqrt(2)
    v = behaviour_vectors([0.0, 10.0, 40.0], [0.0, h / 2, 20.0], [h, h / 4, -1.0])
    expected = np.array([[0.0, 0.0, 1.0], [0.5, 0.5, 0.25], [1.0, 1.0, 0.0]])
    np.testing.assert_allclose(v, expected)
    assert v.shape == (3, 3)


def test_custom_bounds():
    bounds = BehaviourBounds(passes_max=10, dispersion_max=4, ball_centre_max=6)
    v = behaviour_vectors([5.0], [2.0], [3.0], bounds)
    np.testing.assert_allclose(v, [[0.5, 0.5, 0.5]])


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_bounds_rejected(bad):
    with pytest.raises(ValueError, match="passes_max"):
        BehaviourBounds(passes_max=bad)


def test_bad_inputs_rejected():
    with pytest.raises(ValueError):
        behaviour_vectors([1.0, 2.0], [1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="finite"):
        behaviour_vectors([float("nan")], [1.0], [1.0])
