"""Topological complexity of a genome (eq. 4.3: nodes plus connections)."""

from __future__ import annotations


def complexity(genome, genome_config) -> tuple[int, int, int]:
    """(nodes, enabled connections, hidden nodes); nodes count inputs, outputs and hidden nodes."""
    n_outputs = len(genome_config.output_keys)
    nodes = len(genome.nodes) + len(genome_config.input_keys)
    connections = sum(1 for cg in genome.connections.values() if cg.enabled)
    return nodes, connections, len(genome.nodes) - n_outputs
