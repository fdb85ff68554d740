"""Compiled NEAT networks equal neat-python's activation; NEAT policies run inside the episode kernel."""

from __future__ import annotations

import neat
import numpy as np
import pytest

from kat.ne.controllers import VIEW13_SCALE, neat_policy, state_scale
from kat.ne.neat_config import genome_section, make_config
from kat.ne.settings import NESettings
from kat.policies import PolicyTable
from kat.policies.network import activate_network
from kat.sim import Task, evaluate


@pytest.fixture(scope="module")
def mutated_population():
    settings = NESettings(pop_size=40, conn_add_prob=0.6, node_add_prob=0.6)
    config = make_config(settings, genome_section(settings, 13, 3, "sigmoid"))
    population = neat.Population(config, seed=3)
    genomes = list(population.population.values())
    for genome in genomes:
        for _ in range(10):
            genome.mutate(config.genome_config)
    return config, genomes


def test_compiled_network_equals_neat_python(mutated_population):
    config, genomes = mutated_population
    assert max(len(g.nodes) for g in genomes) > 5  # hidden nodes take part
    inputs = np.random.default_rng(0).uniform(0, 1, (40, 13))
    for genome in genomes:
        policy = neat_policy(genome, config.genome_config, Task(3, 2), "fixed13")
        net = neat.nn.FeedForwardNetwork.create(genome, config)
        expected = np.array([net.activate(list(x * VIEW13_SCALE)) for x in inputs])
        np.testing.assert_allclose(activate_network(policy, inputs), expected, rtol=0, atol=1e-12)


def test_hidden_nodes_change_the_output(mutated_population):
    config, genomes = mutated_population
    genome = max(genomes, key=lambda g: len(g.nodes))
    policy = neat_policy(genome, config.genome_config, Task(3, 2), "fixed13")
    x = np.random.default_rng(1).uniform(0, 1, (20, 13))
    before = activate_network(policy, x)
    hidden = [k for k in genome.nodes if k >= 3]
    genome.nodes[hidden[0]].bias += 3.0
    after = activate_network(neat_policy(genome, config.genome_config, Task(3, 2), "fixed13"), x)
    genome.nodes[hidden[0]].bias -= 3.0
    assert not np.allclose(before, after)


def test_state_scale_maps_inputs_into_unit_range():
    scale = state_scale(6, 5)
    assert scale.shape == (31,)
    assert scale[0] == pytest.approx(1 / (10 * np.sqrt(2)))
    assert scale[11] == pytest.approx(1 / (20 * np.sqrt(2)))
    assert scale[-1] == pytest.approx(1 / 180)
    np.testing.assert_array_equal(VIEW13_SCALE, state_scale(3, 2))


@pytest.mark.parametrize("task", ["3v2", "6v5"])
def test_neat_policies_play_in_the_kernel(mutated_population, task):
    config, genomes = mutated_population
    policies = [neat_policy(g, config.genome_config, Task.parse(task), "fixed13") for g in genomes[:10]]
    result = evaluate(task, PolicyTable.pack(policies), 100, seed=2)
    assert result.hold_cycles.min() > 0
    again = evaluate(task, PolicyTable.pack(policies), 100, seed=2)
    np.testing.assert_array_equal(result.hold_cycles, again.hold_cycles)
    # networks differ, so their episodes do
    assert len(set(result.hold_cycles.reshape(10, 10).sum(axis=1).tolist())) > 1


def test_full_input_networks_use_the_tasks_state():
    settings = NESettings(pop_size=5, neat_inputs="full")
    config = make_config(settings, genome_section(settings, 19, 4, "sigmoid"))
    genome = next(iter(neat.Population(config, seed=1).population.values()))
    policy = neat_policy(genome, config.genome_config, Task(4, 3), "full")
    assert policy.ints[0] == 19 and policy.ints[1] == 4
    assert evaluate("4v3", policy, 20, seed=1).hold_cycles.min() > 0
