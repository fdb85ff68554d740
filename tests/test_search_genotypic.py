"""Genotypic distance (eq. 3.13) on real neat-python 2.0.0 genomes, sparseness (eq. 3.14)."""


import neat
import numpy as np
import pytest

from kat.search import (
    GenomeGenes,
    exploration,
    genome_genes,
    genotypic_distance,
    longest_genome,
    pairwise_genotypic_distances,
    sparseness,
)

# Every key neat-python 2.0.0 reads (reference/neat-python.md: a missing key fails, typos pass silently).
NEAT_CONFIG = {
    "NEAT": {
        "fitness_criterion": "max", "fitness_threshold": "1e9", "pop_size": "10",
        "reset_on_extinction": "False", "no_fitness_termination": "True",
    },
    "DefaultGenome": {
        "num_inputs": "3", "num_outputs": "1", "num_hidden": "0", "feed_forward": "True",
        "initial_connection": "full_direct",
        "compatibility_disjoint_coefficient": "1.0", "compatibility_weight_coefficient": "0.5",
        "conn_add_prob": "0.5", "conn_delete_prob": "0.5", "node_add_prob": "0.2", "node_delete_prob": "0.2",
        "activation_default": "sigmoid", "activation_options": "sigmoid", "activation_mutate_rate": "0.0",
        "aggregation_default": "sum", "aggregation_options": "sum", "aggregation_mutate_rate": "0.0",
        "bias_init_mean": "0.0", "bias_init_stdev": "1.0", "bias_init_type": "gaussian",
        "bias_max_value": "5.0", "bias_min_value": "-5.0", "bias_mutate_power": "0.5",
        "bias_mutate_rate": "0.7", "bias_replace_rate": "0.1",
        "response_init_mean": "1.0", "response_init_stdev": "0.0", "response_init_type": "gaussian",
        "response_max_value": "5.0", "response_min_value": "-5.0", "response_mutate_power": "0.0",
        "response_mutate_rate": "0.0", "response_replace_rate": "0.0",
        "weight_init_mean": "0.0", "weight_init_stdev": "1.0", "weight_init_type": "gaussian",
        "weight_max_value": "5.0", "weight_min_value": "-5.0", "weight_mutate_power": "0.5",
        "weight_mutate_rate": "0.8", "weight_replace_rate": "0.1",
        "enabled_default": "True", "enabled_mutate_rate": "0.01",
        "enabled_rate_to_true_add": "0.0", "enabled_rate_to_false_add": "0.0",
    },
    "DefaultSpeciesSet": {"compatibility_threshold": "3.0"},
    "DefaultStagnation": {"species_fitness_func": "max", "max_stagnation": "15", "species_elitism": "0"},
    "DefaultReproduction": {"elitism": "1", "survival_threshold": "0.2", "min_species_size": "1"},
}

# A fixed innovation -> connection key table, as one InnovationTracker would assign them.
# Inputs -1..-3, output 0, hidden 1 and 2.
KEYS = {1: (-1, 0), 2: (-2, 0), 3: (-3, 0), 4: (-1, 1), 5: (1, 0), 6: (-2, 2), 7: (2, 0), 8: (-3, 1)}


@pytest.fixture(scope="module")
def genome_config(tmp_path_factory):
    path = tmp_path_factory.mktemp("neat") / "neat.ini"
    path.write_text("".join(
        f"[{section}]\n" + "".join(f"{k} = {v}\n" for k, v in keys.items()) + "\n"
        for section, keys in NEAT_CONFIG.items()
    ))
    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                         neat.DefaultStagnation, str(path))
    return config.genome_config


def make_genome(cfg, genes, key=0, disabled=()):
    """A real neat-python genome with connection genes {innovation: weight} (keys from KEYS)."""
    g = neat.DefaultGenome(key)
    for node in (0, 1, 2):
        g.nodes[node] = g.create_node(cfg, node)
    for inn, w in genes.items():
        g.add_connection(cfg, *KEYS[inn], float(w), inn not in disabled, innovation=inn)
    return g


def test_neat_2_stores_innovation_on_connection_genes(genome_config):
    g = make_genome(genome_config, {1: 0.5, 5: -1.0})
    assert sorted(c.innovation for c in g.connections.values()) == [1, 5]
    genes = genome_genes(g)
    assert genes.innovations.tolist() == [1, 5]
    assert genes.weights.tolist() == [0.5, -1.0]
    assert genome_genes(genes) is genes


