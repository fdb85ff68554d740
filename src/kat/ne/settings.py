"""Neuro-evolution settings (Table 4.4 defaults), validated before any run starts."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from kat.layout import METHODS, VARIANTS  # noqa: F401  (kat.ne.settings.METHODS, .VARIANTS)
from kat.search.archive import DEFAULT_K, DEFAULT_MAX_ADDED, DEFAULT_MAX_SIZE, DEFAULT_THRESHOLD
from kat.search.genotypic import C1, C2, C3
from kat.search.scores import DEFAULT_RHO
from kat.settings import from_mapping

NEAT_INPUTS = ("fixed13", "full")


@dataclass(frozen=True)
class NESettings:
    """Everything an evolutionary run needs besides (method, variant, task, seed)."""

    pop_size: int = 150
    trials: int = 30
    source_generations: int = 30
    target_generations: int = 100
    # mutation (Table 4.4: Gaussian, rate 0.05, weights in [-5, 5])
    weight_mutate_rate: float = 0.05
    weight_mutate_power: float = 0.5
    weight_replace_rate: float = 0.01
    weight_min: float = -5.0
    weight_max: float = 5.0
    bias_mutate_rate: float = 0.05
    conn_add_prob: float = 0.1
    node_add_prob: float = 0.05
    # selection and speciation (Table 4.4)
    survival_threshold: float = 0.2
    elitism: int = 1
    compatibility_threshold: float = 3.0
    compatibility_disjoint_coefficient: float = 1.0
    compatibility_weight_coefficient: float = 0.4
    max_species: int = 10
    max_species_size: int = 30
    threshold_step: float = 0.3
    threshold_min: float = 0.3
    max_stagnation: int = 15
    # SharpNEAT-style pruning (§3.1): simplify after this many generations without a new best objective
    prune_after: int = 10
    prune_generations: int = 5
    prune_conn_delete_prob: float = 0.3
    prune_node_delete_prob: float = 0.1
    # NEAT controller
    neat_inputs: str = "fixed13"
    neat_activation: str = "sigmoid"
    # searches (§3.4, Table 4.4)
    novelty_k: int = DEFAULT_K
    archive_size: int = DEFAULT_MAX_SIZE
    archive_add: int = DEFAULT_MAX_ADDED
    novelty_threshold: float = DEFAULT_THRESHOLD
    rho: float = DEFAULT_RHO
    gns_c1: float = C1
    gns_c2: float = C2
    gns_c3: float = C3
    passes_max: float = 20.0
    # performance
    normaliser_seconds: float = 18.0

    def __post_init__(self) -> None:
        # the rules of every key are declared once, in kat.validation (which imports this module)
        from kat.validation import ConfigError, check_section

        # variants=(): which searches will run is not known here (novelty_k is checked against the
        # population with the study's variants, by kat.validation.check_config)
        problems = check_section("ne", self.to_dict(), variants=())
        if problems:
            raise ConfigError(problems, "ne settings")

    @classmethod
    def from_dict(cls, values: dict | None) -> NESettings:
        return from_mapping(cls, values, "ne setting(s)")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def replace(self, **changes) -> NESettings:
        return dataclasses.replace(self, **changes)


def check_method_variant(method: str, variant: str) -> None:
    """Raise a clear error for an unknown method or variant."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; allowed: {list(METHODS)}")
    if variant not in VARIANTS:
        raise ValueError(f"unknown variant {variant!r}; allowed: {list(VARIANTS)}")
