"""Evaluating a generation: every genome plays the same ``trials`` start positions (common random
numbers make the comparison between genomes fair); per-genome means feed the searches."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kat.policies.table import Policy, PolicyTable
from kat.sim.batch import evaluate
from kat.sim.params import SimParams
from kat.sim.task import Task

CHUNK = 25  # genomes per compiled batch (bounds memory for 160,000-weight substrates)


@dataclass(frozen=True)
class GenerationEvaluation:
    """Per-genome means over the generation's trials."""

    hold_seconds: np.ndarray
    passes: np.ndarray
    dispersion: np.ndarray
    ball_centre: np.ndarray


def trial_indices(generation: int, trials: int) -> np.ndarray:
    """Episode stream indices of a generation's trials: fresh start positions every generation."""
    return generation * trials + np.arange(trials, dtype=np.int64)


def evaluate_policies(
    policies: list[Policy],
    task: Task,
    params: SimParams,
    trials: int,
    seed: int,
    generation: int,
    workers: int = 1,
) -> GenerationEvaluation:
    """Play ``trials`` episodes per policy (the same start positions for all) and average them."""
    starts = trial_indices(generation, trials)
    columns = {k: [] for k in ("hold", "passes", "dispersion", "ball")}
    for lo in range(0, len(policies), CHUNK):
        chunk = policies[lo : lo + CHUNK]
        n = len(chunk)
        result = evaluate(
            task,
            PolicyTable.pack(chunk),
            n * trials,
            seed,
            params,
            episode_policy=np.repeat(np.arange(n), trials),
            episode_index=np.tile(starts, n),
            workers=workers,
        )
        columns["hold"].append(result.hold_seconds.reshape(n, trials).mean(axis=1))
        columns["passes"].append(result.passes.reshape(n, trials).mean(axis=1))
        columns["dispersion"].append(result.dispersion.reshape(n, trials).mean(axis=1))
        columns["ball"].append(result.ball_centre.reshape(n, trials).mean(axis=1))
    joined = {k: np.concatenate(v) if v else np.zeros(0) for k, v in columns.items()}
    return GenerationEvaluation(joined["hold"], joined["passes"], joined["dispersion"], joined["ball"])