def test_excess_disjoint_and_weights(genome_config):
    # a = {1,2,3,4,5}, b = {1,2,4,6,7}: a's 3 and 5 are inside b's range (max 7) -> D = 2; b's 6 and 7 are
    # above a's max 5 -> E = 2; matching 1, 2, 4 with |dw| 0.5, 0, 1.0 -> W = 0.5.
    a = make_genome(genome_config, {1: 0.5, 2: -1.0, 3: 0.1, 4: 2.0, 5: 0.3})
    b = make_genome(genome_config, {1: 1.0, 2: -1.0, 4: 1.0, 6: 4.0, 7: -4.0}, key=1)
    # pair N = 5: 2/5 + 2/5 + 0.4*0.5
    assert genotypic_distance(a, b, normaliser="pair") == pytest.approx(1.0)
    assert genotypic_distance(b, a, normaliser="pair") == pytest.approx(1.0)
    # population N = 10: 2/10 + 2/10 + 0.2
    assert genotypic_distance(a, b, normaliser=10) == pytest.approx(0.6)
    # c1 = 2, c2 = 0.5, c3 = 1: 4/5 + 1/5 + 0.5
    assert genotypic_distance(a, b, normaliser="pair", c1=2.0, c2=0.5, c3=1.0) == pytest.approx(1.5)


def test_excess_versus_disjoint_by_innovation(genome_config):
    # a = {1,2,3} (max 3), b = {1,4} (max 4): a's 2, 3 < 4 -> disjoint (D = 2); b's 4 > 3 -> excess (E = 1).
    a = make_genome(genome_config, {1: 0.0, 2: 0.0, 3: 0.0})
    b = make_genome(genome_config, {1: 0.0, 4: 0.0})
    assert genotypic_distance(a, b, normaliser="pair", c1=1, c2=0, c3=0) == pytest.approx(1 / 3)
    assert genotypic_distance(a, b, normaliser="pair", c1=0, c2=1, c3=0) == pytest.approx(2 / 3)
    assert genotypic_distance(a, b, normaliser="pair", c1=0, c2=0, c3=1) == 0.0


def test_disabled_genes_count_and_same_key_new_innovation_does_not_match(genome_config):
    a = make_genome(genome_config, {1: 1.0, 2: 0.0}, disabled=(2,))
    b = make_genome(genome_config, {1: 0.0, 2: 3.0})
    # matching 1 and 2 (2 disabled in a): W = (1 + 3)/2 -> 0.4 * 2
    assert genotypic_distance(a, b, normaliser="pair") == pytest.approx(0.8)
    # the connection (-1, 0) re-created in a later generation gets a new innovation number (9): no match,
    # so b's 1 and 2 are disjoint, a's 9 is excess -> (1 + 2)/2 + 0
    c = neat.DefaultGenome(5)
    c.add_connection(genome_config, -1, 0, 1.0, True, innovation=9)
    assert genotypic_distance(c, b, normaliser="pair") == pytest.approx(1.5)


def test_empty_genomes(genome_config):
    empty = make_genome(genome_config, {})
    b = make_genome(genome_config, {1: 1.0, 2: 1.0})
    assert genotypic_distance(empty, b, normaliser="pair") == pytest.approx(1.0)  # E = 2, N = 2
    assert genotypic_distance(empty, empty, normaliser="pair") == 0.0
    np.testing.assert_array_equal(pairwise_genotypic_distances([empty, empty]), np.zeros((2, 2)))


def test_longest_genome_and_normaliser_validation(genome_config):
    pop = [make_genome(genome_config, {1: 0, 2: 0}), make_genome(genome_config, {1: 0, 2: 0, 3: 0, 8: 0})]
    assert longest_genome(pop) == 4
    assert longest_genome([]) == 0
    with pytest.raises(ValueError, match="normaliser"):
        genotypic_distance(pop[0], pop[1], normaliser="population")
    with pytest.raises(ValueError, match="normaliser"):
        pairwise_genotypic_distances(pop, normaliser="longest")


