"""A finished NE run's champion as a playable policy: the genome of champion.json rebuilt under the run's
own settings (the ``run`` record in generations.parquet) and compiled as during evolution."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from kat.io import read_parquet_metadata
from kat.ne.settings import NESettings
from kat.policies.table import Policy
from kat.sim.params import SimParams
from kat.sim.task import Task


@dataclass(frozen=True)
class RunChampion:
    """The champion of one run with what it was evolved under."""

    policy: Policy
    method: str
    variant: str
    task: Task
    seed: int
    generation: int
    objective_s: float
    settings: NESettings
    sim: SimParams

    @property
    def task_independent(self) -> bool:
        """Whether the policy plays any KvT (the fixed 13-value view and the BEV substrate do; a NEAT
        network over the full state is sized for its own task)."""
        return self.method == "hyperneat" or self.settings.neat_inputs == "fixed13"

    @property
    def label(self) -> str:
        return (f"{self.method}/{self.variant} champion "
                f"(run seed {self.seed}, generation {self.generation + 1})")


def _genome(data: dict, config):
    """A neat-python genome with the nodes and connections of champion.json."""
    genome_config = config.genome_config
    genome = config.genome_type(int(data["key"]))
    for node in data["nodes"]:
        gene = genome_config.node_gene_type(int(node["key"]))
        gene.activation, gene.aggregation = node["activation"], node["aggregation"]
        gene.bias, gene.response = float(node["bias"]), float(node["response"])
        genome.nodes[gene.key] = gene
    for link in data["connections"]:
        key = (int(link["in"]), int(link["out"]))
        gene = genome_config.connection_gene_type(key, innovation=int(link["innovation"]))
        gene.weight, gene.enabled = float(link["weight"]), bool(link["enabled"])
        genome.connections[key] = gene
    return genome


def load_champion(run_dir: str | Path) -> RunChampion:
    """The champion of the NE run in ``run_dir`` (champion.json and generations.parquet)."""
    from kat.ne.neat_config import make_config
    from kat.ne.run import controller, genome_config_section

    run_dir = Path(run_dir)
    files = [run_dir / "champion.json", run_dir / "generations.parquet"]
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        raise ValueError(f"{run_dir} is not a finished NE run: missing {', '.join(missing)}")
    data = json.loads(files[0].read_text())
    run = read_parquet_metadata(files[1]).get("run")
    if not run:
        raise ValueError(f"{files[1]} has no run record (was it written by kat?)")
    settings = NESettings.from_dict(run["ne"])
    sim = SimParams.from_dict(run["sim"])
    task = Task.parse(run["task"])
    config = make_config(settings, genome_config_section(run["method"], settings, task))
    genome = _genome(data, config)
    policy = controller(run["method"], settings, task, config.genome_config)(genome)
    return RunChampion(policy, run["method"], run["variant"], task, int(run["seed"]), int(data["generation"]),
                       float(data["objective_s"]), settings, sim)
