"""What a study writes to disk, predicted before it runs: :func:`expected_bytes`, and
:func:`check_free_space` for the workflow to refuse a study its file system has no room for.

The model lists every file each job of ``snakemake all`` writes (the run artifacts and their sidecars, the
job's log and benchmark, Snakemake's metadata record of each output, the aggregate datasets, tables,
figures, claims and replays), sizes each from the study's settings (population, generations, TD episode
blocks, tile weights, runs per aggregate) and rounds each file up to whole blocks, as the file system
allocates them; it adds every new directory and, while runs are in progress, their checkpoints.

The per-unit sizes below are the largest seen in three finished studies on this machine, read by
``python -m kat.cost.footprint RESULTS_DIR`` (:func:`main`; apparent bytes per artifact, 2026-12-22):

* thesis: ``/work/ts/results``, ``config/thesis-targets.yaml`` in progress (commit 084d557; population
  150, 30 + 100 generations, 4,500 + 15,000 TD episodes): the 21 NE and 6 TD runs finished by 07:05
  and 3 checkpoints of runs in progress;
* default: ``/work/fresh/results`` and its ``.snakemake``, the complete default study (``config/
  config.yaml``, commit 7397b68; population 16, 4 + 8 generations, 450 + 1,200 episodes, 6 tasks, 745 jobs);
* tiny: ``snakemake -d /tmp/footprint --cores 1 all --configfile tests/config/tiny.yaml`` (commit e214333
  plus the working tree of 2026-12-22; population 8, 2 + 2 generations, 30 + 60 episodes, 75 jobs), the
  current code's column sets and sidecars.

A size "fixed + per unit" is fitted through two of them (the unit's slope from the thesis study, the
fixed part from the tiny one, so that both are covered). Against :func:`on_disk` of the whole studies:
the tiny study takes 10.77 MiB and is predicted at 22.73 MiB (its analysis sized at the default study's
largest figures and tables), the default study 147.19 MiB against 170.18 MiB.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from kat.study.cells import Study
from kat.study.layout import NE_PATTERN, TD_PATTERN
from kat.vocabulary import BASELINE_NAMES, NE_ARTIFACTS, TD_ARTIFACTS

# ext4 here (and most file systems) allocate 4 KiB blocks: a 140-byte benchmark file takes 4,096 bytes
# (st_blocks of the measured files), which is 15 % of the default study's 130 MB
BLOCK = 4096

# ---- an NE run (bytes; "per generation" of the run, "per genome" of its population) ----
# generations.parquet: 28,067 at 2 generations (tiny, bt), + 119.2 per generation (thesis: 36,822 at
# 100 against 28,480 at 30)
NE_GENERATIONS = (27_829, 119.2)
# timings.parquet: 13,461 at 2 generations (tiny, bt), + 14.3 per generation (thesis: 14,095 against 13,094)
NE_TIMINGS = (13_432, 14.3)
# population.parquet: 20,998 at 8 genomes (tiny, bt), + 72.7 per genome (thesis: 31,326 at 150)
NE_POPULATION_TABLE = (20_414, 72.7)
# population.pkl (a pickled genome list): fixed part through the smallest pickles of the tiny and default
# studies (8 and 16 genomes), per genome the thesis study's largest (NEAT 339,344 B, HyperNEAT 202,049 B
# for 150 genomes after 100 and 30 generations)
NE_GENOMES = {"neat": (672, 2_258), "hyperneat": (1_392, 1_338)}
# champion.json, one genome: the thesis study's largest
NE_CHAMPION = {"neat": 6_720, "hyperneat": 3_479}
# Genomes grow as they evolve: the largest above are of 100-generation runs in 4v3; a bt run evolves 130
# generations and harder tasks may grow larger networks, so the genome sizes get a quarter more.
GENOME_GROWTH = 1.25
# a sidecar (*.prov.json): the largest, an NE bt run's (3,749 B, tiny; TD's are at most 2,964, the
# analysis's 2,365): one block either way
SIDECAR = 3_749
# an NE run's checkpoint (checkpoint.pkl, while it runs): the pickled neat-python Population is up to
# 2.96x its genomes alone (tiny HyperNEAT 18,369 against 6,216 B; NEAT 2.26x, thesis NEAT 2.11x); a
# novelty archive item up to 846 B (thesis NEAT OGN bt at generation 90: 761,540 B for 900 items); the
# rows and timings kept so far 200 B per generation (the same checkpoint: 18,006 B for 90); the rest
# (species control, champion, random state) 15,541 B (tiny) and the QD archive's 40 B per grid cell
# (objective, 3 behaviour values, generation: 8 B each; tiny: 40,440 B for 1,000 cells)
NE_CHECKPOINT_POPULATION = 2.96
NE_CHECKPOINT_ARCHIVE_ITEM = 846
NE_CHECKPOINT_PER_GENERATION = 200
NE_CHECKPOINT_FIXED = 15_541
NE_CHECKPOINT_QD_CELL = 40
# a run job's log: 682 B at 8 generations (default), + 88.5 per generation (thesis: 8,849 at 100)
NE_LOG = (682, 88.5)

# ---- a TD run (per episode block of td.block episodes) ----
# log.parquet: 18,190 at 4 blocks (tiny, bt), + 55 per block (thesis: bt 23,401 at 100 against 18,190,
# nt 21,619 against 16,353)
TD_LOG_TABLE = (17_970, 55.0)
# run.json: the thesis study's largest (a bt run's)
TD_RUN_JSON = 1_826
# weights.npy: np.save's 128-byte header and (n_actions, n_features) float64 (93,056 B in 3v2, 183,424 B
# in 4v3: exact); a checkpoint holds them and each keeper's traces and memory (kat.td.learn._memory: three
# (n_weights,) arrays of 8 B per keeper, last tiles (n_active,), 3 more words), the rows so far
NPY_HEADER = 128
# a run job's log: 810 B at 8 blocks (default), + 104.3 per block (thesis: 10,434 at 100)
TD_LOG = (810, 104.3)

# ---- the other jobs ----
# baselines/task~T.parquet: 9,730 B for 40 episodes (tiny), 24.96 B per episode from the default study's
# median (83,613 for 3,000), its largest 94,541: 28.6 per episode
BASELINES = (8_732, 28.6)
# the aggregate datasets, "fixed + per row" through the tiny and default studies: ne_progress per
# generation of every NE run (the default's 226.7 B per row for 28 columns, scaled to the current 32),
# ne_final per genome of every final population, td_progress per block of every TD run, runs per run
AGGREGATE = {"ne_progress.parquet": (46_932, 259.1), "ne_final.parquet": (30_266, 129.2),
             "td_progress.parquet": (11_156, 920.9), "runs.parquet": (4_621, 1_138.2)}
# an aggregate sidecar lists every input: 18,258 B for 84 inputs (tiny), 355,465 for 1,760 (default)
AGGREGATE_SIDECAR = (1_357, 201.2)
# the analysis outputs, each the default study's largest (its design, every variant and task, has the
# most rows; frames of a replay are capped at 100)
TABLE_CSV, TABLE_MD, TABLES_INDEX = 15_730, 9_336, 9_336
FIGURE = {"png": 551_605, "svg": 401_897}
# (claims.csv: 236,409 B measured, plus the statement column added since: 652 rows x ~61 B)
CLAIMS = {"claims.md": 106_770, "claims.csv": 276_200}
REPLAY = {"gif": 256_234, "png": 42_602, "json": 394}
# a job's benchmark (.tsv) and a log of any other job: the largest (default: 138 and 379 B)
BENCHMARK, OTHER_LOG = 138, 379

# ---- Snakemake's own records (.snakemake/, next to results/) ----
# a metadata record per output file: 2,681 B (tiny median: a run's, with its params), + 257 per input of
# its job (default: aggregate 452,913 B for 1,760 inputs, replay 27,030 for 101); the flat metadata
# directory itself grows by 173 B per record (577,536 B for 3,345)
METADATA = (2_681, 257)
METADATA_DIR_ENTRY = 173
# the run's log and the job server's: (1,519,019 + 86,874) B for the default study's 745 jobs
SNAKEMAKE_LOG_PER_JOB = 2_155

PARTS = ("runs", "baselines", "aggregate", "analysis", "logs", "snakemake", "directories", "checkpoints")


@dataclass(frozen=True)
class JobFiles:
    """The files one job writes: ``outputs`` (relative to the results directory) are there once it has
    run; ``files`` are (part, path, bytes), paths relative to the results directory (Snakemake's records
    under ``../.snakemake``)."""

    outputs: tuple[str, ...]
    files: tuple[tuple[str, str, float], ...]
    checkpoint: float = 0.0  # the largest checkpoint it keeps while it runs


def _linear(fit: tuple[float, float], units: float) -> float:
    return fit[0] + fit[1] * units


def _job(part: str, outputs: list[tuple[str, float]], log: str | None, log_bytes: float,
         inputs: int = 0, sidecar: float = SIDECAR, extra: list[tuple[str, str, float]] = (),
         checkpoint: float = 0.0) -> JobFiles:
    """A job's files: each output and its sidecar, its log and benchmark, and Snakemake's records."""
    files = []
    for path, size in outputs:
        files.append((part, path, size))
        if sidecar:
            files.append((part, f"{path}.prov.json", sidecar))
        files.append(("snakemake", f"../.snakemake/metadata/{path}", _linear(METADATA, inputs)))
    if log is not None:
        files += [("logs", f"logs/{log}.log", log_bytes), ("logs", f"benchmarks/{log}.tsv", BENCHMARK)]
    return JobFiles(tuple(p for p, _ in outputs), tuple(files) + tuple(extra), checkpoint)


def _genomes(method: str, count: float) -> float:
    fixed, per = NE_GENOMES[method]
    return fixed + per * GENOME_GROWTH * count


def ne_checkpoint_bytes(study: Study, cell: Mapping) -> float:
    """The largest checkpoint of an NE run (at its last checkpoint), 0 if it never checkpoints."""
    every, generations = study.ne_checkpoint_every, study.ne_generations(cell["transfer"])
    if every <= 0 or generations <= every:
        return 0.0
    last = (generations - 1) // every * every
    ne, method = study.ne, cell["method"]
    size = NE_CHECKPOINT_POPULATION * _genomes(method, ne.pop_size)
    if cell["variant"] not in ("os", "me"):  # a novelty archive of up to archive_size items
        size += NE_CHECKPOINT_ARCHIVE_ITEM * min(ne.archive_size, ne.archive_add * last)
    cells = ne.me_cells_per_dim ** 3
    if cell["variant"] == "me":  # MAP-Elites keeps a genome per filled cell
        size += _genomes(method, min(cells, ne.pop_size * last))
    return size + NE_CHECKPOINT_FIXED + NE_CHECKPOINT_QD_CELL * cells + NE_CHECKPOINT_PER_GENERATION * last


def td_tiles(study: Study, task: str) -> tuple[int, int]:
    """(weights, active tiles per state) of a TD run in ``task``: n_actions x n_features and
    n_tilings x n_vars of its tile coding (:meth:`kat.td.tiles.TileCoding.for_task`, Table 5.1's
    variables: k + t distances to the centre, 2(k - 1) + t between players, k - 1 angles), computed here
    so that planning the workflow imports no compiler (tests/test_footprint.py checks it against it)."""
    from kat.sim.task import Task

    td, parsed = study.td, Task.parse(task)
    k, t = parsed.keepers, parsed.takers
    per_tiling = ((k + t) * math.ceil(td.centre_range / td.distance_width)
                  + (2 * (k - 1) + t) * math.ceil(td.pair_range / td.distance_width)
                  + (k - 1) * math.ceil(td.angle_range / td.angle_width))
    return parsed.n_actions * td.n_tilings * per_tiling, td.n_tilings * (4 * k + 2 * t - 3)


def td_checkpoint_bytes(study: Study, cell: Mapping) -> float:
    """The checkpoint of a TD run (weights, each keeper's traces and memory, the rows so far), 0 if it
    never checkpoints."""
    from kat.sim.task import Task

    blocks = math.ceil(study.td_episodes(cell["transfer"]) / study.td.block)
    if study.td_checkpoint_every <= 0 or blocks <= study.td_checkpoint_every:
        return 0.0
    task = Task.parse(cell["task"])
    n_weights, n_active = td_tiles(study, task.name)
    keepers = task.keepers
    return (8 * n_weights * (1 + 3 * keepers) + 8 * keepers * (3 + n_active)
            + NE_CHECKPOINT_PER_GENERATION * blocks + NE_CHECKPOINT_FIXED)


def study_files(study: Study, config: Mapping | None = None) -> list[JobFiles]:
    """The files of every job of ``snakemake all`` for ``study``; ``config`` (the whole configuration)
    gives the baselines' tasks, policies and episodes (by default every task of the study, the three
    policies, 1,000 episodes)."""
    from kat.analysis.catalogue import TABLE_SUFFIXES, table_ids
    from kat.analysis.figure_catalogue import expected_figure_files
    from kat.analysis.table import table_stem
    from kat.sim.task import Task

    config = config or {}
    jobs = []
    ne, n_ne_cells = study.ne, 0
    for cell in study.ne_cells():
        method, generations = cell["method"], study.ne_generations(cell["transfer"])
        run = NE_PATTERN.format(**cell)
        sizes = {"generations.parquet": _linear(NE_GENERATIONS, generations),
                 "population.parquet": _linear(NE_POPULATION_TABLE, ne.pop_size),
                 "population.pkl": _genomes(method, ne.pop_size),
                 "champion.json": NE_CHAMPION[method] * GENOME_GROWTH,
                 "timings.parquet": _linear(NE_TIMINGS, generations)}
        jobs.append(_job("runs", [(f"{run}/{name}", sizes[name]) for name in NE_ARTIFACTS], run,
                         _linear(NE_LOG, generations), inputs=int(cell["transfer"] == "bt"),
                         checkpoint=ne_checkpoint_bytes(study, cell)))
        n_ne_cells += 1
    td_rows = 0
    for cell in study.td_cells():
        blocks = math.ceil(study.td_episodes(cell["transfer"]) / study.td.block)
        td_rows += blocks
        run = TD_PATTERN.format(**cell)
        sizes = {"log.parquet": _linear(TD_LOG_TABLE, blocks), "run.json": TD_RUN_JSON,
                 "weights.npy": NPY_HEADER + 8 * td_tiles(study, cell["task"])[0]}
        jobs.append(_job("runs", [(f"{run}/{name}", sizes[name]) for name in TD_ARTIFACTS], run,
                         _linear(TD_LOG, blocks), inputs=3 * int(cell["transfer"] == "bt"),
                         checkpoint=td_checkpoint_bytes(study, cell)))
    baselines = config.get("baselines") or {}
    episodes = int(baselines.get("episodes", 1000)) * len(baselines.get("policies", BASELINE_NAMES))
    for task in config.get("tasks") or [study.source_task, *study.target_tasks]:
        name = f"baselines/task~{Task.parse(task).name}"
        jobs.append(_job("baselines", [(f"{name}.parquet", _linear(BASELINES, episodes))], name, OTHER_LOG))
    # the aggregate: one row per NE generation, per final genome, per TD block and per run
    ne_rows = sum(study.ne_generations(c["transfer"]) for c in study.ne_cells())
    rows = {"ne_progress.parquet": ne_rows, "ne_final.parquet": n_ne_cells * ne.pop_size,
            "td_progress.parquet": td_rows, "runs.parquet": n_ne_cells + len(study.td_cells())}
    inputs = 3 * n_ne_cells + len(study.td_cells())  # kat.study.aggregate.READS
    jobs.append(_job("aggregate", [(f"aggregate/{d}", _linear(fit, rows[d])) for d, fit in AGGREGATE.items()],
                     "aggregate", OTHER_LOG, inputs, _linear(AGGREGATE_SIDECAR, inputs)))
    tables = table_ids(study.target_tasks)
    for table in tables:
        stem = table_stem(table)
        outputs = [(f"tables/{stem}{suffix}", TABLE_CSV if suffix.endswith(".csv") else TABLE_MD)
                   for suffix in TABLE_SUFFIXES]
        jobs.append(_job("analysis", outputs, f"analysis/{stem}", OTHER_LOG, 4))
    jobs.append(_job("analysis", [("tables/index.md", TABLES_INDEX)], None, 0, len(tables), sidecar=0))
    figures: dict[str, list[str]] = {}
    for name in expected_figure_files(study.target_tasks, study.variants, study.methods, study.algorithms):
        figures.setdefault(Path(name).stem, []).append(name)
    for stem, names in sorted(figures.items()):
        outputs = [(f"figures/{n}", FIGURE[Path(n).suffix[1:]]) for n in names]
        jobs.append(_job("analysis", outputs, f"analysis/{stem}", OTHER_LOG, 4))
    jobs.append(_job("analysis", [(f"report/{n}", size) for n, size in CLAIMS.items()], "analysis/claims",
                     OTHER_LOG, 4))
    cells = Counter((c["method"], c["task"]) for c in study.ne_cells())
    for method in study.methods:
        for task in (study.source_task, *study.target_tasks):
            stem = f"replays/replay_{method}_{task}"
            jobs.append(_job("analysis", [(f"{stem}.{ext}", size) for ext, size in REPLAY.items()], stem,
                             OTHER_LOG, 1 + 2 * cells[(method, task)]))
    return jobs


def _blocks(size: float, block: int) -> int:
    return math.ceil(size / block) * block


def breakdown(study: Study, config: Mapping | None = None, *, concurrent_jobs: int = 1,
              results_dir: str | Path | None = None, block: int = BLOCK) -> dict[str, int]:
    """Bytes on disk per part (:data:`PARTS`) of what ``study`` writes; with ``results_dir``, only the
    jobs whose outputs are not all there yet and the directories not there yet. ``checkpoints``: the
    ``concurrent_jobs`` largest checkpoints of the jobs to come (at most that many run at once, each with
    one checkpoint), twice (a checkpoint is rewritten beside the old one, then renamed over it)."""
    root = None if results_dir is None else Path(results_dir)
    parts = dict.fromkeys(PARTS, 0)
    directories: set[str] = set()
    checkpoints = []
    for job in study_files(study, config):
        if root is not None and all((root / path).exists() for path in job.outputs):
            continue
        if job.checkpoint:
            checkpoints.append(_blocks(job.checkpoint, block))
        for part, path, size in job.files:
            parts[part] += _blocks(size, block)
            if path.startswith("../.snakemake/metadata/"):
                parts["snakemake"] += METADATA_DIR_ENTRY
                continue
            parent = path.rpartition("/")[0]
            while parent and parent not in directories:  # its own parents are in once it is
                directories.add(parent)
                parent = parent.rpartition("/")[0]
        parts["snakemake"] += SNAKEMAKE_LOG_PER_JOB
    if root is not None:
        directories = {d for d in directories if not (root / d).is_dir()}
    parts["directories"] = block * len(directories)
    parts["checkpoints"] = 2 * sum(sorted(checkpoints, reverse=True)[:max(1, concurrent_jobs)])
    return parts


def expected_bytes(study: Study, config: Mapping | None = None, *, concurrent_jobs: int = 1,
                   block: int = BLOCK) -> int:
    """Bytes on disk that ``study`` writes from scratch (its results and Snakemake's records beside
    them), with the checkpoints of ``concurrent_jobs`` running jobs (:func:`breakdown`)."""
    return sum(breakdown(study, config, concurrent_jobs=concurrent_jobs, block=block).values())


def size_text(n: float) -> str:
    """Bytes as df -h counts them (powers of 1,024)."""
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if abs(n) >= scale:
            return f"{n / scale:.2f} {unit}"
    return f"{int(n)} B"


def check_free_space(study: Study, results_dir: str | Path, config: Mapping | None = None, *,
                     concurrent_jobs: int = 1,
                     disk_usage: Callable[[str], Any] = shutil.disk_usage) -> str | None:
    """A message if the file system of ``results_dir`` has less free space than what ``study`` still has
    to write there (the jobs whose outputs are not there yet, :func:`breakdown`), else None."""
    root = Path(results_dir)
    parts = breakdown(study, config, concurrent_jobs=concurrent_jobs, results_dir=root)
    need = sum(parts.values())
    probe = root.absolute()
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    free = disk_usage(str(probe)).free
    if free >= need:
        return None
    todo = sum(1 for job in study_files(study, config)
               if job.files and job.files[0][0] == "runs"
               and not all((root / p).exists() for p in job.outputs))
    detail = ", ".join(f"{part} {size_text(n)}" for part, n in parts.items() if n)
    return (f"{root} is on a file system with {size_text(free)} free, but the study still has to write "
            f"about {size_text(need)} there ({todo} runs to go; {detail}): free {size_text(need - free)} or "
            "more, or give the study a results directory on a larger file system")


# ---- measuring finished studies (the source of the constants above) ----

def measure(results: str | Path) -> dict[tuple[str, str], list[int]]:
    """Per (what, artifact) of a results directory: [files, smallest, largest, total bytes, bytes on disk];
    a run's files grouped by kind/method-or-algorithm/task/transfer, sidecars as ``prov``."""
    root = Path(results)
    table: dict[tuple[str, str], list[int]] = {}
    for path in sorted(p for p in root.rglob("*") if p.is_file()):
        rel = path.relative_to(root).parts
        name = "prov" if path.name.endswith(".prov.json") else path.name
        if rel[0] == "runs" and len(rel) > 3:
            coords = dict(part.split("~", 1) for part in rel[2:-1] if "~" in part)
            key = coords.get("method", coords.get("algorithm", ""))
            what = "/".join([rel[1], key, coords.get("task", ""), coords.get("transfer", "")])
        elif rel[0] in ("logs", "benchmarks") and len(rel) > 2:
            what, name = "/".join(rel[:3] if rel[1] == "runs" else rel[:2]), path.suffix
        else:
            what, name = rel[0], name if rel[0] in ("runs", "aggregate") else (name if name == "prov"
                                                                                else path.suffix)
        stat = path.stat()
        row = table.setdefault((what, name), [0, stat.st_size, 0, 0, 0])
        row[0] += 1
        row[1] = min(row[1], stat.st_size)
        row[2] = max(row[2], stat.st_size)
        row[3] += stat.st_size
        row[4] += stat.st_blocks * 512
    return table


