"""The team behaviour characterisation of thesis §3.4.2: [average passes, team dispersion, ball
distance to the field centre], each normalised to [0, 1]."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Half-diagonal of the 20 x 20 m field (centre at the origin, kat.sim): the largest possible distance
# of a point in the field from the centre, and (by Popoviciu's variance bound per axis plus Jensen) the
# largest possible mean distance of players in the field to their centroid.
HALF_DIAGONAL = 10.0 * math.sqrt(2.0)


@dataclass(frozen=True)
class BehaviourBounds:
    """Upper bounds used to map each behaviour property onto [0, 1]; every lower bound is 0.

    passes_max: mean passes per episode. The thesis normalises hold times by 18 s (§4.5, "0.748 x 18"),
        i.e. 180 cycles; a 10-15 m pass at ~2 m/cycle plus reception takes about 9 cycles, so ~20
        passes is the most a good team makes in such an episode. Longer episodes clip to 1.
    dispersion_max: mean keeper distance to the keepers' centroid (kat.sim), at most the half-diagonal.
    ball_centre_max: mean ball distance to the field centre, at most the half-diagonal.
    """

    passes_max: float = 20.0
    dispersion_max: float = HALF_DIAGONAL
    ball_centre_max: float = HALF_DIAGONAL

    def __post_init__(self) -> None:
        for name in ("passes_max", "dispersion_max", "ball_centre_max"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"BehaviourBounds.{name} must be a positive finite number, got {value!r}")

    def as_array(self) -> np.ndarray:
        return np.array([self.passes_max, self.dispersion_max, self.ball_centre_max])


def behaviour_vectors(
    passes: np.ndarray,
    dispersion: np.ndarray,
    ball_centre: np.ndarray,
    bounds: BehaviourBounds | None = None,
) -> np.ndarray:
    """(N, 3) behaviour vectors from per-genome means (over its evaluation episodes) of the pass
    count, team dispersion (m) and ball-to-centre distance (m); each column is divided by its bound
    and clipped into [0, 1] so that distances between vectors are comparable across tasks."""
    bounds = bounds or BehaviourBounds()
    raw = np.stack(
        [np.asarray(passes, dtype=np.float64), np.asarray(dispersion, dtype=np.float64),
         np.asarray(ball_centre, dtype=np.float64)],
        axis=1,
    )
    if raw.ndim != 2:
        raise ValueError("passes, dispersion and ball_centre must be 1-D arrays of equal length")
    if not np.all(np.isfinite(raw)):
        raise ValueError("behaviour properties must be finite")
    return np.clip(raw / bounds.as_array(), 0.0, 1.0)