def test_population_normaliser_uses_the_longest_genome(genome_config):
    # a = {1,2}, b = {1,2,3,8} (longest, 4 genes): E = 2 (3, 8 > 2), N = 4 -> 0.5; c = {1}: vs a E = 1.
    pop = [make_genome(genome_config, {1: 0, 2: 0}), make_genome(genome_config, {1: 0, 2: 0, 3: 0, 8: 0}),
           make_genome(genome_config, {1: 0})]
    d = pairwise_genotypic_distances(pop)
    np.testing.assert_allclose(d, [[0, 2 / 4, 1 / 4], [2 / 4, 0, 3 / 4], [1 / 4, 3 / 4, 0]])
    d_pair = pairwise_genotypic_distances(pop, normaliser="pair")
    np.testing.assert_allclose(d_pair, [[0, 2 / 4, 1 / 2], [2 / 4, 0, 3 / 4], [1 / 2, 3 / 4, 0]])


def test_duplicate_innovations_rejected():
    with pytest.raises(ValueError, match="same innovation"):
        GenomeGenes(np.array([3, 1, 3]), np.array([0.0, 0.0, 1.0]))
    g = GenomeGenes(np.array([5, 1]), np.array([2.0, 1.0]))
    assert g.innovations.tolist() == [1, 5] and g.weights.tolist() == [1.0, 2.0]
    assert not g.innovations.flags.writeable


def random_population(rng, n, n_innov, mean_genes):
    pop = []
    for _ in range(n):
        size = int(rng.integers(0, 2 * mean_genes + 1))
        inn = rng.choice(np.arange(1, n_innov + 1), size=min(size, n_innov), replace=False)
        pop.append(GenomeGenes(inn, rng.uniform(-5, 5, inn.size)))
    return pop


@pytest.mark.parametrize("normaliser", ["population", "pair", 37])
def test_vectorised_equals_pairwise_function(normaliser):
    rng = np.random.default_rng(7)
    pop = random_population(rng, 25, 60, 12) + [GenomeGenes(np.array([], dtype=np.int64), np.array([]))]
    # the archive reaches innovations (up to 90) and sizes the population does not have
    archive = random_population(rng, 15, 90, 20)
    n = longest_genome(pop) if normaliser == "population" else normaliser
    for others in (None, archive):
        got = pairwise_genotypic_distances(pop, others, normaliser=normaliser, c1=1.3, c2=0.7, c3=0.4)
        cols = pop if others is None else others
        want = np.array([[genotypic_distance(a, b, normaliser=n, c1=1.3, c2=0.7, c3=0.4) for b in cols]
                         for a in pop])
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_vectorised_accepts_neat_genomes(genome_config):
    genes = [{1: 0.5, 2: -1.0, 3: 0.1, 4: 2.0, 5: 0.3}, {1: 1.0, 2: -1.0, 4: 1.0, 6: 4.0, 7: -4.0}, {8: 1.0}]
    pop = [make_genome(genome_config, g, key=i) for i, g in enumerate(genes)]
    d = pairwise_genotypic_distances(pop, normaliser="pair")
    assert d[0, 1] == pytest.approx(1.0)
    np.testing.assert_allclose(d, d.T)
    np.testing.assert_array_equal(np.diag(d), 0.0)


def test_pairwise_150_genomes_matches_the_pairwise_function():
    # speed is measured by `python -m kat.bench controllers`, not asserted here
    rng = np.random.default_rng(1)
    pop = random_population(rng, 150, 300, 50)
    d = pairwise_genotypic_distances(pop)
    assert d.shape == (150, 150)
    n = max(len(g) for g in pop)
    for i, j in [(0, 1), (3, 77), (149, 12)]:
        assert d[i, j] == pytest.approx(genotypic_distance(pop[i], pop[j], normaliser=n), abs=1e-12)


def test_sparseness_hand_computed():
    d = np.array([[0.0, 1.0, 2.0], [1.0, 0.0, 4.0], [2.0, 4.0, 0.0]])
    np.testing.assert_allclose(sparseness(d, k=1), [1.0, 1.0, 2.0])
    np.testing.assert_allclose(sparseness(d, k=2), [1.5, 2.5, 3.0])
    np.testing.assert_allclose(sparseness(d), [1.5, 2.5, 3.0])  # k = 15 > 2 neighbours: all of them
    arch = np.array([[0.5], [5.0], [1.0]])
    s = sparseness(d, arch, k=2)  # row 0: 0.5, 1; row 1: 1, 4; row 2: 1, 2
    np.testing.assert_allclose(s, [0.75, 2.5, 1.5])
    assert exploration(s) == pytest.approx((0.75 + 2.5 + 1.5) / 3)
    assert exploration(np.array([])) == 0.0
