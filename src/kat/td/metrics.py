"""Transfer metrics of §5.5.3 (Taylor et al. 2007; Torrey & Shavlik 2009) from TD learning curves.

A learning curve is the per-block task performance of a run's ``log.parquet`` (mean hold time per block
of 150 episodes, normalised by 18 s), or the mean of several runs' curves. With transfer (BT) and
without (NoBT):

* jump-start (eq. 5.4): (TP_BT - TP_NoBT) / TP_NoBT on the initial performance (first block);
* asymptotic performance: TP_BT - TP_NoBT on the final block;
* total reward: the area under a curve, sum over blocks of performance x episodes in the block;
* reward area ratio: area_BT / area_NoBT;
* time to threshold: episodes played when a curve's block first reaches the threshold (default: the
  peak of the NoBT curve, as the thesis uses the peak of Q(λ) without transfer); None if never.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np
import pandas as pd

Curve = np.ndarray


def read_log(log: pd.DataFrame | str | os.PathLike) -> pd.DataFrame:
    """A run's block log: a frame as it is, a log.parquet file or a run directory."""
    if isinstance(log, pd.DataFrame):
        return log
    path = os.fspath(log)
    return pd.read_parquet(os.path.join(path, "log.parquet") if os.path.isdir(path) else path)


def curve_of(log: pd.DataFrame | str | os.PathLike, column: str = "performance") -> Curve:
    """The per-block curve of one run."""
    return read_log(log).sort_values("block")[column].to_numpy(dtype=np.float64)


def block_size(log: pd.DataFrame | str | os.PathLike) -> int:
    """Episodes per block of a run (its first block's)."""
    return int(read_log(log).sort_values("block")["episodes"].iloc[0])


def mean_curve(logs: Iterable[pd.DataFrame | str | os.PathLike], column: str = "performance") -> Curve:
    """The block-by-block mean over runs (all runs must have the same number of blocks)."""
    curves = [curve_of(log, column) for log in logs]
    if not curves:
        raise ValueError("no runs given")
    if len({len(c) for c in curves}) != 1:
        raise ValueError(f"runs have different numbers of blocks: {sorted({len(c) for c in curves})}")
    return np.mean(curves, axis=0)


def jump_start(bt: Curve, nobt: Curve, blocks: int = 1) -> float:
    """Eq. 5.4 on the mean of the first ``blocks`` blocks."""
    start_bt, start_nobt = float(np.mean(bt[:blocks])), float(np.mean(nobt[:blocks]))
    return (start_bt - start_nobt) / start_nobt if start_nobt else float("nan")


def asymptotic_gain(bt: Curve, nobt: Curve, blocks: int = 1) -> float:
    """Difference in performance over the last ``blocks`` blocks."""
    return float(np.mean(bt[-blocks:]) - np.mean(nobt[-blocks:]))


def total_reward(curve: Curve, block: int = 150) -> float:
    """Area under the curve: performance summed over every episode (each block counts ``block``)."""
    return float(np.sum(curve) * block)


def reward_area_ratio(bt: Curve, nobt: Curve, block: int = 150) -> float:
    area = total_reward(nobt, block)
    return total_reward(bt, block) / area if area else float("nan")


def time_to_threshold(curve: Curve, threshold: float, block: int = 150) -> int | None:
    """Episodes played by the end of the first block whose performance reaches ``threshold``."""
    hits = np.flatnonzero(np.asarray(curve) >= threshold)
    return int((hits[0] + 1) * block) if len(hits) else None


def transfer_metrics(bt: Curve, nobt: Curve, threshold: float | None = None, block: int = 150) -> dict:
    """All §5.5.3 metrics of a curve with transfer against one without (same block size)."""
    bt, nobt = np.asarray(bt, dtype=np.float64), np.asarray(nobt, dtype=np.float64)
    if threshold is None:
        threshold = float(np.max(nobt))
    return {
        "jump_start": jump_start(bt, nobt),
        "start_bt": float(bt[0]), "start_nobt": float(nobt[0]),
        "asymptotic_gain": asymptotic_gain(bt, nobt),
        "final_bt": float(bt[-1]), "final_nobt": float(nobt[-1]),
        "total_reward_bt": total_reward(bt, block), "total_reward_nobt": total_reward(nobt, block),
        "reward_area_ratio": reward_area_ratio(bt, nobt, block),
        "threshold": float(threshold),
        "time_to_threshold_bt": time_to_threshold(bt, threshold, block),
        "time_to_threshold_nobt": time_to_threshold(nobt, threshold, block),
    }