def on_disk(workdir: str | Path) -> int:
    """Bytes a finished study takes on disk: every file and directory under ``workdir``'s results/ and
    .snakemake/ (what :func:`expected_bytes` predicts, checkpoints apart)."""
    total = 0
    for top in ("results", ".snakemake"):
        root = Path(workdir) / top
        if root.is_dir():
            total += sum(p.lstat().st_blocks * 512 for p in root.rglob("*")) + root.stat().st_blocks * 512
    return total


def main(argv: list[str] | None = None) -> int:
    """``python -m kat.cost.footprint DIR ...``: what each kind of file of finished studies takes."""
    parser = argparse.ArgumentParser(prog="python -m kat.cost.footprint", description=main.__doc__)
    parser.add_argument("dirs", nargs="+", help="results directories (or a .snakemake directory)")
    args = parser.parse_args(argv)
    for directory in args.dirs:
        table = measure(directory)
        print(f"{directory}:")
        print(f"  {'what':<34} {'file':<22} {'files':>6} {'smallest':>9} {'largest':>9} {'total':>11} "
              f"{'on disk':>11}")
        for (what, name), (n, lo, hi, total, disk) in sorted(table.items()):
            print(f"  {what:<34} {name:<22} {n:>6} {lo:>9} {hi:>9} {total:>11} {disk:>11}")
        files = sum(r[0] for r in table.values())
        disk = sum(r[4] for r in table.values())
        dirs = sum(1 for p in Path(directory).rglob("*") if p.is_dir())
        print(f"  {files} files, {sum(r[3] for r in table.values())} bytes, {disk} on disk; {dirs} "
              f"directories ({dirs * BLOCK} at one block each)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
