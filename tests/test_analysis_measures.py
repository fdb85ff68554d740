"""kat.analysis.measures on hand-built aggregate frames whose answers are worked out by hand.

Values are chosen exactly representable in binary (0.125, 0.25, ...) so that "reaches the threshold"
is an exact comparison."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from kat.analysis import measures
from kat.analysis.data import StudyData

# ---- eq. 4.2, eq. 5.4 and first crossings ----


def test_performance_gain_is_eq_4_2_relative_to_bt():
    # means 0.6 (BT) and 0.5 (NoBT): (0.6 - 0.5) / 0.6 = 16.67 %
    assert measures.performance_gain([0.5, 0.7], [0.4, 0.6]) == pytest.approx(100 * 0.1 / 0.6)
    assert measures.performance_gain([0.5], [0.75]) == pytest.approx(-50.0)
    assert measures.performance_gain([0.5, math.nan], [0.25]) == pytest.approx(50.0)
    assert math.isnan(measures.performance_gain([0.0, 0.0], [0.3]))
    assert math.isnan(measures.performance_gain([], [0.3]))
    assert math.isnan(measures.performance_gain([0.3], []))


def test_jumpstart_benefit_is_eq_5_4_relative_to_nobt():
    # the thesis's 4vs3 example: 0.351 with transfer, 0.322 without: 9.0 %
    assert measures.jumpstart_benefit([0.351], [0.322]) == pytest.approx(100 * 0.029 / 0.322)
    assert measures.jumpstart_benefit([0.5, 0.7], [0.4, 0.6]) == pytest.approx(100 * 0.1 / 0.5)
    assert math.isnan(measures.jumpstart_benefit([0.3], [0.0]))
    assert math.isnan(measures.jumpstart_benefit([], [0.3]))


def test_first_crossing():
    curve = [0.1, 0.3, 0.5, 0.4, 0.6]
    assert measures.first_crossing(curve, 0.45) == 2
    assert measures.first_crossing(curve, 0.5) == 2  # reaching the threshold exactly counts
    assert measures.first_crossing(curve, 0.0) == 0
    assert measures.first_crossing(curve, 0.6) == 4
    assert measures.first_crossing(curve, 0.61) is None
    assert measures.first_crossing(curve, math.nan) is None
    assert measures.first_crossing([], 0.1) is None


# ---- hand-built study frames ----


def _ne_study(spec: dict, final: list[dict] | None = None) -> StudyData:
    """NE runs from {(method, variant, task, transfer, seed): max_performance curve}; the run's final
    performance is its curve's last value."""
    runs, progress = [], []
    for (method, variant, task, transfer, seed), curve in spec.items():
        cell = {
            "kind": "ne",
            "method": method,
            "variant": variant,
            "task": task,
            "transfer": transfer,
            "seed": seed,
        }
        runs.append(
            {
                **cell,
                "algorithm": None,
                "final_max_performance": curve[-1],
                "champion_complexity": 10 + seed,
            }
        )
        for g, value in enumerate(curve):
            progress.append({**cell, "generation": g, "max_performance": value, "champion_complexity": 10})
    ne_final = pd.DataFrame(
        final or [], columns=["method", "variant", "task", "transfer", "seed", "performance", "complexity"]
    )
    return StudyData(pd.DataFrame(runs), pd.DataFrame(progress), ne_final, _td_frame({}))


def _td_frame(spec: dict, block_length: int = 100) -> pd.DataFrame:
    rows = []
    for (algorithm, task, transfer, seed), curve in spec.items():
        for b, value in enumerate(curve):
            rows.append(
                {
                    "algorithm": algorithm,
                    "task": task,
                    "transfer": transfer,
                    "seed": seed,
                    "block": b,
                    "first_episode": b * block_length,
                    "episodes": block_length,
                    "performance": value,
                }
            )
    return pd.DataFrame(
        rows,
        columns=[
            "algorithm",
            "task",
            "transfer",
            "seed",
            "block",
            "first_episode",
            "episodes",
            "performance",
        ],
    )


def _td_study(spec: dict) -> StudyData:
    runs = pd.DataFrame(
        [
            {
                "kind": "td",
                "algorithm": a,
                "method": None,
                "variant": None,
                "task": t,
                "transfer": tr,
                "seed": s,
            }
            for (a, t, tr, s) in spec
        ]
    )
    return StudyData(runs, pd.DataFrame(), pd.DataFrame(), _td_frame(spec))


