"""The study as a set of cells: which runs a configuration asks for, where each run's artifacts live,
and how one cell is run. The Snakemake rules and ``kat cells`` both read this module, so the workflow
and the command line agree on every path.

A cell is one run: NE ``(method, variant, task, transfer, seed)`` or TD ``(algorithm, task, transfer,
seed)``, with ``transfer`` one of ``source`` (the source task, from scratch), ``bt`` (target task,
started from the source run of the same method/variant/seed) and ``nt`` (target task, from scratch).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from kat.ne.settings import METHODS, VARIANTS, NESettings
from kat.sim.params import SimParams
from kat.sim.task import Task
from kat.td.config import ALGORITHMS, TDConfig

TRANSFERS = ("source", "bt", "nt")
NE_ARTIFACTS = (
    "generations.parquet",
    "population.parquet",
    "population.pkl",
    "champion.json",
    "timings.parquet",
)
TD_ARTIFACTS = ("log.parquet", "weights.npy", "run.json")
NE_PATTERN = "runs/ne/method~{method}/variant~{variant}/task~{task}/transfer~{transfer}/seed~{seed}"
TD_PATTERN = "runs/td/algorithm~{algorithm}/task~{task}/transfer~{transfer}/seed~{seed}"


def seed_label(seed: int) -> str:
    return f"{int(seed):02d}"


@dataclass(frozen=True)
class Study:
    """A validated study configuration (the ``study``, ``ne``, ``td`` and ``sim`` sections)."""

    source_task: str
    target_tasks: tuple[str, ...]
    seeds: tuple[int, ...]
    methods: tuple[str, ...]
    variants: tuple[str, ...]
    algorithms: tuple[str, ...]
    ne: NESettings
    td: TDConfig
    td_source_episodes: int
    td_target_episodes: int
    sim: SimParams

    @classmethod
    def from_config(cls, config: dict) -> Study:
        """Validate the configuration; every problem is reported before any job starts."""
        from kat.validation import validate_config

        # ConfigError (a ValueError) listing every problem: key, value, allowed (the Snakefile checks the
        # whole configuration; a study needs only its study section)
        validate_config(config, complete=False)
        study = dict(config.get("study") or {})
        source = Task.parse(study.get("source_task", "3v2"))
        targets = tuple(Task.parse(t).name for t in study.get("target_tasks", []))
        for t in targets:
            task = Task.parse(t)
            if task.keepers < source.keepers or task.takers < source.takers:
                raise ValueError(f"study.target_tasks: cannot transfer from {source.name} to the smaller {t}")
        seeds = study.get("seeds", 1)
        seeds = tuple(range(seeds)) if isinstance(seeds, int) else tuple(int(s) for s in seeds)
        if not seeds or min(seeds) < 0 or len(set(seeds)) != len(seeds):
            raise ValueError(
                f"study.seeds must be a positive count or distinct non-negative seeds, got {seeds}"
            )
        methods = tuple(study.get("ne_methods", METHODS))
        variants = tuple(study.get("ne_variants", VARIANTS))
        algorithms = tuple(study.get("td_algorithms", ALGORITHMS))
        for name, values, allowed in (
            ("ne_methods", methods, METHODS),
            ("ne_variants", variants, VARIANTS),
            ("td_algorithms", algorithms, ALGORITHMS),
        ):
            bad = [v for v in values if v not in allowed]
            if bad:
                raise ValueError(f"study.{name}: unknown {bad}; allowed: {list(allowed)}")
        td = dict(config.get("td") or {})
        td_source = int(td.pop("source_episodes", 4500))
        td_target = int(td.pop("target_episodes", 15000))
        if td_source < 1 or td_target < 1:
            raise ValueError("td.source_episodes and td.target_episodes must be at least 1")
        return cls(
            source.name,
            targets,
            seeds,
            methods,
            variants,
            algorithms,
            NESettings.from_dict(config.get("ne")),
            TDConfig.from_dict(td),
            td_source,
            td_target,
            SimParams.from_dict(config.get("sim")),
        )

    # ---- cells ----

    def _runs(self, seed: int) -> list[tuple[str, str, str]]:
        """(task, transfer) of one seed's runs: the source run, then every target with and without."""
        label = seed_label(seed)
        runs = [(self.source_task, "source", label)]
        runs += [(task, transfer, label) for task in self.target_tasks for transfer in ("bt", "nt")]
        return runs

    def ne_cells(self) -> list[dict]:
        """Every NE cell: method x variant x seed x (source, targets x {bt, nt})."""
        return [{"method": m, "variant": v, "task": task, "transfer": transfer, "seed": seed}
                for m in self.methods for v in self.variants for s in self.seeds
                for task, transfer, seed in self._runs(s)]

    def td_cells(self) -> list[dict]:
        """Every TD cell: algorithm x seed x (source, targets x {bt, nt})."""
        return [{"algorithm": a, "task": task, "transfer": transfer, "seed": seed}
                for a in self.algorithms for s in self.seeds for task, transfer, seed in self._runs(s)]

    def check_ne_cell(self, method: str, variant: str, task: str, transfer: str) -> None:
        """Refuse wildcard combinations that are not cells of this study (clear error for -f PATH)."""
        if transfer == "source" and task != self.source_task:
            raise ValueError(f"a source run is in {self.source_task}, not {task}")
        if transfer in ("bt", "nt") and task not in self.target_tasks:
            raise ValueError(f"{task} is not a target task of this study ({list(self.target_tasks)})")

    def ne_generations(self, transfer: str) -> int:
        return self.ne.source_generations if transfer == "source" else self.ne.target_generations

    def td_episodes(self, transfer: str) -> int:
        return self.td_source_episodes if transfer == "source" else self.td_target_episodes


