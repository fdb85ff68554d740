"""One evolutionary run: (method, variant, task, seed, generations[, initial population]) -> artifacts.

neat-python does selection and reproduction; kat evaluates (compiled episodes), scores (the five
searches of §3.4), records the objective it never sees, tracks the objective champion itself,
controls species and pruning, and carries populations between tasks.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import pickle
import random
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

import neat
import numpy as np
import pandas as pd
from neat.innovation import InnovationTracker

import kat
from kat.checkpoint import Checkpoint, fingerprint
from kat.io import atomic_path, write_parquet
from kat.ne.complexity import complexity
from kat.ne.controllers import neat_io, neat_policy
from kat.ne.evaluation import evaluate_policies
from kat.ne.neat_config import cppn_overrides, genome_section, make_config, mutation_scheme
from kat.ne.settings import NESettings, check_method_variant
from kat.ne.species_control import SpeciesControl
from kat.ne.transfer import map_population
from kat.search import BehaviourBounds, NoveltyArchive, behaviour_vectors, selection_scores
from kat.sim.params import SimParams
from kat.sim.task import Task

# [DefaultGenome] keys the settings decide for both encodings
_SHARED_GENOME_KEYS = (
    "compatibility_disjoint_coefficient",
    "compatibility_weight_coefficient",
    "conn_add_prob",
    "node_add_prob",
    "bias_max_value",
    "bias_min_value",
    "bias_mutate_power",
    "bias_mutate_rate",
    "bias_replace_rate",
    "weight_max_value",
    "weight_min_value",
    "weight_mutate_power",
    "weight_mutate_rate",
    "weight_replace_rate",
)


@dataclass(frozen=True)
class RunSpec:
    """What one run is: a pure function of these values."""

    method: str
    variant: str
    task: str
    seed: int
    generations: int
    settings: NESettings = field(default_factory=NESettings)
    sim: SimParams = field(default_factory=SimParams)
    workers: int = 1

    def __post_init__(self) -> None:
        check_method_variant(self.method, self.variant)
        Task.parse(self.task)
        if self.seed < 0:
            raise ValueError(f"seed must be non-negative, got {self.seed}")
        if self.generations < 1:
            raise ValueError(f"generations must be at least 1, got {self.generations}")

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "variant": self.variant,
            "task": Task.parse(self.task).name,
            "seed": self.seed,
            "generations": self.generations,
            "ne": self.settings.to_dict(),
            "sim": self.sim.to_dict(),
        }


@dataclass
class SavedPopulation:
    """A final population, loadable as the initial population of a run in another task."""

    method: str
    variant: str
    task: str
    seed: int
    generations: int
    genomes: dict
    max_innovation: int
    max_node: int
    neat_inputs: str


@dataclass
class RunResult:
    spec: RunSpec
    generations: pd.DataFrame
    timings: pd.DataFrame
    final: pd.DataFrame
    population: SavedPopulation
    champion: dict


def genome_config_section(method: str, settings: NESettings, task: Task) -> dict:
    """The neat-python [DefaultGenome] section of a method in a task."""
    if method == "neat":
        n_in, n_out = neat_io(task, settings.neat_inputs)
        return genome_section(settings, n_in, n_out, settings.neat_activation)
    from kat.policies.substrate import cppn_genome_section

    ours = genome_section(settings, 5, 2, "thesis_identity")
    return cppn_genome_section({k: ours[k] for k in _SHARED_GENOME_KEYS} | cppn_overrides(settings))


def controller(method: str, settings: NESettings, task: Task, genome_config):
    """genome -> compiled Policy for the method."""
    if method == "neat":
        return lambda genome: neat_policy(genome, genome_config, task, settings.neat_inputs)
    from kat.policies.substrate import lazy_substrate

    return lambda genome: lazy_substrate(genome, genome_config)


def _innovation_and_node_maxima(genomes) -> tuple[int, int]:
    innovations = [cg.innovation for g in genomes for cg in g.connections.values()]
    nodes = [k for g in genomes for k in g.nodes]
    return max(innovations, default=0), max(nodes, default=0)


def _population(spec: RunSpec, config, initial: SavedPopulation | None) -> neat.Population:
    if initial is None:
        population = neat.Population(config, seed=spec.seed)
        if spec.method == "hyperneat" and spec.settings.cppn_leo_seed:
            from kat.policies.substrate import seed_population

            seed_population(population)
        return population
    if initial.method != spec.method:
        raise ValueError(f"cannot start a {spec.method} run from a {initial.method} population")
    if initial.neat_inputs != spec.settings.neat_inputs and spec.method == "neat":
        raise ValueError("the initial population was evolved with different NEAT inputs")
    # carry the innovation and node counters so that new genes never reuse a number (neat-python.md)
    tracker = InnovationTracker(start_number=initial.max_innovation)
    config.genome_config.innovation_tracker = tracker
    if spec.method == "neat" and spec.settings.neat_inputs == "full":
        genomes = map_population(initial.genomes, Task.parse(initial.task), Task.parse(spec.task),
                                 config.genome_config, Task.parse(initial.task).n_actions, spec.seed)
    else:
        genomes = copy.deepcopy(initial.genomes)
    for genome in genomes.values():
        genome.fitness = None
    species = config.species_set_type(config.species_set_config, neat.reporting.ReporterSet())
    species.speciate(config, genomes, 0)
    population = neat.Population(config, initial_state=(genomes, species, 0), seed=spec.seed)
    population.reproduction.innovation_tracker = tracker
    config.genome_config.innovation_tracker = tracker
    max_node = max([initial.max_node] + [k for g in genomes.values() for k in g.nodes])
    config.genome_config.node_indexer = itertools.count(max_node + 1)
    return population


# The id counters neat-python keeps as itertools.count objects; pickling them (neat's __getstate__)
# consumes a value from the live counter, so checkpoints save and restore them as plain integers.
_COUNTERS = (
    ("config", "genome_config", "node_indexer"),
    ("species", "indexer"),
    ("reproduction", "genome_indexer"),
)


def _counter_owner(population, path: tuple[str, ...]):
    owner = population
    for name in path[:-1]:
        owner = getattr(owner, name)
    return owner, path[-1]


def _save_state(checkpoint: Checkpoint, key: str, population, kat_state: dict) -> None:
    """Checkpoint ``population`` and kat's own state without disturbing the live run."""
    counters, owners = {}, []
    for path in _COUNTERS:
        owner, name = _counter_owner(population, path)
        counter = getattr(owner, name)
        value = None if counter is None else next(counter)
        counters[".".join(path)] = value
        owners.append((owner, name, value))
        setattr(owner, name, None)
    try:
        checkpoint.save(key, {"population": population, "kat": kat_state, "counters": counters,
                              "random": random.getstate()})
    finally:
        for owner, name, value in owners:
            setattr(owner, name, None if value is None else itertools.count(value))