NE_SPEC = {
    # neat/os/4v3: no-transfer finals 0.75 and 0.25, so the threshold is 0.5
    ("neat", "os", "4v3", "nt", 0): [0.125, 0.25, 0.5, 0.75],  # reaches 0.5 exactly in generation 3
    ("neat", "os", "4v3", "nt", 1): [0.125, 0.25, 0.25, 0.25],  # never: censored at 4
    ("neat", "os", "4v3", "bt", 0): [0.375, 0.625, 0.75, 0.75],  # generation 2
    ("neat", "os", "4v3", "bt", 1): [0.5, 0.5, 0.625, 0.625],  # generation 1
    # the source run is far better; it must affect neither the threshold nor the rows
    ("neat", "os", "3v2", "source", 0): [1.0, 1.0, 1.0, 1.0],
    # hyperneat/os/4v3: threshold (0.875 + 0.625) / 2 = 0.75, which no transfer run reaches in 3 generations
    ("hyperneat", "os", "4v3", "nt", 0): [0.5, 0.75, 0.875],
    ("hyperneat", "os", "4v3", "nt", 1): [0.25, 0.5, 0.625],
    ("hyperneat", "os", "4v3", "bt", 0): [0.5, 0.625, 0.625],
    ("hyperneat", "os", "4v3", "bt", 1): [0.25, 0.5, 0.5],
    # neat/ns/5v3 has no no-transfer runs: no threshold
    ("neat", "ns", "5v3", "bt", 0): [0.25, 0.5],
}


def _by_run(frame: pd.DataFrame) -> dict:
    return {(r.method, r.variant, r.task, r.transfer, r.seed): r for r in frame.itertuples(index=False)}


def test_ne_task_performance_excludes_source_and_td_runs():
    data = _ne_study(NE_SPEC)
    td_run = pd.DataFrame(
        [{"kind": "td", "algorithm": "q", "method": None, "variant": None, "task": "4v3", "transfer": "nt"}]
    )
    runs = pd.concat([data.runs, td_run], ignore_index=True)
    data = StudyData(runs, data.ne_progress, data.ne_final, data.td_progress)
    perf = measures.ne_task_performance(data)
    assert len(perf) == len(NE_SPEC) - 1
    assert "source" not in set(perf["transfer"])
    assert set(perf["method"]) == {"neat", "hyperneat"}
    runs = _by_run(perf)
    assert runs[("neat", "os", "4v3", "nt", 0)].performance == 0.75
    assert runs[("neat", "os", "4v3", "bt", 1)].complexity == 11.0


def test_ne_thresholds_are_the_mean_final_nt_performance():
    thresholds = measures.ne_thresholds(_ne_study(NE_SPEC)).set_index(["method", "variant", "task"])
    assert thresholds.loc[("neat", "os", "4v3"), "threshold"] == 0.5
    assert thresholds.loc[("hyperneat", "os", "4v3"), "threshold"] == 0.75
    assert ("neat", "ns", "5v3") not in thresholds.index
    assert ("neat", "os", "3v2") not in thresholds.index


def test_ne_efficiency_first_generation_is_one_and_censoring_is_at_the_budget():
    eff = measures.ne_efficiency(_ne_study(NE_SPEC))
    assert len(eff) == len(NE_SPEC) - 1  # no source row
    runs = _by_run(eff)
    expected = {
        ("neat", "os", "4v3", "nt", 0): (3.0, False, 4),
        ("neat", "os", "4v3", "nt", 1): (4.0, True, 4),
        ("neat", "os", "4v3", "bt", 0): (2.0, False, 4),
        ("neat", "os", "4v3", "bt", 1): (1.0, False, 4),
        ("hyperneat", "os", "4v3", "nt", 0): (2.0, False, 3),
        ("hyperneat", "os", "4v3", "nt", 1): (3.0, True, 3),
    }
    for key, (generations, censored, budget) in expected.items():
        row = runs[key]
        assert (row.generations, bool(row.censored), row.budget) == (generations, censored, budget), key
    assert runs[("neat", "os", "4v3", "bt", 0)].threshold == 0.5


def test_ne_efficiency_all_transfer_runs_censored():
    runs = _by_run(measures.ne_efficiency(_ne_study(NE_SPEC)))
    for seed in (0, 1):
        row = runs[("hyperneat", "os", "4v3", "bt", seed)]
        assert row.threshold == 0.75
        assert bool(row.censored)
        assert row.generations == 3.0 == row.budget


def test_ne_efficiency_without_a_threshold_is_nan():
    row = _by_run(measures.ne_efficiency(_ne_study(NE_SPEC)))[("neat", "ns", "5v3", "bt", 0)]
    assert math.isnan(row.threshold)
    assert math.isnan(row.generations)