def ne_dir(results: str | Path, cell: dict) -> Path:
    return Path(results) / NE_PATTERN.format(**cell)


def td_dir(results: str | Path, cell: dict) -> Path:
    return Path(results) / TD_PATTERN.format(**cell)


def cell_paths(study: Study, results: str | Path = "results") -> list[tuple[str, dict, Path]]:
    """(kind, cell, directory) of every run of the study."""
    rows = [("ne", c, ne_dir(results, c)) for c in study.ne_cells()]
    rows += [("td", c, td_dir(results, c)) for c in study.td_cells()]
    return rows


def run_ne_cell(
    study: Study, cell: dict, out_dir: str | Path, source_dir: str | Path | None = None, progress=None,
    provenance: dict | None = None, checkpoint_every: int = 0,
) -> dict[str, Path]:
    """Run one NE cell and write its artifacts; ``source_dir`` holds the source run of a ``bt`` cell.
    With ``checkpoint_every`` > 0 the run checkpoints to ``out_dir/checkpoint.pkl`` every that many
    generations, resumes from it after an interruption, and removes it once the artifacts exist."""
    from kat.checkpoint import Checkpoint
    from kat.ne.run import CHECKPOINT_FILE, RunSpec, evolve, load_population, write_run

    study.check_ne_cell(cell["method"], cell["variant"], cell["task"], cell["transfer"])
    if (cell["transfer"] == "bt") != (source_dir is not None):
        raise ValueError("a bt cell needs its source run, and only a bt cell takes one")
    initial = load_population(Path(source_dir) / "population.pkl") if source_dir else None
    spec = RunSpec(
        cell["method"],
        cell["variant"],
        cell["task"],
        int(cell["seed"]),
        study.ne_generations(cell["transfer"]),
        study.ne,
        study.sim,
    )
    checkpoint = Checkpoint(Path(out_dir) / CHECKPOINT_FILE, checkpoint_every) if checkpoint_every else None
    paths = write_run(evolve(spec, initial, progress=progress, checkpoint=checkpoint), out_dir, provenance)
    if checkpoint is not None:
        checkpoint.clear()
    return paths


def run_td_cell(
    study: Study, cell: dict, out_dir: str | Path, source_dir: str | Path | None = None, progress=None,
    provenance: dict | None = None, checkpoint_every: int = 0,
) -> None:
    """Run one TD cell (4500/15000 episodes at thesis scale) and write its artifacts."""
    from kat.td.run import TDRunSpec, Transfer, load_run, run_td

    if (cell["transfer"] == "bt") != (source_dir is not None):
        raise ValueError("a bt cell needs its source run, and only a bt cell takes one")
    transfer = Transfer(load_run(source_dir)) if source_dir else None
    config = study.td.replace(algorithm=cell["algorithm"])
    spec = TDRunSpec(
        cell["task"], int(cell["seed"]), config, study.td_episodes(cell["transfer"]), study.sim, transfer
    )
    run_td(spec, out_dir, progress=progress, provenance=provenance, checkpoint_every=checkpoint_every)
