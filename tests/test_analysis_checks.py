"""kat.analysis.checks (does evolution learn?) and the power figures of the claims report."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kat.analysis.checks import (
    learning_by_task,
    learning_cells,
    learning_markdown,
    learning_summary,
    paired_increase,
)
from kat.analysis.claims import claims_markdown, evaluate_claims
from kat.analysis.data import StudyData
from kat.analysis.stats import detectable_effect
from kat.analysis.synthetic import synthetic_study


def _study(seeds: int = 5) -> StudyData:
    return synthetic_study(seeds=seeds, tasks=("4v3", "6v5"), generations=5, population=3,
                           methods=("neat",), variants=("ons",), algorithms=("sarsa",))


def _flatten_targets(data: StudyData, drop: float) -> StudyData:
    """The same study with every target run's final generation ``drop`` below its first."""
    progress = data.ne_progress.copy()
    keys = ["method", "variant", "task", "transfer", "seed"]
    target = progress["transfer"] != "source"
    last = progress.groupby(keys)["generation"].transform("max") == progress["generation"]
    first = progress.groupby(keys)["max_performance"].transform("first")
    progress.loc[target & last, "max_performance"] = first[target & last] - drop
    return StudyData(data.runs, progress, data.ne_final, data.td_progress)


def test_rising_runs_learn_and_the_table_is_ordered():
    cells = learning_cells(_study())
    assert list(cells["transfer"][:1]) == ["source"]
    assert list(cells["task"]) == ["3v2", "4v3", "4v3", "6v5", "6v5"]
    assert cells["learns"].all()
    assert (cells["gain"] > 0).all()
    assert cells["p"].eq(0.5 ** 5).all()  # every pair rises: the smallest one-sided p of 5 pairs


def test_falling_runs_do_not_learn():
    cells = learning_cells(_flatten_targets(_study(), drop=0.05))
    target = cells[cells["transfer"] != "source"]
    assert not target["learns"].any()
    assert (target["gain"] < 0).all()
    assert "0 of 4 NE target-task cells learn" in learning_summary(cells)


def test_pooled_per_task_check():
    pooled = learning_by_task(_study())
    assert list(pooled["task"]) == ["4v3", "6v5"] and pooled["learns"].all()
    assert list(pooled["method"]) == ["all", "all"]  # one method: no per-method rows
    assert pooled["n"].eq(10).all()  # 1 method x 1 variant x 2 transfers x 5 seeds
    flat = learning_by_task(_flatten_targets(_study(), drop=0.05))
    assert not flat["learns"].any()
    md = "\n".join(learning_markdown(learning_cells(_study()), pooled))
    assert "| 4v3 | all | 10 |" in md


def test_pooled_check_per_method_tells_a_flat_method_from_a_learning_one():
    data = synthetic_study(seeds=5, tasks=("4v3",), generations=5, population=3,
                           methods=("neat", "hyperneat"), variants=("ons",), algorithms=("sarsa",))
    progress = data.ne_progress.copy()
    keys = ["method", "variant", "task", "transfer", "seed"]
    flat = (progress["transfer"] != "source") & (progress["method"] == "hyperneat")
    progress.loc[flat, "max_performance"] = progress[flat].groupby(keys)["max_performance"].transform("first")
    pooled = learning_by_task(StudyData(data.runs, progress, data.ne_final, data.td_progress))
    rows = {r.method: r for r in pooled.itertuples(index=False)}
    assert list(pooled["method"]) == ["all", "hyperneat", "neat"] and rows["all"].n == 20
    assert rows["neat"].learns and not rows["hyperneat"].learns and rows["hyperneat"].gain == 0.0


def test_too_few_seeds_are_reported_as_untestable():
    cells = learning_cells(_study(seeds=3))
    assert not cells["learns"].any()
    assert cells["min_p"].eq(0.125).all()
    assert "too few seeds" in learning_summary(cells)


def test_paired_increase_edge_cases():
    assert math.isnan(paired_increase([], [])[0])
    assert paired_increase([0.2, 0.3], [0.2, 0.3])[0] == 1.0
    p, min_p = paired_increase([0.1, 0.2, np.nan, 0.3, 0.4, 0.5, 0.6], [0.2, 0.3, 0.9, 0.4, 0.5, 0.6, 0.7])
    assert min_p == 0.5 ** 6 and p == pytest.approx(min_p)


def test_detectable_effect():
    # the t-test needs d = 0.91 at 20 + 20 runs (80 % power, alpha 0.05); Mann-Whitney slightly more
    assert 0.91 < detectable_effect(20, 20) < 0.95
    sizes = [detectable_effect(n, n) for n in (4, 5, 10, 20, 40)]
    assert sizes == sorted(sizes, reverse=True)
    assert detectable_effect(3, 3) == math.inf  # 3 + 3 runs cannot give p < 0.05
    assert math.isnan(detectable_effect(0, 5))
    assert detectable_effect(10, 10, power=0.9) > detectable_effect(10, 10)


def test_claims_report_carries_power_and_the_learning_check():
    data = _study()
    claims = evaluate_claims(data)
    md = claims_markdown(claims, "ctx", learning_cells(data))
    assert "## Check: does evolution learn at this scale?" in md
    assert "4 of 4 NE target-task cells learn" in md
    assert "80% power" in md
    evidence = [c.evidence for c in claims if len(c.evidence)]
    assert evidence
    for e in evidence:
        sized = e[(e["n_a"] > 0) & (e["n_b"] > 0)]
        assert sized["detectable_d"].notna().all() and (e["n_a"] * e["n_b"] == 0).sum() == len(e) - len(sized)
