"""Benchmark of CPPN-to-substrate builds (160,000 + 400 CPPN queries per genome) for random CPPNs."""

from __future__ import annotations

import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numba as nb
import numpy as np

from kat.policies.network import network_outputs
from kat.policies.substrate_decode import expressed_weight

_OTHER_SECTIONS = {
    "NEAT": {"fitness_criterion": "max", "fitness_threshold": 1e12, "pop_size": 2,
             "reset_on_extinction": False, "no_fitness_termination": True},
    "DefaultSpeciesSet": {"compatibility_threshold": 3.0},
    "DefaultStagnation": {"species_fitness_func": "max", "max_stagnation": 15, "species_elitism": 1},
    "DefaultReproduction": {"elitism": 1, "survival_threshold": 0.2, "min_species_size": 2},
}


def _config():
    import neat

    from kat.policies.activations import register_thesis_activations
    from kat.policies.substrate import cppn_genome_section

    sections = dict(_OTHER_SECTIONS, DefaultGenome=cppn_genome_section())
    text = "".join(f"[{name}]\n" + "".join(f"{k} = {v}\n" for k, v in body.items()) + "\n"
                   for name, body in sections.items())
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "cppn.ini"
        path.write_text(text)
        config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                             neat.DefaultStagnation, str(path))
    register_thesis_activations(config.genome_config)
    return config


# ---- the reference: one full CPPN evaluation per query (kat's substrate decoder before issue #16) ----

@nb.njit(cache=True, nogil=True)
def _query_reference(cf: np.ndarray, ci: np.ndarray, coords: np.ndarray, bias_x: float, bias_y: float,
                     weight_range: float, leo_threshold: float, out: np.ndarray) -> None:
    n = coords.shape[0]
    work = np.zeros(ci[0] + ci[2] + 1)
    q = np.zeros(4)
    r = np.zeros(ci[1])
    for c in range(n):
        q[2] = coords[c, 0]
        q[3] = coords[c, 1]
        row = c * n
        for i in range(n):
            q[0] = coords[i, 0]
            q[1] = coords[i, 1]
            network_outputs(cf, ci, q, work, r)
            out[row + i] = expressed_weight(r[0], r[1], weight_range, leo_threshold)
        q[0] = bias_x
        q[1] = bias_y
        network_outputs(cf, ci, q, work, r)
        out[n * n + c] = expressed_weight(r[0], r[1], weight_range, leo_threshold)


def build_substrate_reference(cppn_genome, genome_config, params=None, name: str = "hyperneat"):
    """The substrate of ``cppn_genome`` by the reference decoder: 160,400 full CPPN evaluations, one
    per query (the speed reference of :func:`bench_substrate` and the exactness reference of the tests)."""
    from kat.policies import kinds
    from kat.policies.substrate import N_CELLS, N_LINKS, SubstrateParams, cell_coordinates, compile_cppn
    from kat.policies.table import Policy

    params = SubstrateParams.from_any(params)
    cppn = compile_cppn(cppn_genome, genome_config)
    floats = np.zeros(N_LINKS + N_CELLS)
    _query_reference(cppn.floats, cppn.ints, cell_coordinates(), params.bias_x, params.bias_y,
                     params.weight_range, params.leo_threshold, floats)
    ints = np.zeros(8, dtype=np.int64)
    ints[:3] = (N_CELLS, np.count_nonzero(floats[:N_LINKS]), np.count_nonzero(floats[N_LINKS:]))
    return Policy(kinds.HYPERNEAT, name, floats, ints, work=N_CELLS)


def random_cppn(config, hidden: int, extra_links: int, key: int = 0):
    """A random CPPN genome with ``hidden`` hidden nodes (add-node mutations) and up to ``extra_links``
    add-connection mutations, on top of the LEO seed's two Gaussian nodes."""
    import neat
    from neat.innovation import InnovationTracker

    from kat.policies.substrate import add_leo_seed

    gc = config.genome_config
    gc.innovation_tracker = InnovationTracker()
    gc.node_indexer = None
    genome = neat.DefaultGenome(key)
    genome.configure_new(gc)
    add_leo_seed([genome], gc)
    for _ in range(hidden):
        genome.mutate_add_node(gc)
    for _ in range(extra_links):
        genome.mutate_add_connection(gc)
    return genome


def bench_substrate(hidden_sizes=(0, 4, 16, 48), repeats: int = 5, genomes: int = 3, seed: int = 0,
                    out=sys.stdout) -> list[dict]:
    """Build time (ms) of substrates from random CPPNs with the given numbers of hidden nodes (plus the
    seed's two); the median over ``genomes`` x ``repeats`` builds. Returns the rows printed."""
    from kat.policies.substrate import build_substrate, compile_cppn
    from kat.sim.observe import BEV_CELLS

    config = _config()
    random.seed(seed)
    rows = []
    print(f"{'hidden':>6} {'nodes':>6} {'links':>6} {'compile ms':>11} {'build ms':>9} {'ns/query':>9} "
          f"{'expressed':>10}", file=out)
    first = True
    for hidden in hidden_sizes:
        compile_times, build_times, nodes, links, expressed = [], [], [], [], []
        for g in range(genomes):
            genome = random_cppn(config, hidden, 2 * hidden, key=g)
            if first:  # load or compile the kernels outside the timing
                build_substrate(genome, config.genome_config)
                first = False
            for _ in range(repeats):
                start = time.perf_counter()
                compile_cppn(genome, config.genome_config)
                compile_times.append(time.perf_counter() - start)
                start = time.perf_counter()
                policy = build_substrate(genome, config.genome_config)
                build_times.append(time.perf_counter() - start)
            enabled = [cg for cg in genome.connections.values() if cg.enabled]
            nodes.append(len(genome.nodes))
            links.append(len(enabled))
            expressed.append(int(policy.ints[1] + policy.ints[2]) / (BEV_CELLS * (BEV_CELLS + 1)))
        build = statistics.median(build_times)
        row = {"hidden": hidden, "nodes": float(np.mean(nodes)), "links": float(np.mean(links)),
               "compile_ms": 1e3 * statistics.median(compile_times), "build_ms": 1e3 * build,
               "ns_per_query": 1e9 * build / (BEV_CELLS * (BEV_CELLS + 1)),
               "expressed": float(np.mean(expressed))}
        rows.append(row)
        print(f"{hidden:>6} {row['nodes']:>6.1f} {row['links']:>6.1f} {row['compile_ms']:>11.3f} "
              f"{row['build_ms']:>9.2f} {row['ns_per_query']:>9.1f} {row['expressed']:>10.3f}", file=out,
              flush=True)
    return rows


if __name__ == "__main__":
    bench_substrate()
