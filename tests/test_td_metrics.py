"""§5.5.3 transfer metrics on hand-made learning curves."""

from __future__ import annotations

import pandas as pd
import pytest

from kat.td.metrics import (
    asymptotic_gain,
    block_size,
    curve_of,
    jump_start,
    mean_curve,
    reward_area_ratio,
    time_to_threshold,
    total_reward,
    transfer_metrics,
)

BT = [0.35, 0.42, 0.50, 0.49]
NOBT = [0.30, 0.38, 0.44, 0.48]


def test_jump_start_is_eq_5_4_on_the_first_block():
    assert jump_start(BT, NOBT) == pytest.approx((0.35 - 0.30) / 0.30)
    # the thesis's 4v3 example: 0.351 with transfer against 0.322 without is a 9.0% benefit
    assert jump_start([0.351], [0.322]) == pytest.approx(0.0901, abs=1e-4)


def test_asymptotic_performance_total_reward_and_area_ratio():
    assert asymptotic_gain(BT, NOBT) == pytest.approx(0.01)
    assert total_reward(BT) == pytest.approx(150 * 1.76)
    assert total_reward(BT, block=10) == pytest.approx(17.6)
    assert reward_area_ratio(BT, NOBT) == pytest.approx(1.76 / 1.60)


def test_time_to_threshold_counts_episodes_to_the_end_of_the_first_block_reaching_it():
    assert time_to_threshold(BT, 0.42) == 300
    assert time_to_threshold(NOBT, 0.42) == 450
    assert time_to_threshold(NOBT, 0.9) is None
    # Table 5.5 counts blocks of 150: reaching the threshold in block 35 is 5250 episodes
    assert time_to_threshold([0.0] * 34 + [0.418], 0.418) == 5250


def test_all_metrics_with_the_default_threshold():
    m = transfer_metrics(BT, NOBT)
    assert m["threshold"] == 0.48  # the peak without transfer
    assert m["time_to_threshold_bt"] == 450 and m["time_to_threshold_nobt"] == 600
    assert m["start_bt"] == 0.35 and m["final_nobt"] == 0.48
    assert m["reward_area_ratio"] == pytest.approx(1.1)


def test_curves_from_logs(tmp_path):
    log = pd.DataFrame({"block": [1, 0], "performance": [0.4, 0.2], "episodes": [150, 150]})
    assert curve_of(log).tolist() == [0.2, 0.4]  # in block order
    other = log.assign(performance=[0.6, 0.4])
    path = tmp_path / "log.parquet"
    other.to_parquet(path)
    assert mean_curve([log, path]).tolist() == pytest.approx([0.3, 0.5])
    assert curve_of(tmp_path).tolist() == [0.4, 0.6]  # a run directory
    assert block_size(path) == 150
    with pytest.raises(ValueError, match="different numbers of blocks"):
        mean_curve([log, log.iloc[:1]])
