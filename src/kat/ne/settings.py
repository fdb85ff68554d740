"""Neuro-evolution settings (Table 4.4 defaults), validated before any run starts."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from kat.settings import from_mapping

METHODS = ("neat", "hyperneat")
VARIANTS = ("os", "ns", "ons", "gns", "ogn")
NEAT_INPUTS = ("fixed13", "full")
MUTATION_MODES = ("per_gene", "per_offspring")
WEIGHT_INITS = ("gaussian", "uniform")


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
    # how children are mutated (kat.ne.mutation): "per_gene" (neat-python: weight_mutate_rate per weight)
    # or "per_offspring" (the released HyperNEAT pack: one mutation per asexual child, drawn by roulette)
    neat_mutation: str = "per_gene"
    cppn_mutation: str = "per_offspring"
    offspring_weight_prob: float = 0.8  # Mutation.xml MutateWeights (roulette share, per offspring)
    asexual_prob: float = 0.75  # Reproduction.xml AsexualProbability
    offspring_weight_scale: float = 1.0  # multiplies the step sizes of the released weight-mutation kinds
    cppn_conn_add_prob: float = 0.15  # Mutation.xml AddConnection (used by per_offspring CPPNs)
    cppn_conn_delete_prob: float = 0.05  # Mutation.xml DeleteConnection (used by per_offspring CPPNs)
    # initial CPPNs: weights and biases N(0, 1) ("gaussian") or U(-5, 5) ("uniform": RandomizeWeights of
    # the released pack); the LEO locality seed of kat.policies.substrate.add_leo_seed on or off
    cppn_weight_init: str = "gaussian"
    cppn_leo_seed: bool = True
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
    novelty_k: int = 15
    archive_size: int = 1000
    archive_add: int = 10
    novelty_threshold: float = 0.03
    rho: float = 0.6
    gns_c1: float = 1.0
    gns_c2: float = 1.0
    gns_c3: float = 0.4
    passes_max: float = 20.0
    # performance
    normaliser_seconds: float = 18.0

    def __post_init__(self) -> None:
        positive = (
            "pop_size",
            "trials",
            "source_generations",
            "target_generations",
            "max_species",
            "max_species_size",
            "novelty_k",
            "archive_size",
            "max_stagnation",
            "prune_after",
            "prune_generations",
        )
        for name in positive:
            if int(getattr(self, name)) < 1:
                raise ValueError(f"ne.{name} must be at least 1, got {getattr(self, name)!r}")
        probabilities = (
            "weight_mutate_rate",
            "weight_replace_rate",
            "bias_mutate_rate",
            "conn_add_prob",
            "node_add_prob",
            "survival_threshold",
            "rho",
            "prune_conn_delete_prob",
            "prune_node_delete_prob",
            "offspring_weight_prob",
            "asexual_prob",
            "cppn_conn_add_prob",
            "cppn_conn_delete_prob",
        )
        for name in probabilities:
            if not 0.0 <= float(getattr(self, name)) <= 1.0:
                raise ValueError(f"ne.{name} must lie in [0, 1], got {getattr(self, name)!r}")
        if not self.weight_min < self.weight_max:
            raise ValueError(
                f"ne.weight_min ({self.weight_min}) must be below ne.weight_max ({self.weight_max})"
            )
        if self.pop_size < 2:
            raise ValueError(f"ne.pop_size must be at least 2, got {self.pop_size}")
        if self.max_species * self.max_species_size < self.pop_size:
            raise ValueError(
                f"ne.max_species x ne.max_species_size ({self.max_species} x {self.max_species_size}) cannot "
                f"hold ne.pop_size {self.pop_size}"
            )
        for name in ("neat_mutation", "cppn_mutation"):
            if getattr(self, name) not in MUTATION_MODES:
                raise ValueError(f"ne.{name} must be one of {MUTATION_MODES}, got {getattr(self, name)!r}")
        if self.cppn_weight_init not in WEIGHT_INITS:
            raise ValueError(
                f"ne.cppn_weight_init must be one of {WEIGHT_INITS}, got {self.cppn_weight_init!r}"
            )
        if self.neat_inputs not in NEAT_INPUTS:
            raise ValueError(f"ne.neat_inputs must be one of {NEAT_INPUTS}, got {self.neat_inputs!r}")
        for name in (
            "compatibility_threshold",
            "threshold_step",
            "threshold_min",
            "novelty_threshold",
            "normaliser_seconds",
            "passes_max",
            "weight_mutate_power",
            "offspring_weight_scale",
        ):
            if not float(getattr(self, name)) > 0.0:
                raise ValueError(f"ne.{name} must be positive, got {getattr(self, name)!r}")
        if self.elitism < 0 or self.archive_add < 0:
            raise ValueError("ne.elitism and ne.archive_add must be non-negative")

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
