"""Genotypic distance (thesis eq. 3.13), sparseness (eq. 3.14) and exploration (eq. 3.15).

Genes are neat-python 2.0.0 connection genes matched by innovation number: 2.0.0 stores one on
every `DefaultConnectionGene` (`gene.innovation`, an int required by its constructor, assigned by
`neat.innovation.InnovationTracker`), so no project-level registry is needed. Node genes carry no
innovation number and are not counted, as in NEAT's compatibility distance.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from kat.search.archive import DEFAULT_K, mean_knn_distance

# Stanley & Miikkulainen (2002), the NEAT paper cited for eq. 3.13: c1 = c2 = 1.0, c3 = 0.4.
C1, C2, C3 = 1.0, 1.0, 0.4

Normaliser = int | Literal["population", "pair"]
_EMPTY_MAX = np.iinfo(np.int64).min  # "highest innovation" of a genome without connection genes


@dataclass(frozen=True, eq=False)
class GenomeGenes:
    """A genome's connection genes as sorted (innovation, weight) arrays: compact, immutable and
    picklable, so it can be archived and compared without the neat-python genome object."""

    innovations: np.ndarray  # int64, strictly increasing
    weights: np.ndarray  # float64, same order

    def __post_init__(self) -> None:
        inn = np.asarray(self.innovations, dtype=np.int64)
        w = np.asarray(self.weights, dtype=np.float64)
        if inn.ndim != 1 or inn.shape != w.shape:
            raise ValueError("innovations and weights must be 1-D arrays of equal length")
        order = np.argsort(inn, kind="stable")
        inn, w = inn[order], w[order]
        if inn.size > 1 and np.any(inn[1:] == inn[:-1]):
            # Two genes with one innovation number: an innovation tracker was restarted (e.g. a naive
            # population transfer, see reference/neat-python.md); matching would be meaningless.
            raise ValueError("a genome has two connection genes with the same innovation number")
        inn.setflags(write=False)
        w.setflags(write=False)
        object.__setattr__(self, "innovations", inn)
        object.__setattr__(self, "weights", w)

    def __len__(self) -> int:
        return int(self.innovations.size)

    @property
    def max_innovation(self) -> int:
        return int(self.innovations[-1]) if self.innovations.size else int(_EMPTY_MAX)


def genome_genes(genome: Any) -> GenomeGenes:
    """`GenomeGenes` of a neat-python genome (all connection genes, enabled or not, as in NEAT), or
    the argument itself if it already is one."""
    if isinstance(genome, GenomeGenes):
        return genome
    genes = list(genome.connections.values())
    return GenomeGenes(
        np.fromiter((g.innovation for g in genes), dtype=np.int64, count=len(genes)),
        np.fromiter((g.weight for g in genes), dtype=np.float64, count=len(genes)),
    )


def longest_genome(genomes: Iterable[Any]) -> int:
    """Number of connection genes of the longest genome (eq. 3.13's N)."""
    return max((len(genome_genes(g)) for g in genomes), default=0)


def _combine(excess, disjoint, wbar, n, c1: float, c2: float, c3: float):
    # N = 0 only when both genomes are empty, and then E = D = 0: the structural terms are 0.
    n_safe = np.where(n > 0, n, 1)
    return (c1 * excess + c2 * disjoint) / n_safe + c3 * wbar


def genotypic_distance(
    a: Any,
    b: Any,
    *,
    normaliser: int | Literal["pair"],
    c1: float = C1,
    c2: float = C2,
    c3: float = C3,
) -> float:
    """Eq. 3.13 for one pair: c1*E/N + c2*D/N + c3*W_bar. E counts genes above the other genome's
    highest innovation number, D the other unmatched genes, W_bar is the mean |weight difference|
    over matching genes (0 if none). N is an int (the population's longest genome, `longest_genome`)
    or "pair" for the longer of the two. Reference implementation; use `pairwise_genotypic_distances`
    for populations."""
    ga, gb = genome_genes(a), genome_genes(b)
    wa = dict(zip(ga.innovations.tolist(), ga.weights.tolist(), strict=True))
    wb = dict(zip(gb.innovations.tolist(), gb.weights.tolist(), strict=True))
    matching = wa.keys() & wb.keys()
    excess = sum(1 for i in wa if i not in wb and i > gb.max_innovation) + sum(
        1 for i in wb if i not in wa and i > ga.max_innovation
    )
    disjoint = len(wa) + len(wb) - 2 * len(matching) - excess
    wbar = sum(abs(wa[i] - wb[i]) for i in matching) / len(matching) if matching else 0.0
    if normaliser == "pair":
        n = max(len(ga), len(gb))
    elif isinstance(normaliser, int | np.integer) and not isinstance(normaliser, bool):
        n = int(normaliser)
    else:
        raise ValueError(f"normaliser must be 'pair' or an int (use longest_genome), got {normaliser!r}")
    return float(_combine(excess, disjoint, wbar, n, c1, c2, c3))


def pairwise_genotypic_distances(
    population: Sequence[Any],
    others: Sequence[Any] | None = None,
    *,
    normaliser: Normaliser = "population",
    c1: float = C1,
    c2: float = C2,
    c3: float = C3,
) -> np.ndarray:
    """(len(population), len(others)) matrix of eq. 3.13 (others defaults to population).

    normaliser: "population" (default, the thesis text) = the longest genome in `population`, which
    is the current generation when `others` is the archive, so all distances of one generation share
    one N; "pair" = the longer genome of each pair; or an int.

    Vectorised: matching genes are counted by a presence-matrix product over the innovations of
    `population`, excess genes by binary search against each genome's highest innovation, and the
    weight term with one small gather per row.
    """
    pop = [genome_genes(g) for g in population]
    oth = pop if others is None else [genome_genes(g) for g in others]
    n_a, n_b = len(pop), len(oth)
    if n_a == 0 or n_b == 0:
        return np.zeros((n_a, n_b))
    len_a = np.array([len(g) for g in pop], dtype=np.int64)
    len_b = np.array([len(g) for g in oth], dtype=np.int64)
    max_a = np.array([g.max_innovation for g in pop], dtype=np.int64)
    max_b = np.array([g.max_innovation for g in oth], dtype=np.int64)

    # Columns: innovations present in `population`; genes of `others` outside them cannot match.
    cols = np.unique(np.concatenate([g.innovations for g in pop]))
    present_b = np.zeros((n_b, cols.size), dtype=np.float64)
    weight_b = np.zeros((n_b, cols.size), dtype=np.float64)
    for j, g in enumerate(oth):
        pos = np.searchsorted(cols, g.innovations)
        ok = pos < cols.size
        ok[ok] = cols[pos[ok]] == g.innovations[ok]
        present_b[j, pos[ok]] = 1.0
        weight_b[j, pos[ok]] = g.weights[ok]

    matching = np.zeros((n_a, n_b))
    wsum = np.zeros((n_a, n_b))
    above_a = np.empty((n_a, n_b), dtype=np.int64)  # genes of a above b's highest innovation
    for i, g in enumerate(pop):
        idx = np.searchsorted(cols, g.innovations)
        pb = present_b[:, idx]
        matching[i] = pb.sum(axis=1)
        wsum[i] = (np.abs(weight_b[:, idx] - g.weights) * pb).sum(axis=1)
        above_a[i] = len(g) - np.searchsorted(g.innovations, max_b, side="right")
    above_b = np.empty((n_a, n_b), dtype=np.int64)  # genes of b above a's highest innovation
    for j, g in enumerate(oth):
        above_b[:, j] = len(g) - np.searchsorted(g.innovations, max_a, side="right")

    # A gene above the other genome's maximum can never match, so excess needs no matching correction.
    excess = above_a + above_b
    disjoint = len_a[:, None] + len_b[None, :] - 2 * matching - excess
    wbar = np.divide(wsum, matching, out=np.zeros_like(wsum), where=matching > 0)
    if normaliser == "pair":
        n = np.maximum(len_a[:, None], len_b[None, :])
    elif normaliser == "population":
        n = np.full((n_a, n_b), int(len_a.max()))
    elif isinstance(normaliser, int | np.integer) and not isinstance(normaliser, bool):
        n = np.full((n_a, n_b), int(normaliser))
    else:
        raise ValueError(f"normaliser must be 'population', 'pair' or an int, got {normaliser!r}")
    return _combine(excess, disjoint, wbar, n, c1, c2, c3)


def sparseness(
    population_distances: np.ndarray, archive_distances: np.ndarray | None = None, k: int = DEFAULT_K
) -> np.ndarray:
    """Eq. 3.14: mean genotypic distance of each genome to its k nearest neighbours among the rest of
    the population and the archive (all of them when fewer than k)."""
    return mean_knn_distance(population_distances, archive_distances, k)


def exploration(sparseness_values: np.ndarray) -> float:
    """Eq. 3.15: the population's mean sparseness E_g(n)."""
    values = np.asarray(sparseness_values, dtype=np.float64)
    return float(values.mean()) if values.size else 0.0
