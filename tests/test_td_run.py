"""TD runs: artifacts, byte-identical reruns, transfer from a saved run, a learning sanity check, the
``kat td`` command and the benchmark."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from kat.cli import main
from kat.io import read_parquet_metadata
from kat.td import Learner, TDConfig
from kat.td.run import TDRunSpec, Transfer, initial_weights, load_run, run_td
from kat.td.transfer import transfer_weights

FILES = ("log.parquet", "weights.npy", "run.json")


@pytest.fixture(scope="module")
def source_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("td") / "sarsa-3v2"
    run_td(TDRunSpec("3v2", 4, TDConfig(), 300), out, progress=None)
    return out


def test_a_run_writes_its_artifacts(source_run):
    log = pd.read_parquet(source_run / "log.parquet")
    assert log["block"].tolist() == [0, 1] and log["episodes"].tolist() == [150, 150]
    assert log["first_episode"].tolist() == [0, 150]
    np.testing.assert_allclose(log["performance"], log["hold_seconds"] / 18.0)
    assert (log["turnovers"] + log["out_of_bounds"] + log["capped"]).tolist() == [150, 150]
    assert set(log["task"]) == {"3v2"} and set(log["transfer"]) == {"none"}
    meta = read_parquet_metadata(source_run / "log.parquet")
    assert meta == json.loads((source_run / "run.json").read_text())
    assert meta["seed"] == 4 and meta["episodes"] == 300 and meta["td"]["alpha"] == 0.125
    assert meta["td"]["epsilon"] == 0.01 and meta["sim"]["turnover_cycles"] == 4
    assert meta["coding"]["n_features"] == 3872
    saved = load_run(source_run)
    assert saved.weights.shape == (3, 3872) and saved.weights.any()
    assert saved.task.name == "3v2" and saved.config == TDConfig(epsilon=0.01)


def test_reruns_are_byte_identical(source_run, tmp_path):
    run_td(TDRunSpec("3v2", 4, TDConfig(), 300), tmp_path / "again", progress=None)
    for name in FILES:
        assert (tmp_path / "again" / name).read_bytes() == (source_run / name).read_bytes(), name
    run_td(TDRunSpec("3v2", 5, TDConfig(), 300), tmp_path / "other", progress=None)
    assert (tmp_path / "other" / "weights.npy").read_bytes() != (source_run / "weights.npy").read_bytes()


@pytest.mark.parametrize("mapping", ["related", "zero"])
def test_a_target_run_starts_from_the_mapped_source_weights(source_run, tmp_path, mapping):
    saved = load_run(source_run)
    spec = TDRunSpec("4v3", 0, TDConfig(), 150, transfer=Transfer(saved, mapping))
    start = initial_weights(spec)
    np.testing.assert_array_equal(start, transfer_weights(saved.coding, saved.weights,
                                                          TDConfig().coding("4v3"), mapping))
    assert start[3].any() == (mapping == "related")
    result = run_td(spec, tmp_path / "target", progress=None)
    assert set(result.log["transfer"]) == {mapping}
    meta = json.loads((tmp_path / "target" / "run.json").read_text())
    assert meta["transfer"]["mapping"] == mapping and meta["transfer"]["source_task"] == "3v2"
    assert meta["transfer"]["source_weights_sha256"] == saved.meta["weights_sha256"]
    assert meta["episodes"] == 150


def test_default_run_lengths():
    assert TDRunSpec("3v2", 0).episodes == 4500
    assert TDRunSpec("5v4", 0).episodes == 15000


def test_sarsa_holds_longer_after_a_few_hundred_episodes():
    firsts, lasts = [], []
    for seed in range(3):
        learner = Learner("3v2", TDConfig())
        first = learner.learn(seed, 0, 150).hold_seconds.mean()
        learner.learn(seed, 150, 450)
        last = learner.learn(seed, 600, 150).hold_seconds.mean()
        firsts.append(first)
        lasts.append(last)
    assert np.mean(lasts) > np.mean(firsts) + 0.5, (firsts, lasts)


def test_q_lambda_runs_greedily(tmp_path):
    result = run_td(TDRunSpec("3v2", 1, TDConfig(algorithm="q"), 150), tmp_path / "q", progress=None)
    assert set(result.log["algorithm"]) == {"q"}
    assert json.loads((tmp_path / "q" / "run.json").read_text())["td"]["epsilon"] == 0.0


def test_kat_td_run_and_metrics(tmp_path, capsys):
    src, bt, nobt = tmp_path / "src", tmp_path / "bt", tmp_path / "nobt"
    assert main(["td", "run", "--task", "3v2", "--episodes", "150", "--seed", "2", "--quiet",
                 "--set", "lam=0.3", "--out", str(src)]) == 0
    assert "td sarsa 3v2 seed 2: 150 episodes" in capsys.readouterr().out
    assert all((src / name).exists() for name in FILES)
    assert load_run(src).config.lam == 0.3
    assert main(["td", "run", "--task", "4v3", "--episodes", "300", "--transfer-from", str(src),
                 "--mapping", "zero", "--out", str(bt)]) == 0
    out = capsys.readouterr()
    assert "transfer: zero from" in out.out and "block 2/2" in out.err  # progress goes to stderr
    assert main(["td", "run", "--task", "4v3", "--episodes", "300", "--quiet", "--out", str(nobt)]) == 0
    capsys.readouterr()
    assert main(["td", "metrics", "--transfer", str(bt), "--scratch", str(nobt)]) == 0
    text = capsys.readouterr().out
    assert "jump_start" in text and "reward_area_ratio" in text and "time_to_threshold_bt" in text


@pytest.mark.parametrize("argv,message", [
    (["td", "run", "--out", "x", "--algorithm", "td0"], "--algorithm: 'td0' — one of sarsa, q"),
    (["td", "run", "--out", "x", "--set", "lambda=1"], "unknown td key; did you mean lam?"),
    (["td", "run", "--out", "x", "--set", "lam"], "KEY=VALUE with KEY a td setting"),
    (["td", "run", "--out", "x", "--episodes", "0"], "--episodes: '0' — an integer >= 1"),
    (["td", "run", "--out", "x", "--transfer-from", "/nonexistent"], "an existing directory"),
])
def test_kat_td_refuses_bad_arguments(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2  # argparse: refused before any work
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("argv,text", [(["td", "--help"], "metrics"),
                                       (["td", "run", "--help"], "--transfer-from")])
def test_kat_td_help(capsys, argv, text):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 0 and text in capsys.readouterr().out


def test_bench_td_reports_learning_episodes_per_second():
    proc = subprocess.run(
        [sys.executable, "-m", "kat.bench", "td", "--tasks", "3v2", "--episodes", "200", "--repeats", "1"],
        capture_output=True, text=True, check=True, timeout=600,
    )
    lines = proc.stdout.strip().splitlines()
    assert lines[0].split()[:3] == ["task", "algorithm", "learn"]
    fields = lines[1].split()
    assert fields[:2] == ["3v2", "sarsa"] and float(fields[2].replace(",", "")) > 0