def _restore_state(saved: dict):
    population = saved["population"]
    for path in _COUNTERS:
        owner, name = _counter_owner(population, path)
        value = saved["counters"][".".join(path)]
        setattr(owner, name, None if value is None else itertools.count(value))
    random.setstate(saved["random"])
    return population, saved["kat"]


def run_key(spec: RunSpec, initial: SavedPopulation | None) -> str:
    """What a checkpoint must belong to: the spec, the initial population and the kat source."""
    from kat._numba_cache import source_hash

    start = pickle.dumps(initial, protocol=4) if initial is not None else b""
    return fingerprint(spec.to_dict(), source_hash(), hashlib.sha256(start).hexdigest())


def evolve(
    spec: RunSpec,
    initial: SavedPopulation | None = None,
    progress: TextIO | None = sys.stderr,
    checkpoint: Checkpoint | None = None,
    reporter: Callable[[int, dict], None] | None = None,
) -> RunResult:
    """Run neuro-evolution; ``initial`` (a source run's final population) makes it a transfer run.
    With ``checkpoint``, the run's full state is saved every ``checkpoint.every`` generations and an
    existing checkpoint of the same run is resumed; the result is the same either way. ``reporter``
    (e.g. a progress bar) is called after each generation with (generations done, its row)."""
    settings = spec.settings
    task = Task.parse(spec.task)
    config = make_config(settings, genome_config_section(spec.method, settings, task),
                         mutation_scheme(spec.method, settings))
    population = _population(spec, config, initial)
    archive = None
    if spec.variant != "os":
        archive = NoveltyArchive(
            k=settings.novelty_k,
            max_size=settings.archive_size,
            max_added_per_generation=settings.archive_add,
            threshold=settings.novelty_threshold,
        )
    bounds = BehaviourBounds(passes_max=settings.passes_max)
    control = SpeciesControl(settings, config)
    rows, timing_rows = [], []
    state = {"generation": 0, "last": None, "best": None}
    key = run_key(spec, initial) if checkpoint is not None else ""
    saved = checkpoint.load(key) if checkpoint is not None else None
    if saved is not None:
        population, kat_state = _restore_state(saved)
        config = population.config
        archive, control, rows, timing_rows, state = (
            kat_state[k] for k in ("archive", "control", "rows", "timing_rows", "state")
        )
        if progress is not None:
            print(f"[{spec.method}/{spec.variant}/{task.name}/seed {spec.seed}] resuming after generation "
                  f"{state['generation']} from {checkpoint.path}", file=progress, flush=True)
    to_policy = controller(spec.method, settings, task, config.genome_config)

    def evaluate_generation(genome_items, config_) -> None:
        start = time.perf_counter()
        g = state["generation"]
        genomes = [genome for _, genome in genome_items]
        ev = evaluate_policies(
            [to_policy(genome) for genome in genomes],
            task,
            spec.sim,
            settings.trials,
            spec.seed,
            g,
            spec.workers,
        )
        objective = np.asarray(ev.hold_seconds, dtype=np.float64)
        nonfinite = int((~np.isfinite(objective)).sum())
        if nonfinite:
            # The simulator cannot produce these; if it ever does, score them as the worst hold and say so
            # (the count is in generations.parquet) rather than let NaN steer selection.
            objective = np.where(np.isfinite(objective), objective, 0.0)
            if progress is not None:
                print(f"[{spec.method}/{spec.variant}/{task.name}/seed {spec.seed}] generation {g + 1}: "
                      f"{nonfinite} non-finite objectives counted as 0 s", file=progress, flush=True)
        behaviours = behaviour_vectors(ev.passes, ev.dispersion, ev.ball_centre, bounds)
        scores, stats = selection_scores(
            spec.variant,
            objective,
            behaviours=behaviours,
            genomes=genomes,
            archive=archive,
            rho=settings.rho,
            c1=settings.gns_c1,
            c2=settings.gns_c2,
            c3=settings.gns_c3,
        )
        for genome, score in zip(genomes, scores):
            genome.fitness = float(score)
        best = int(np.argmax(objective))
        champion = genomes[best]
        nodes, connections, hidden = complexity(champion, config_.genome_config)
        if state["best"] is None or objective[best] > state["best"][1]:
            state["best"] = (copy.deepcopy(champion), float(objective[best]), g)
        n_species = len(population.species.species)
        norm = settings.normaliser_seconds
        rows.append(
            {
                "generation": g,
                "max_objective_s": float(objective.max()),
                "mean_objective_s": float(objective.mean()),
                "median_objective_s": float(np.median(objective)),
                "max_performance": float(objective.max() / norm),
                "mean_performance": float(objective.mean() / norm),
                "median_performance": float(np.median(objective) / norm),
                "max_score": float(np.max(scores)),
                "mean_score": float(np.mean(scores)),
                "mean_novelty": stats.mean if stats else np.nan,
                "max_novelty": stats.max if stats else np.nan,
                "archive_size": stats.archive_size if stats else 0,
                "species": n_species,
                "compatibility_threshold": control.threshold,
                "pruning": control.pruning,
                "champion_key": int(champion.key),
                "champion_nodes": nodes,
                "champion_connections": connections,
                "champion_complexity": nodes + connections,
                "champion_hidden": hidden,
                "nonfinite_objectives": nonfinite,
                "mean_complexity": float(
                    np.mean([sum(complexity(x, config_.genome_config)[:2]) for x in genomes])
                ),
            }
        )
        state["last"] = (genomes, ev, scores, behaviours, objective)
        control.update(n_species, float(objective.max()))
        state["generation"] += 1
        elapsed = time.perf_counter() - start
        timing_rows.append({"generation": g, "wall_time_s": elapsed})
        if progress is not None:
            print(
                f"[{spec.method}/{spec.variant}/{task.name}/seed {spec.seed}] generation {g + 1}/"
                f"{spec.generations}: max {objective.max():.2f} s, mean {objective.mean():.2f} s, "
                f"{n_species} species, {elapsed:.1f} s",
                file=progress,
                flush=True,
            )
        if reporter is not None:
            reporter(state["generation"], rows[-1])

    # One generation at a time (the same as run(n): no fitness termination), checkpointing between them.
    while state["generation"] < spec.generations:
        population.run(evaluate_generation, 1)
        if checkpoint is not None and checkpoint.due(state["generation"], spec.generations):
            kat_state = {"archive": archive, "control": control, "rows": rows, "timing_rows": timing_rows,
                         "state": state}
            _save_state(checkpoint, key, population, kat_state)

    genomes, ev, scores, behaviours, objective = state["last"]
    final = pd.DataFrame(
        {
            "genome": [int(x.key) for x in genomes],
            "objective_s": objective,
            "performance": objective / settings.normaliser_seconds,
            "score": np.asarray(scores, dtype=np.float64),
            "passes": ev.passes,
            "dispersion": ev.dispersion,
            "ball_centre": ev.ball_centre,
            "behaviour_passes": behaviours[:, 0],
            "behaviour_dispersion": behaviours[:, 1],
            "behaviour_ball_centre": behaviours[:, 2],
            "nodes": [complexity(x, config.genome_config)[0] for x in genomes],
            "connections": [complexity(x, config.genome_config)[1] for x in genomes],
            "hidden": [complexity(x, config.genome_config)[2] for x in genomes],
        }
    )
    final["complexity"] = final["nodes"] + final["connections"]
    max_innovation, max_node = _innovation_and_node_maxima(genomes)
    saved = SavedPopulation(
        spec.method,
        spec.variant,
        task.name,
        spec.seed,
        spec.generations,
        {int(x.key): copy.deepcopy(x) for x in genomes},
        max_innovation,
        max_node,
        settings.neat_inputs,
    )
    best_genome, best_objective, best_generation = state["best"]
    champion = genome_to_json(best_genome, config.genome_config)
    champion.update(
        {
            "objective_s": best_objective,
            "performance": best_objective / settings.normaliser_seconds,
            "generation": best_generation,
            "method": spec.method,
            "variant": spec.variant,
            "task": task.name,
            "seed": spec.seed,
        }
    )
    return RunResult(spec, pd.DataFrame(rows), pd.DataFrame(timing_rows), final, saved, champion)


