"""Tables A.1, 4.5-4.9 (neuro-evolution) and 5.5-5.6 (TD) from a study's aggregate data."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import NamedTuple

import numpy as np
import pandas as pd

from kat.analysis import measures
from kat.analysis.data import ALGORITHM_LABEL, StudyData
from kat.analysis.labels import labels_for, task_label
from kat.analysis.table import Table


def _mean_sd(values) -> dict:
    values = np.asarray(values, dtype=np.float64)
    values = values[np.isfinite(values)]
    n = len(values)
    return {
        "mean": float(values.mean()) if n else math.nan,
        "sd": float(values.std(ddof=1)) if n > 1 else math.nan,
        "n": n,
    }


def _tasks_labels(tasks) -> dict[str, str]:
    return {t: task_label(t) for t in tasks}


def _transfer_cells(data: StudyData, frame: pd.DataFrame) -> Iterator[tuple[str, pd.DataFrame]]:
    """The rows of A.1 and Q.1: ("variant/method/transfer", that cell's rows of ``frame``), variant by
    variant, transfer (BT) before none (NBT), the methods in the study's order."""
    for variant in data.variants:
        for transfer in ("bt", "nt"):
            for method in data.methods:
                cell = (frame.variant == variant) & (frame.method == method) & (frame.transfer == transfer)
                yield f"{variant}/{method}/{transfer}", frame[cell]


def table_a1(data: StudyData) -> Table:
    rows, records = [], []
    for key, sel in _transfer_cells(data, measures.ne_task_performance(data)):
        rows.append(key)
        for task in data.tasks:
            records.append({"row": key, "column": task, **_mean_sd(sel.loc[sel.task == task, "performance"])})
    return Table(
        "A.1",
        "Normalised task performance (mean ± sd over runs)",
        "mean_sd",
        rows,
        list(data.tasks),
        pd.DataFrame(records),
        caption="Normalised task performance of each run's best final-generation genome "
        "(hold time / 18 s); NBT = evolved in the target task without behaviour transfer.",
        labels={**labels_for(rows), **_tasks_labels(data.tasks)},
    )


def table_4_5(data: StudyData) -> Table:
    perf = measures.ne_task_performance(data)
    rows, records = [], []
    for variant in data.variants:
        for method in data.methods:
            key = f"{variant}/{method}"
            rows.append(key)
            sel = perf[(perf.variant == variant) & (perf.method == method)]
            for task in data.tasks:
                at = sel[sel.task == task]
                records.append(
                    {
                        "row": key,
                        "column": task,
                        "value": measures.performance_gain(
                            at.loc[at.transfer == "bt", "performance"],
                            at.loc[at.transfer == "nt", "performance"],
                        ),
                    }
                )
    return Table(
        "4.5",
        "Behaviour-transfer performance gain (eq. 4.2)",
        "percent",
        rows,
        list(data.tasks),
        pd.DataFrame(records),
        caption="(mean BT - mean NoBT) / mean BT of the normalised task performance, in percent.",
        labels={**labels_for(rows), **_tasks_labels(data.tasks)},
    )


def table_4_6(data: StudyData) -> Table:
    eff = measures.ne_efficiency(data)
    columns = [f"threshold/{m}" for m in data.methods]
    columns += [f"{m}/{t}" for m in data.methods for t in ("nt", "bt")]
    rows, records = [], []
    for variant in data.variants:
        for task in data.tasks:
            key = f"{variant}/{task}"
            rows.append(key)
            for method in data.methods:
                sel = eff[(eff.method == method) & (eff.variant == variant) & (eff.task == task)]
                threshold = float(sel["threshold"].iloc[0]) if len(sel) else math.nan
                records.append(
                    {
                        "row": key,
                        "column": f"threshold/{method}",
                        "value": threshold,
                        "digits": 3,
                        "censored": 0,
                        "n": 0,
                    }
                )
                for transfer in ("nt", "bt"):
                    runs = sel[sel.transfer == transfer]
                    values = runs["generations"].to_numpy(dtype=float)
                    records.append(
                        {
                            "row": key,
                            "column": f"{method}/{transfer}",
                            "value": float(np.nanmean(values)) if np.isfinite(values).any() else math.nan,
                            "digits": 1,
                            "censored": int(runs["censored"].sum()),
                            "n": len(runs),
                        }
                    )
    return Table(
        "4.6",
        "Search efficiency: generations to reach the task-performance threshold",
        "efficiency",
        rows,
        columns,
        pd.DataFrame(records),
        caption="Threshold = mean final task performance of the method x variant's no-transfer runs "
        "in that task. Generations counted in the target task (first generation = 1); a run "
        "that never reaches the threshold counts as the full budget and is reported as "
        "censored.",
        labels={**labels_for(rows + columns)},
    )


def table_4_7(data: StudyData, method: str = "hyperneat") -> Table:
    levels = measures.ne_performance_levels(data)
    levels = levels[levels.method == method]
    columns = [f"{what}/{v}" for what in ("generations", "complexity") for v in data.variants]
    rows, records = [], []
    for task in data.tasks:
        at = levels[levels.task == task]
        for level in sorted(at["level"].unique()):
            key = f"{task}/{level:.2f}"
            rows.append(key)
            for variant in data.variants:
                sel = at[(at.level == level) & (at.variant == variant)]
                for what, column, digits in (
                    ("generations", "generations", 1),
                    ("complexity", "normalised", 3),
                ):
                    records.append(
                        {
                            "row": key,
                            "column": f"{what}/{variant}",
                            "digits": digits,
                            "value": float(sel[column].mean()) if len(sel) else math.nan,
                            "n": len(sel),
                        }
                    )
    return Table(
        "4.7",
        f"Generations to each performance level and the champion's normalised complexity "
        f"({'HyperNEAT CPPN' if method == 'hyperneat' else 'NEAT'}, behaviour transfer)",
        "number",
        rows,
        columns,
        pd.DataFrame(records, columns=["row", "column", "value", "digits", "n"]),
        caption="Level L: the run's best genome has normalised task performance in [L, L + 0.05); "
        "generations = mean first target generation at that level over the runs that got "
        "there; complexity = that champion's nodes + connections / the method's maximum.",
        labels=labels_for(rows + columns),
    )


def table_4_8(data: StudyData, method: str = "hyperneat") -> Table:
    cx = measures.ne_complexity(data)
    cx = cx[(cx.method == method) & (cx.transfer == "bt")]
    records = [
        {"row": task, "column": v, **_mean_sd(cx.loc[(cx.task == task) & (cx.variant == v), "normalised"])}
        for task in data.tasks
        for v in data.variants
    ]
    return Table(
        "4.8",
        "Normalised solution complexity of the best final genome (behaviour transfer)",
        "mean_sd",
        list(data.tasks),
        list(data.variants),
        pd.DataFrame(records),
        caption="Nodes + connections of each run's best final-generation genome (the CPPN for "
        "HyperNEAT) divided by the largest observed for the method; mean ± sd over runs.",
        labels={**_tasks_labels(data.tasks), **labels_for(data.variants)},
    )


def table_4_9(data: StudyData, method: str = "hyperneat") -> Table:
    cx = measures.ne_complexity(data)
    cx = cx[(cx.method == method) & (cx.transfer == "bt")]
    records = []
    for variant in data.variants:
        per_task = []
        for task in data.tasks:
            sel = cx[(cx.task == task) & (cx.variant == variant)]
            lo, hi = sel["population_min"].mean(), sel["population_max"].mean()
            per_task.append((lo, hi))
            records.append(
                {"row": task, "column": variant, "min": float(lo), "max": float(hi), "n": len(sel)}
            )
        lows, highs = zip(*per_task) if per_task else ((), ())
        records.append(
            {
                "row": "mean",
                "column": variant,
                "min": float(np.nanmean(lows)) if lows else math.nan,
                "max": float(np.nanmean(highs)) if highs else math.nan,
                "n": len(per_task),
            }
        )
    return Table(
        "4.9",
        "Mean minimum and maximum normalised complexity of the final population (behaviour transfer)",
        "range",
        [*data.tasks, "mean"],
        list(data.variants),
        pd.DataFrame(records),
        caption="Per run, the smallest and largest normalised complexity in the final generation; "
        "averaged over runs. The last row averages over tasks.",
        labels={**_tasks_labels(data.tasks), **labels_for(data.variants), "mean": "Mean"},
    )


def table_5_5(data: StudyData) -> Table:
    eff = measures.td_efficiency(data)
    columns = [
        "threshold",
        *[f"{a}/{t}" for a in ("q", "sarsa") if a in data.algorithms for t in ("nt", "bt")],
    ]
    records = []
    block = float(eff["block_length"].iloc[0]) if len(eff) else math.nan
    for task in data.tasks:
        sel = eff[eff.task == task]
        records.append(
            {
                "row": task,
                "column": "threshold",
                "digits": 3,
                "censored": 0,
                "n": 0,
                "value": float(sel["threshold"].iloc[0]) if len(sel) else math.nan,
            }
        )
        for column in columns[1:]:
            algorithm, transfer = column.split("/")
            runs = sel[(sel.algorithm == algorithm) & (sel.transfer == transfer)]
            records.append(
                {
                    "row": task,
                    "column": column,
                    "digits": 1,
                    "n": len(runs),
                    "censored": int(runs["censored"].sum()),
                    "value": float(runs["blocks"].mean()) if len(runs) else math.nan,
                }
            )
    reference = measures.td_thresholds(data)["reference"]
    reference_label = ALGORITHM_LABEL.get(reference.iloc[0], "Q(λ)") if len(reference) else "Q(λ)"
    return Table(
        "5.5",
        f"TD efficiency: episode blocks (x {block:g} episodes) to reach the threshold",
        "efficiency",
        list(data.tasks),
        columns,
        pd.DataFrame(records),
        caption=f"Threshold = peak of the mean no-transfer learning curve of {reference_label} "
        "(thesis §5.5.3); blocks counted from the start of target-task learning; censored runs count "
        "as the full budget.",
        labels={**_tasks_labels(data.tasks), **labels_for(columns)},
    )


def table_5_6(data: StudyData) -> Table:
    perf = measures.td_task_performance(data)
    records = []
    for algorithm in data.algorithms:
        for task in data.tasks:
            sel = perf[(perf.algorithm == algorithm) & (perf.task == task)]
            records.append(
                {
                    "row": algorithm,
                    "column": task,
                    "value": measures.jumpstart_benefit(
                        sel.loc[sel.transfer == "bt", "initial"], sel.loc[sel.transfer == "nt", "initial"]
                    ),
                }
            )
    return Table(
        "5.6",
        "TD behaviour-transfer jump-start benefit (eq. 5.4)",
        "percent",
        list(data.algorithms),
        list(data.tasks),
        pd.DataFrame(records),
        caption="(TP_BT - TP_NoBT) / TP_NoBT of the mean normalised task performance of the first "
        "episode block, in percent.",
        labels={**_tasks_labels(data.tasks), **labels_for(data.algorithms)},
    )


QD_MEASURES = {"qd_coverage": "coverage", "qd_score": "QD-score", "qd_best": "best"}


def table_q_1(data: StudyData) -> Table:
    """Beyond the thesis: every search on the quality-diversity field's own terms (kat.search.qd)."""
    qd = measures.ne_qd(data)
    columns = [f"{m}/{t}" for m in QD_MEASURES for t in data.tasks]
    rows, records = [], []
    for key, sel in _transfer_cells(data, qd):
        rows.append(key)
        for column in columns:
            measure, task = column.split("/")
            records.append({"row": key, "column": column, **_mean_sd(sel.loc[sel.task == task, measure])})
    labels = {f"{m}/{t}": f"{name} {task_label(t)}" for m, name in QD_MEASURES.items() for t in data.tasks}
    return Table(
        "Q.1",
        "Quality diversity of every search at the end of the target-task run (beyond the thesis)",
        "mean_sd",
        rows,
        columns,
        pd.DataFrame(records, columns=["row", "column", "mean", "sd", "n"]),
        caption="Each run keeps the best genome of every cell of a fixed grid over the behaviour vector "
        "(ne.me_cells_per_dim cells per property, 10^3 by default) among all genomes it evaluated; "
        "coverage = share of cells filled, QD-score = sum of the cells' best normalised task performance, "
        "best = the best of them; mean ± sd over runs. The thesis reports no QD measures.",
        labels={**labels_for(rows), **labels},
    )


class ChapterTable(NamedTuple):
    """A chapter table: how to build it from the data, and what it shows (before any data exist)."""

    build: Callable[[StudyData], Table]
    description: str


# The registry of chapters 4-5's tables (and A.1), in the thesis's order.
CHAPTER_TABLES = {
    "A.1": ChapterTable(table_a1, "Normalised task performance (mean ± sd over runs) of every method x "
                        "variant, with and without transfer"),
    "4.5": ChapterTable(table_4_5, "Behaviour-transfer performance gain (eq. 4.2) per method x variant and "
                        "task"),
    "4.6": ChapterTable(table_4_6, "Search efficiency: generations to the task-performance threshold, with "
                        "and without transfer"),
    "4.7": ChapterTable(table_4_7, "Generations to each performance level and the champion's normalised CPPN "
                        "complexity"),
    "4.8": ChapterTable(table_4_8, "Normalised complexity of HyperNEAT's best final genomes (with transfer)"),
    "4.9": ChapterTable(table_4_9, "Mean minimum and maximum normalised complexity of HyperNEAT's final "
                        "populations"),
    "5.5": ChapterTable(table_5_5, "TD efficiency: episode blocks to the threshold, SARSA(λ) and Q(λ), with "
                        "and without transfer"),
    "5.6": ChapterTable(table_5_6, "TD jump-start benefit of transfer (eq. 5.4)"),
}

# Tables beyond the thesis, after its own (ids the thesis does not use).
BEYOND_TABLES = {
    "Q.1": ChapterTable(table_q_1, "Beyond the thesis: behaviour-grid coverage, QD-score and best of every "
                        "search at the end of each target run"),
}
