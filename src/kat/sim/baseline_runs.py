"""Evaluate the fixed baseline policies in one task and store the episodes (used by the workflow)."""

from __future__ import annotations

import time
from pathlib import Path

import pandas as pd

import kat
from kat.io import write_parquet
from kat.policies import make_baseline
from kat.sim.batch import evaluate
from kat.sim.params import SimParams
from kat.sim.task import Task


def run_baselines(task: str, policies: list[str], episodes: int, seed: int, sim: dict, out: str,
                  log: str | None = None, threads: int = 1) -> pd.DataFrame:
    """Play ``episodes`` episodes of each policy in ``task`` (the same start positions for every policy:
    episode i of each policy uses stream (seed, i)) and write them to ``out`` as Parquet."""
    task_ = Task.parse(task)
    params = SimParams.from_dict(sim)
    frames = []
    lines = []
    for name in policies:
        start = time.perf_counter()
        result = evaluate(task_, make_baseline(name), episodes, seed, params, workers=threads)
        frame = result.to_frame().assign(task=task_.name, policy=name)
        frames.append(frame)
        lines.append(f"{task_.name} {name}: mean hold {frame['hold_seconds'].mean():.2f} s, "
                     f"passes {frame['passes'].mean():.2f}, {time.perf_counter() - start:.2f} s")
    data = pd.concat(frames, ignore_index=True)
    meta = {"task": task_.name, "policies": list(policies), "episodes": episodes, "seed": seed,
            "sim": params.to_dict(), "kat_version": kat.__version__}
    write_parquet(data, out, meta)
    if log:
        Path(log).parent.mkdir(parents=True, exist_ok=True)
        Path(log).write_text("\n".join(lines) + "\n")
    return data
