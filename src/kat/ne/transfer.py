"""Population transfer for full-input NEAT (Table 4.3): the mapping of Algorithms 1 and 2.

A source network over task (K, T)'s full state becomes a network over the target's larger state: every
input and output with a counterpart keeps its links and weights (Algorithm 1); inputs and outputs with
no counterpart (the new teammates, takers and passes) are connected straight to the outputs / from the
inputs with random weights (Algorithm 2). Hidden nodes keep their identity: their ids move up by the
number of new outputs, the same for every genome, so that historical markings still line up.
The fixed 13-input NEAT and HyperNEAT need no mapping: their genomes run unchanged in every task.
"""

from __future__ import annotations

import copy
import random

from kat.sim.task import Task

TRANSFER_MUTATION = "transfer_mapping"  # innovation-tracker tag: one innovation per new (in, out) link


def state_labels(task: Task) -> list[tuple[str, int]]:
    """The meaning of each full-state input (Table 5.1 order) as (group, index)."""
    k, t = task.keepers, task.takers
    return ([("keeper_centre", i) for i in range(1, k + 1)] + [("taker_centre", j) for j in range(1, t + 1)]
            + [("keeper_dist", i) for i in range(2, k + 1)] + [("taker_dist", j) for j in range(1, t + 1)]
            + [("keeper_open", i) for i in range(2, k + 1)] + [("keeper_angle", i) for i in range(2, k + 1)])


def input_mapping(source: Task, target: Task) -> dict[int, int]:
    """Source input node id -> target input node id for inputs that mean the same thing."""
    where = {label: i for i, label in enumerate(state_labels(target))}
    return {-(i + 1): -(where[label] + 1) for i, label in enumerate(state_labels(source)) if label in where}


def map_genome(genome, source: Task, target: Task, genome_config, n_source_outputs: int) -> None:
    """Rewrite ``genome`` in place from the source task's full state to the target's (Algorithms 1-2).
    New links take innovation numbers from ``genome_config.innovation_tracker`` and weights from
    neat-python's initialiser (the global ``random`` stream, seeded by the run)."""
    n_new_outputs = target.n_actions - n_source_outputs
    inputs = input_mapping(source, target)

    def node_id(key: int) -> int:
        if key < 0:
            return inputs[key]
        return key if key < n_source_outputs else key + n_new_outputs

    old_connections = genome.connections
    genome.nodes = {node_id(k): _renamed(n, node_id(k)) for k, n in genome.nodes.items()}
    genome.connections = {}
    for (a, b), gene in old_connections.items():
        new = copy.copy(gene)
        new.key = (node_id(a), node_id(b))
        genome.connections[new.key] = new
    new_outputs = list(range(n_source_outputs, target.n_actions))
    for key in new_outputs:
        genome.nodes[key] = genome.create_node(genome_config, key)
    mapped_inputs = set(inputs.values())
    new_inputs = [k for k in genome_config.input_keys if k not in mapped_inputs]
    tracker = genome_config.innovation_tracker
    links = [(a, b) for a in new_inputs for b in genome_config.output_keys]
    links += [(a, b) for b in new_outputs for a in genome_config.input_keys if a in mapped_inputs]
    for a, b in links:
        if (a, b) not in genome.connections:
            gene = genome.create_connection(genome_config, a, b,
                                            tracker.get_innovation_number(a, b, TRANSFER_MUTATION))
            genome.connections[(a, b)] = gene


def _renamed(node, key: int):
    node = copy.copy(node)
    node.key = key
    return node


def map_population(genomes: dict, source: Task, target: Task, genome_config, n_source_outputs: int,
                   seed: int) -> dict:
    """A mapped deep copy of a full-input NEAT population (genomes in key order, ``random`` seeded)."""
    if target.keepers < source.keepers or target.takers < source.takers:
        raise ValueError(f"cannot transfer from {source.name} to the smaller task {target.name}")
    random.seed(seed)
    mapped = {}
    for key in sorted(genomes):
        genome = copy.deepcopy(genomes[key])
        map_genome(genome, source, target, genome_config, n_source_outputs)
        mapped[key] = genome
    return mapped
