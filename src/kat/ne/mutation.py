"""Per-offspring mutation (the reading of Table 4.4's "mutation rate" in the released HyperNEAT pack).

neat-python mutates every gene independently (``weight_mutate_rate`` per weight, each structural
mutation with its own probability). The thesis's released HyperNEAT program (``Sources/KeepAway/NEAT/
Evolutions.cs`` with ``Executables/Mutation.xml`` and ``Reproduction.xml``) instead makes each child
either a clone of one parent (probability ``asexual_prob``, 0.75) that receives exactly one mutation, or
a crossover of two parents that is not mutated. The one mutation is drawn by a roulette over delete
connection (0.05), add node (0.05), add connection (0.15) and mutate weights (0.8); a structural mutation
that cannot apply falls through to the weight mutation. A weight mutation is one of four kinds, drawn
with probabilities 0.25, 0.25, 0.1, 0.4 (h is the weight bound, 5):

* every weight perturbed by N(0, (0.06 h)^2);
* each weight with probability 0.25 perturbed by N(0, (0.06 h)^2);
* two randomly chosen weights replaced by U(-h, h);
* two randomly chosen weights perturbed by U(-h/4, h/4);

all clamped to [-h, h]. The released CPPN has a bias input with ordinary links; neat-python's node
biases play that role here, so "weights" are the connection weights and the biases of non-input nodes.

:class:`KatGenome` is a ``neat.DefaultGenome`` that behaves exactly like it unless the genome config
carries a :class:`MutationScheme` with ``mode == "per_offspring"`` (set by
:func:`kat.ne.neat_config.make_config`). All draws use neat-python's global ``random``, so runs stay
pure functions of their seed. The structural probabilities are the config's ``node_add_prob``,
``conn_add_prob`` and ``conn_delete_prob``, which the pruning phases of
:class:`kat.ne.species_control.SpeciesControl` switch as before.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import neat

MODES = ("per_gene", "per_offspring")


@dataclass(frozen=True)
class WeightKind:
    """One released weight-mutation kind."""

    probability: float
    proportional: bool  # True: each weight with probability ``amount``; False: ``amount`` random weights
    amount: float
    delta: bool  # perturb (True) or replace (False)
    gaussian: bool  # N(0, sigma) (True) or uniform (False)
    scale: float  # sigma (Gaussian) or half-width (uniform), as a fraction of the weight bound h


# Mutation.xml's four kinds with Evolutions.cs's step sizes (WeightRange 10, i.e. h = 5): proportional
# Gaussian deltas use sigma 0.3 = 0.06 h; counted uniform deltas +-WeightRange/8 = h/4; counted
# replacements (Normal = false) U(-h, h).
RELEASED_WEIGHT_KINDS = (
    WeightKind(0.25, True, 1.0, True, True, 0.06),
    WeightKind(0.25, True, 0.25, True, True, 0.06),
    WeightKind(0.10, False, 2, False, False, 1.0),
    WeightKind(0.40, False, 2, True, False, 0.25),
)


@dataclass(frozen=True)
class MutationScheme:
    """How children are made: ``per_gene`` (neat-python) or ``per_offspring`` (released HyperNEAT)."""

    mode: str = "per_gene"
    weight_prob: float = 0.8  # the roulette share of the weight mutation
    asexual_prob: float = 0.75
    mutate_crossover: bool = False  # the released code does not mutate crossover children
    kinds: tuple[WeightKind, ...] = RELEASED_WEIGHT_KINDS

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mutation mode must be one of {MODES}, got {self.mode!r}")
        for name in ("weight_prob", "asexual_prob"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must lie in [0, 1], got {getattr(self, name)!r}")


def _clamp(v: float, h: float) -> float:
    return -h if v < -h else (h if v > h else v)


class KatGenome(neat.DefaultGenome):
    """``neat.DefaultGenome`` with the optional per-offspring mutation of the released HyperNEAT code."""

    def configure_crossover(self, genome1, genome2, config):
        scheme = getattr(config, "kat_mutation", None)
        if scheme is None or scheme.mode != "per_offspring":
            return super().configure_crossover(genome1, genome2, config)
        if genome1 is genome2 or random.random() < scheme.asexual_prob:
            super().configure_crossover(genome1, genome1, config)  # a copy of genome1's genes
            self.kat_asexual = True
        else:
            super().configure_crossover(genome1, genome2, config)
            self.kat_asexual = False
        return None

    def mutate(self, config):
        scheme = getattr(config, "kat_mutation", None)
        if scheme is None or scheme.mode != "per_offspring":
            return super().mutate(config)
        asexual = getattr(self, "kat_asexual", True)
        if hasattr(self, "kat_asexual"):
            del self.kat_asexual  # a per-child flag; never carried into the next generation
        if not asexual and not scheme.mutate_crossover:
            return None
        self.mutate_one(config, scheme)
        return None

    def mutate_one(self, config, scheme: MutationScheme) -> str:
        """Apply exactly one mutation (roulette of Evolutions.MutateGenome); returns its name."""
        p_del, p_node, p_conn = config.conn_delete_prob, config.node_add_prob, config.conn_add_prob
        p_node_del = config.node_delete_prob
        r = random.random() * (p_del + p_node_del + p_node + p_conn + scheme.weight_prob)
        size = (len(self.nodes), len(self.connections))
        if r < p_del:
            self.mutate_delete_connection()
            if (len(self.nodes), len(self.connections)) != size:
                return "delete_connection"
        elif r < p_del + p_node_del:
            if self.mutate_delete_node(config) != -1:
                return "delete_node"
        elif r < p_del + p_node_del + p_node:
            self.mutate_add_node(config)
            if (len(self.nodes), len(self.connections)) != size:
                return "add_node"
        elif r < p_del + p_node_del + p_node + p_conn:
            before = (len(self.connections), sum(c.enabled for c in self.connections.values()))
            self.mutate_add_connection(config)
            if (len(self.connections), sum(c.enabled for c in self.connections.values())) != before:
                return "add_connection"
        self.mutate_weights(config, scheme)
        return "weights"

    def mutate_weights(self, config, scheme: MutationScheme) -> None:
        """One released weight-mutation kind over the connection weights and the non-input node biases."""
        total = sum(k.probability for k in scheme.kinds)
        r = random.random() * total
        kind = scheme.kinds[-1]
        for k in scheme.kinds:
            r -= k.probability
            if r <= 0.0:
                kind = k
                break
        # (object, attribute, bound) for every mutable parameter, in a fixed order
        params = [(cg, "weight", config.weight_max_value) for _, cg in sorted(self.connections.items())]
        params += [(ng, "bias", config.bias_max_value) for _, ng in sorted(self.nodes.items())]
        if not params:
            return
        if kind.proportional:
            chosen = [p for p in params if kind.amount >= 1.0 or random.random() < kind.amount]
        else:
            chosen = [params[random.randrange(len(params))] for _ in range(int(kind.amount))]
        for obj, attr, h in chosen:
            width = kind.scale * h
            step = random.gauss(0.0, width) if kind.gaussian else random.uniform(-width, width)
            value = getattr(obj, attr) + step if kind.delta else step
            setattr(obj, attr, _clamp(value, h))
