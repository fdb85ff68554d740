"""From genomes to policies: what each method's genome controls and how its inputs are scaled."""

from __future__ import annotations

import math

import numpy as np

from kat.policies import kinds
from kat.policies.network import compile_network
from kat.policies.table import Policy
from kat.sim.task import Task

CENTRE_MAX = 10.0 * math.sqrt(2.0)  # largest distance to the field centre
PAIR_MAX = 20.0 * math.sqrt(2.0)  # largest distance between two points of the field
ANGLE_MAX = 180.0


def state_scale(n_keepers: int, n_takers: int) -> np.ndarray:
    """Per-input factors that map the Table 5.1 state vector into [0, 1] (distances by the largest
    possible distance, angles by 180 degrees)."""
    k, t = n_keepers, n_takers
    return np.concatenate(
        [
            np.full(k + t, 1.0 / CENTRE_MAX),
            np.full((k - 1) + t + (k - 1), 1.0 / PAIR_MAX),
            np.full(k - 1, 1.0 / ANGLE_MAX),
        ]
    )


VIEW13_SCALE = state_scale(3, 2)


def neat_io(task: Task, neat_inputs: str) -> tuple[int, int]:
    """(inputs, outputs) of a NEAT network in ``task``: 13/3 for the fixed view, else Table 4.3."""
    if neat_inputs == "fixed13":
        return 13, 3
    return task.n_state, task.n_actions


def neat_policy(genome, genome_config, task: Task, neat_inputs: str) -> Policy:
    """A NEAT genome as a compiled network policy over the fixed 13-value view or the full state."""
    if neat_inputs == "fixed13":
        return compile_network(genome, genome_config, kinds.NEAT, f"neat-{genome.key}", VIEW13_SCALE)
    return compile_network(
        genome,
        genome_config,
        kinds.NEAT_FULL,
        f"neat-full-{genome.key}",
        state_scale(task.keepers, task.takers),
    )
