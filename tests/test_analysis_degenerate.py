"""Degenerate data never crash the analysis, and each gives the documented result (docs/analysis.md):
every run censored, identical samples, one run per cell, NaN/inf values, studies without NE or TD runs,
and non-finite objectives guarded where they arise (the NE run loop)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

import kat.ne.reporters as reporters
from kat.analysis import figures, measures
from kat.analysis.catalogue import build_tables, write_claims
from kat.analysis.claims import INCONCLUSIVE, evaluate_claims
from kat.analysis.data import StudyData
from kat.analysis.synthetic import Effects, synthetic_study
from kat.ne.run import RunSpec, evolve
from kat.ne.settings import NESettings
from kat.sim.params import SimParams


def _small(effects: Effects | None = None, **kwargs) -> StudyData:
    return synthetic_study(effects, **{"seeds": 3, "generations": 4, "population": 4, **kwargs})


def _tables(data: StudyData) -> dict:
    tables = {t.id: t for t in build_tables(data)}
    for table in tables.values():
        table.markdown()  # renders
    return tables


def test_all_runs_censored_ties_at_the_budget():
    data = _small()
    progress = data.ne_progress.assign(max_performance=0.0)  # nobody ever reaches a threshold
    data = StudyData(data.runs, progress, data.ne_final, data.td_progress)
    eff = measures.ne_efficiency(data)
    assert eff["censored"].all() and (eff["generations"] == eff["budget"]).all()
    tables = _tables(data)
    cell = tables["4.6"].cell("os/4v3", "neat/bt")
    assert (cell["censored"], cell["n"], cell["value"]) == (3, 3, 4.0)
    assert "(3/3 censored)" in tables["4.6"].markdown()
    # identical censored samples: p = 1, d = 0
    b1 = tables["B.1"].cell("neat/os", "hyperneat/os")
    assert (b1["p"], b1["d"]) == (1.0, 0.0)
    verdicts = {c.id: c.verdict for c in evaluate_claims(data)}
    assert verdicts["transfer_efficiency"] == INCONCLUSIVE


def test_identical_samples_give_p_one_and_d_zero():
    same = {"neat": 0.0, "hyperneat": 0.0}
    data = _small(Effects(noise=0.0, complexity_noise=0.0, td_noise=0.0, method=same))
    tables = _tables(data)
    cell = tables["B.11"].cell("neat/os", "hyperneat/os")
    assert (cell["p"], cell["d"]) == (1.0, 0.0)
    assert tables["A.1"].cell("os/neat/bt", "4v3")["sd"] == 0.0
    verdicts = {c.id: c.verdict for c in evaluate_claims(data)}
    assert verdicts["hyperneat_beats_neat"] == INCONCLUSIVE


def test_one_run_per_cell():
    data = _small(seeds=1)
    tables = _tables(data)
    a1 = tables["A.1"].cell("ons/hyperneat/bt", "6v5")
    assert a1["n"] == 1 and math.isnan(a1["sd"]) and "n/a" in tables["A.1"].markdown()
    d = tables["D.1"].cell("ns-os", "neat/4v3")
    assert math.isnan(d["value"])  # Cohen's d needs a spread
    p = tables["B.11"].cell("neat/os", "hyperneat/os")["p"]
    assert p == 1.0  # the smallest p one run against one can give
    assert all(c.verdict == INCONCLUSIVE for c in evaluate_claims(data) if c.id != "gain_4_to_11")
    assert {c.id: c.verdict for c in evaluate_claims(data)}["gain_4_to_11"] == INCONCLUSIVE


def test_nan_and_inf_values_are_left_out_and_reported(tmp_path):
    data = _small()
    runs = data.runs.copy()
    ne = runs.index[runs["kind"] == "ne"]
    runs.loc[ne[:4], "final_max_performance"] = np.nan
    runs.loc[ne[4:6], "final_max_performance"] = np.inf
    data = StudyData(runs, data.ne_progress, data.ne_final, data.td_progress)
    assert measures.nonfinite_counts(data) == {"NE runs' final task performance": 6}
    tables = _tables(data)
    assert all(any("Left out as NaN or infinite: 6" in n for n in t.notes) for t in tables.values())
    # the first NEAT OS cells lost their first runs: the remaining ones are averaged
    counts = tables["A.1"].long.set_index(["row", "column"])["n"]
    assert counts.min() >= 1 and counts.max() == 3
    assert np.isfinite(tables["A.1"].long["mean"]).all()
    write_claims(data, tmp_path / "claims.md")
    assert "Left out as NaN or infinite: 6" in (tmp_path / "claims.md").read_text()


@pytest.mark.parametrize("without", ["td", "ne", "everything"])
def test_studies_without_some_runs(without, tmp_path):
    data = _small()
    empty = pd.DataFrame()
    if without == "td":
        data = StudyData(data.runs[data.runs["kind"] == "ne"], data.ne_progress, data.ne_final, empty)
    elif without == "ne":
        data = StudyData(data.runs[data.runs["kind"] == "td"], empty, empty, data.td_progress)
    else:
        data = StudyData(empty, empty, empty, empty)
    tables = _tables(data)
    assert "A.1" in tables and "5.5" in tables
    claims = evaluate_claims(data)
    assert len(claims) == 11
    # (that every figure the remaining data allow renders is tested in test_analysis_figures.py)
    assert ("5.1" in figures.figure_ids(data)) == (without == "ne")


def test_a_malformed_aggregate_is_refused():
    data = _small()
    with pytest.raises(ValueError, match="lacks the columns"):
        StudyData(data.runs.drop(columns=["final_max_performance"]), data.ne_progress, data.ne_final,
                  data.td_progress)


def test_non_finite_objectives_are_counted_as_zero_and_reported(monkeypatch, capsys):
    real = reporters.evaluate_policies

    def broken(*args, **kwargs):
        ev = real(*args, **kwargs)
        ev.hold_seconds[:2] = [np.nan, np.inf]
        return ev

    monkeypatch.setattr(reporters, "evaluate_policies", broken)
    spec = RunSpec("neat", "os", "3v2", 0, 2, NESettings.from_dict({"pop_size": 6, "trials": 1}),
                   SimParams(max_cycles=200))
    result = evolve(spec, progress=__import__("sys").stderr)
    assert (result.generations["nonfinite_objectives"] == 2).all()
    assert np.isfinite(result.generations["max_objective_s"]).all()
    final = result.final["objective_s"]
    assert np.isfinite(final).all() and (final.iloc[:2] == 0).all()
    assert "2 non-finite objectives counted as 0 s" in capsys.readouterr().err
