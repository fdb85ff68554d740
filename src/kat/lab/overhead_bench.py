"""``python -m kat.bench overhead``: the fixed cost of one workflow job (:mod:`kat.cost.overhead`) taken
apart, and what it adds to the default study's wall time (its job count from :mod:`kat.cost.estimate`)."""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

from kat.cost.overhead import checkout_root, measure
from kat.vocabulary import METHODS


def _yaml(path: Path) -> dict:
    import yaml

    return yaml.safe_load(path.read_text()) or {}


# the run rules, whose jobs' fixed cost this benchmark measures; the aggregate, analysis and replay jobs
# hand off too (workflow/scripts/*: hand_off()), saving their pandas/matplotlib imports besides
SERVED_RULES = ("ne_run", "td_run", "baselines")


def study_job_count(config_path: Path, rules: tuple[str, ...] | None = None) -> int:
    """The jobs of ``snakemake all`` for a config (kat.cost.estimate's job list, which matches the DAG's);
    only those of ``rules`` when given."""
    from kat.cost.estimate import Calibration, study_jobs
    from kat.study.cells import Study

    config = _yaml(config_path)
    study = Study.from_config(config)
    tasks = list(config.get("tasks") or [study.source_task, *study.target_tasks])
    cal = Calibration()
    for task in (study.source_task, *study.target_tasks):
        cal.ne_generation |= {(m, task): 0.0 for m in study.methods}
        cal.td_episode |= {(a, task): 0.0 for a in study.algorithms}
    cal.baseline_episode = {t: 0.0 for t in tasks}
    return sum(rules is None or job.rule in rules for job in study_jobs(study, cal, tasks, 0))


def bench_overhead(repeats: int = 5, target_s: float = 0.4, cores: int = 2, out=sys.stdout) -> dict:
    """Print the fixed cost of one job for each NE method, against a bare interpreter, taken apart; and
    what it adds to the default study's wall time on ``cores`` cores."""
    print(f"fixed cost of one workflow job (tiny NE cell: 1 generation of 16 x 5 in 3v2, checkpointing, "
          f"artifacts and sidecars), median of {repeats} fresh processes per part: CPU s (wall s)", file=out)
    config_path = checkout_root() / "config" / "config.yaml"
    config = _yaml(config_path) if config_path.is_file() else {}
    sim = config.get("sim") or {}
    print(f"simulator: {sim or 'the defaults'} (config/config.yaml's)", file=out)
    rows = {}
    for method in METHODS:
        m = measure(repeats, method, parts=True, sim=sim, server=True)
        bare = m["bare_cpu_s"]
        m["fixed_cpu_s"] = m["preamble_cpu_s"] - bare
        rows[method] = m
        steps = [("python -c pass", "bare", None),
                 ("+ imports (numpy, numba, pyarrow, neat-python, kat)", "imports", "bare"),
                 ("+ numba's target context (set up by the first compiled call)", "kernel", "imports"),
                 ("+ the tiny run (cached kernels), its artifacts and provenance", "job", "kernel"),
                 ("+ Snakemake's script: preamble", "preamble", "job"),
                 ("= one workflow job", "preamble", None)]
        if "fork_cpu_s" in m:
            steps.append(("(the same job forked from a process that ran it once)", "fork", None))
        if "served_cpu_s" in m:
            steps.append(("the job handed to `kat serve` (client + server's fork)", "served", None))
        print(f"{method}:", file=out)
        for label, key, minus in steps:
            c, w = m[f"{key}_cpu_s"], m[f"{key}_s"]
            if minus:
                c, w = c - m[f"{minus}_cpu_s"], w - m[f"{minus}_s"]
            print(f"  {label:<66} {c:>6.3f} ({w:.3f})", file=out)
        print(f"  fixed cost (job - bare interpreter): {m['fixed_cpu_s']:.3f} CPU s ({m['overhead_s']:.3f} s "
              f"wall), {m['preamble_cpu_s'] / bare:.0f} x the bare interpreter's CPU; target {target_s} s: "
              f"{'met' if m['fixed_cpu_s'] <= target_s else 'not met'}", file=out, flush=True)
        if "served_cpu_s" in m:
            m["served_fixed_cpu_s"] = m["served_cpu_s"] - bare
            print(f"  fixed cost on the job server: {m['served_fixed_cpu_s']:.3f} CPU s "
                  f"({m['served_s'] - m['bare_s']:.3f} s wall), {m['served_cpu_s'] / bare:.0f} x the bare "
                  f"interpreter's CPU, {m['preamble_cpu_s'] / m['served_cpu_s']:.1f} x less than without; "
                  f"target {target_s} s: {'met' if m['served_fixed_cpu_s'] <= target_s else 'not met'}",
                  file=out, flush=True)
    if config_path.is_file():
        jobs = study_job_count(config_path)
        fixed = statistics.mean(r["fixed_cpu_s"] for r in rows.values())
        print(f"config/config.yaml: {jobs} jobs x {fixed:.2f} CPU s / {cores} cores = "
              f"{jobs * fixed / cores / 60:.1f} min of the study's wall time is fixed cost", file=out)
        rows["study"] = {"jobs": jobs, "fixed_cpu_s": fixed, "wall_s": jobs * fixed / cores}
        if all("served_fixed_cpu_s" in rows[k] for k in METHODS):
            served_jobs = study_job_count(config_path, SERVED_RULES)
            served = statistics.mean(rows[k]["served_fixed_cpu_s"] for k in METHODS)
            saved = served_jobs * (fixed - served) / cores
            print(f"  with the job server ({', '.join(SERVED_RULES)}: {served_jobs} jobs at {served:.2f} "
                  f"CPU s): {saved / 60:.1f} min less wall time "
                  f"({served_jobs} x {fixed - served:.2f} s saved / {cores} cores)", file=out)
            rows["study"] |= {"served_jobs": served_jobs, "served_fixed_cpu_s": served, "saved_wall_s": saved}
    return rows
