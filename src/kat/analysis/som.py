"""Kohonen self-organising maps of behaviour vectors (thesis §4.5.7, Figures 4.10-4.14 and E.3), trained
with MiniSom: the codebook (one weight vector per map node) and the U-matrix (each node's mean distance
to its neighbours, scaled so the largest is 1)."""

from __future__ import annotations

import math

import numpy as np
from minisom import MiniSom

MIN_SIDE, MAX_SIDE = 3, 12


def map_shape(n: int) -> tuple[int, int]:
    """A square map of about 5 sqrt(n) nodes (Vesanto's rule of thumb), between 3x3 and 12x12."""
    side = round(math.sqrt(5.0 * math.sqrt(max(n, 1))))
    side = min(max(side, MIN_SIDE), MAX_SIDE)
    return side, side


def finite_rows(vectors) -> np.ndarray:
    """The vectors as an (N, d) float array without rows holding a NaN or infinity."""
    data = np.asarray(vectors, dtype=np.float64)
    if data.ndim == 1:
        data = data.reshape(1, -1) if data.size else data.reshape(0, 0)
    if data.ndim != 2:
        raise ValueError(f"expected an (N, d) array of vectors, got shape {data.shape}")
    return data[np.isfinite(data).all(axis=1)]


def is_degenerate(vectors) -> bool:
    """True when the vectors cannot shape a map: fewer than two finite ones, or all the same."""
    data = finite_rows(vectors)
    return len(data) < 2 or bool(np.all(data == data[0]))


def default_iterations(n: int, rows: int, cols: int) -> int:
    """Enough updates for every node to be pulled about 20 times, and every vector seen about twice."""
    return min(20_000, max(500, 20 * rows * cols, 2 * n))


def train_som(
    vectors,
    rows: int | None = None,
    cols: int | None = None,
    seed: int = 0,
    iterations: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Train a rectangular SOM on ``vectors`` (N x d) and return its codebook (rows x cols x d) and
    U-matrix (rows x cols, in [0, 1]); deterministic in ``seed``.

    The map size defaults to :func:`map_shape` of the data size. Degenerate data (fewer than two
    finite vectors, or all equal) give a codebook filled with their mean (zeros if none) and a zero
    U-matrix instead of a trained map."""
    data = finite_rows(vectors)
    default_rows, default_cols = map_shape(len(data))
    rows, cols = rows or default_rows, cols or default_cols
    if is_degenerate(data):
        centre = data.mean(axis=0) if len(data) else np.zeros(data.shape[1])
        return np.tile(centre, (rows, cols, 1)), np.zeros((rows, cols))
    # a neighbourhood a quarter of the map wide at the start shrinks (asymptotic decay) to a third of it
    sigma = max(1.0, max(rows, cols) / 4.0)
    som = MiniSom(rows, cols, data.shape[1], sigma=sigma, learning_rate=0.5,
                  neighborhood_function="gaussian", random_seed=seed)
    som.random_weights_init(data)
    som.train(data, iterations or default_iterations(len(data), rows, cols), random_order=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        umatrix = som.distance_map(scaling="mean")
    return som.get_weights().copy(), np.nan_to_num(umatrix, nan=0.0)