def test_ne_efficiency_sorts_generations_before_crossing():
    shuffled = _ne_study(NE_SPEC)
    progress = shuffled.ne_progress.sample(frac=1.0, random_state=3).reset_index(drop=True)
    data = StudyData(shuffled.runs, progress, shuffled.ne_final, shuffled.td_progress)
    pd.testing.assert_frame_equal(
        measures.ne_efficiency(data).sort_values(["method", "transfer", "seed"]).reset_index(drop=True),
        measures.ne_efficiency(shuffled).sort_values(["method", "transfer", "seed"]).reset_index(drop=True),
    )


TD_SPEC = {
    # Q(λ) without transfer in 4v3: mean curve [0.125, 0.375, 0.5, 0.5] peaks at 0.5
    ("q", "4v3", "nt", 0): [0.125, 0.25, 0.5, 0.375],  # block 3
    ("q", "4v3", "nt", 1): [0.125, 0.5, 0.5, 0.625],  # block 2, although its own peak is higher
    ("q", "4v3", "bt", 0): [0.5, 0.5, 0.625, 0.625],  # block 1
    ("q", "4v3", "bt", 1): [0.25, 0.25, 0.25, 0.25],  # never: censored at 4 blocks
    # SARSA's better no-transfer curve and a perfect source run must not move the threshold
    ("sarsa", "4v3", "nt", 0): [0.25, 0.75, 0.875, 0.875],
    ("sarsa", "4v3", "bt", 0): [0.25, 0.375, 0.5, 0.75],  # block 3
    ("q", "3v2", "source", 0): [1.0, 1.0, 1.0, 1.0],
    # 5v3: a single Q(λ) run peaking at 0.25
    ("q", "5v3", "nt", 0): [0.125, 0.25, 0.125],
}


def test_td_thresholds_are_the_peak_of_the_mean_q_curve():
    thresholds = measures.td_thresholds(_td_study(TD_SPEC)).set_index("task")
    assert thresholds.loc["4v3", "threshold"] == 0.5
    assert thresholds.loc["5v3", "threshold"] == 0.25
    assert set(thresholds["reference"]) == {"q"}
    assert "3v2" not in thresholds.index


def test_td_thresholds_fall_back_to_the_algorithm_present():
    sarsa_only = {k: v for k, v in TD_SPEC.items() if k[0] == "sarsa"}
    thresholds = measures.td_thresholds(_td_study(sarsa_only)).set_index("task")
    assert thresholds.loc["4v3", "threshold"] == 0.875
    assert set(thresholds["reference"]) == {"sarsa"}


def test_td_efficiency_blocks_and_episodes():
    eff = measures.td_efficiency(_td_study(TD_SPEC))
    assert "source" not in set(eff["transfer"])
    runs = {(r.algorithm, r.task, r.transfer, r.seed): r for r in eff.itertuples(index=False)}
    expected = {
        ("q", "4v3", "nt", 0): (3.0, 300.0, False),
        ("q", "4v3", "nt", 1): (2.0, 200.0, False),
        ("q", "4v3", "bt", 0): (1.0, 100.0, False),
        ("q", "4v3", "bt", 1): (4.0, 400.0, True),
        ("sarsa", "4v3", "nt", 0): (2.0, 200.0, False),
        ("sarsa", "4v3", "bt", 0): (3.0, 300.0, False),
        ("q", "5v3", "nt", 0): (2.0, 200.0, False),
    }
    assert set(runs) == set(expected)
    for key, (blocks, episodes, censored) in expected.items():
        row = runs[key]
        assert (row.blocks, row.episodes, bool(row.censored)) == (blocks, episodes, censored), key
        assert row.block_length == 100.0
        assert row.threshold == (0.5 if key[1] == "4v3" else 0.25)
    assert runs[("q", "4v3", "bt", 1)].budget == 4


@pytest.mark.parametrize("shuffled", [False, True])
def test_td_task_performance_first_and_last_block(shuffled):
    data = _td_study(TD_SPEC)
    if shuffled:  # block order, not row order, decides first and last
        td = data.td_progress.sample(frac=1.0, random_state=5).reset_index(drop=True)
        data = StudyData(data.runs, data.ne_progress, data.ne_final, td)
        pd.testing.assert_frame_equal(
            measures.td_efficiency(data)
            .sort_values(["algorithm", "task", "transfer", "seed"])
            .reset_index(drop=True),
            measures.td_efficiency(_td_study(TD_SPEC))
            .sort_values(["algorithm", "task", "transfer", "seed"])
            .reset_index(drop=True),
        )
    perf = measures.td_task_performance(data)
    assert "source" not in set(perf["transfer"])
    row = perf[(perf.algorithm == "q") & (perf.task == "4v3") & (perf.transfer == "nt") & (perf.seed == 1)]
    assert row[["initial", "performance"]].to_numpy().tolist() == [[0.125, 0.625]]