def genome_to_json(genome, genome_config) -> dict:
    """A genome as plain data: nodes (with activation, bias, response) and connections."""
    return {
        "key": int(genome.key),
        "inputs": list(genome_config.input_keys),
        "outputs": list(genome_config.output_keys),
        "nodes": [
            {
                "key": int(k),
                "activation": n.activation,
                "aggregation": n.aggregation,
                "bias": float(n.bias),
                "response": float(n.response),
            }
            for k, n in sorted(genome.nodes.items())
        ],
        "connections": [
            {
                "in": int(a),
                "out": int(b),
                "weight": float(c.weight),
                "enabled": bool(c.enabled),
                "innovation": int(c.innovation),
            }
            for (a, b), c in sorted(genome.connections.items())
        ],
    }


CHECKPOINT_FILE = "checkpoint.pkl"  # only while a run is unfinished
ARTIFACTS = (
    "generations.parquet",
    "population.parquet",
    "population.pkl",
    "champion.json",
    "timings.parquet",
)


def write_run(result: RunResult, out_dir: str | Path, provenance: dict | None = None) -> dict[str, Path]:
    """Write a run's artifacts atomically; everything but timings.parquet is a pure function of the spec."""
    out = Path(out_dir)
    meta = {"run": result.spec.to_dict(), "kat_version": kat.__version__}
    if provenance:
        meta["provenance"] = provenance  # the stable part of the workflow's record (kat.provenance)
    paths = {name: out / name for name in ARTIFACTS}
    write_parquet(result.generations, paths["generations.parquet"], meta)
    write_parquet(result.final, paths["population.parquet"], meta)
    with atomic_path(paths["population.pkl"]) as tmp:
        tmp.write_bytes(pickle.dumps(result.population, protocol=4))
    with atomic_path(paths["champion.json"]) as tmp:
        tmp.write_text(json.dumps(result.champion, indent=1, sort_keys=True) + "\n")
    write_parquet(result.timings, paths["timings.parquet"], meta)
    return paths


def load_population(path: str | Path) -> SavedPopulation:
    """A population written by :func:`write_run`."""
    data = pickle.loads(Path(path).read_bytes())
    if not isinstance(data, SavedPopulation):
        raise ValueError(f"{path} does not hold a kat population")
    return data