# ---- complexity ----


def _complexity_study() -> StudyData:
    spec = {
        ("neat", "os", "4v3", "bt", 0): [0.5],
        ("neat", "os", "4v3", "bt", 1): [0.5],
        ("hyperneat", "os", "4v3", "bt", 0): [0.5],
        ("neat", "os", "3v2", "source", 0): [0.5],
    }
    genomes = [
        ("neat", "os", "4v3", "bt", 0, [10, 20, 40]),
        ("neat", "os", "4v3", "bt", 1, [30, 25]),
        ("hyperneat", "os", "4v3", "bt", 0, [5, 8]),
        ("neat", "os", "3v2", "source", 0, [100]),  # larger, but not a target task
    ]
    final = [
        {"method": m, "variant": v, "task": t, "transfer": tr, "seed": s, "performance": 0.5, "complexity": c}
        for m, v, t, tr, s, sizes in genomes
        for c in sizes
    ]
    data = _ne_study(spec, final)
    champions = {("neat", 0): 20, ("neat", 1): 30, ("hyperneat", 0): 8}
    runs = data.runs.copy()
    runs["champion_complexity"] = [champions.get((m, s), 100) for m, s in zip(runs["method"], runs["seed"])]
    return StudyData(runs, data.ne_progress, data.ne_final, data.td_progress)


def test_complexity_normalisers_are_the_largest_final_target_genome_per_method():
    assert measures.complexity_normalisers(_complexity_study()) == {"neat": 40.0, "hyperneat": 8.0}


def test_ne_complexity_normalises_champion_and_population():
    cx = measures.ne_complexity(_complexity_study())
    runs = _by_run(cx)
    assert len(cx) == 3
    neat0, neat1 = runs[("neat", "os", "4v3", "bt", 0)], runs[("neat", "os", "4v3", "bt", 1)]
    hyper0 = runs[("hyperneat", "os", "4v3", "bt", 0)]
    assert neat0.normalised == 0.5 and neat1.normalised == 0.75 and hyper0.normalised == 1.0
    assert (neat0.population_min, neat0.population_max) == (0.25, 1.0)
    assert neat0.population_mean == pytest.approx(70 / 3 / 40)
    assert (neat1.population_min, neat1.population_mean, neat1.population_max) == pytest.approx(
        (25 / 40, 27.5 / 40, 30 / 40)
    )
    assert (cx["normalised"] <= 1.0).all()
    assert (cx["population_max"] <= 1.0).all()


# ---- performance bands ----


def test_performance_bands_edges_and_shares():
    spec = {
        ("neat", "os", "4v3", "bt", 0): [0.5],
        ("neat", "os", "4v3", "nt", 0): [0.5],
        ("neat", "os", "3v2", "source", 0): [0.5],
    }
    values = {
        ("neat", "os", "4v3", "bt", 0): [1.0, 0.2, 0.0, 0.5, 0.19, 0.8, 0.79, 0.4],
        ("neat", "os", "4v3", "nt", 0): [0.3],
        ("neat", "os", "3v2", "source", 0): [0.9, 0.9],
    }
    final = [
        {"method": m, "variant": v, "task": t, "transfer": tr, "seed": s, "performance": p, "complexity": 1}
        for (m, v, t, tr, s), performances in values.items()
        for p in performances
    ]
    bands = measures.performance_bands(_ne_study(spec, final))
    assert set(bands["task"]) == {"4v3"}  # the source task is not a target task
    assert set(bands["transfer"]) == {"bt", "nt"}  # no empty method x variant x task x transfer cells
    for _, cell in bands.groupby(["method", "variant", "task", "transfer"]):
        assert cell["share"].sum() == pytest.approx(1.0)
        assert len(cell) == 5
    bt = bands[bands.transfer == "bt"].set_index("band")
    labels = ["[0.0, 0.2)", "[0.2, 0.4)", "[0.4, 0.6)", "[0.6, 0.8)", "[0.8, 1.0]"]
    assert [str(b) for b in bt.index] == labels
    # 0.0, 0.19 | 0.2 | 0.4, 0.5 | 0.79 | 0.8, 1.0 (the last band is closed)
    assert bt["count"].tolist() == [2, 1, 2, 1, 2]
    assert bt["share"].to_numpy() == pytest.approx(np.array([2, 1, 2, 1, 2]) / 8)
    nt = bands[bands.transfer == "nt"].set_index("band")
    assert nt["count"].tolist() == [0, 1, 0, 0, 0]
