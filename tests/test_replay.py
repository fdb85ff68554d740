"""Replays: a tiny run's champion rebuilt and replayed, the same bytes on every rendering, key moments."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from PIL import Image

from kat.cli import main
from kat.ne.champion import load_champion
from kat.ne.evaluation import trial_indices
from kat.ne.run import RunSpec, evolve, write_run
from kat.ne.settings import NESettings
from kat.replay import record_episode
from kat.replay.render import frame_cycles, key_moments
from kat.sim import SimParams, evaluate

TINY = NESettings(pop_size=8, trials=2, max_species=2, max_species_size=8)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    write_run(evolve(RunSpec("neat", "os", "3v2", 4, 2, TINY), progress=None), out)
    return out


def test_rebuilt_champion_scores_its_recorded_objective(tiny_run):
    champion = load_champion(tiny_run)
    episodes = trial_indices(champion.generation, TINY.trials)
    result = evaluate("3v2", champion.policy, TINY.trials, champion.seed, champion.sim,
                      episode_index=episodes)
    assert result.hold_seconds.mean() == pytest.approx(champion.objective_s, abs=1e-12)


def test_recording_matches_the_simulator(tiny_run):
    champion = load_champion(tiny_run)
    rec = record_episode("4v3", champion.policy, 4, 2, champion.sim, "x")
    reference = evaluate("4v3", champion.policy, 1, 4, champion.sim, first_episode=2)
    assert rec.hold_cycles == reference.hold_cycles[0]
    assert len(rec.decision_cycle) == reference.decisions[0]
    assert int((rec.decision_action > 0).sum()) == reference.passes[0]
    passes = rec.decision_receiver[rec.decision_action > 0]
    kickers = rec.decision_holder[rec.decision_action > 0]
    assert ((passes >= 0) & (passes < 4)).all() and (passes != kickers).all()
    moments = key_moments(rec, 5)
    assert moments[0] == rec.decision_cycle[0] and moments[-1] == rec.last_cycle and len(moments) <= 5
    assert rec.last_cycle == rec.hold_cycles  # the text regime's trace ends at the hold time


@pytest.mark.parametrize("policy", ["hold", "random", "handcoded"])
def test_released_regime_episodes_replay(policy):
    params = SimParams.of_regime("released", turnover_cycles=20)
    rec = record_episode("3v2", policy, 0, 1, params)
    reference = evaluate("3v2", policy, 1, 0, params, first_episode=1)
    assert rec.hold_cycles == reference.hold_cycles[0]
    assert len(rec.decision_cycle) == reference.decisions[0]
    # the released hold time counts the referee's last check, one cycle after the trace ends
    assert rec.last_cycle == rec.hold_cycles - 1


def test_frame_cycles_keep_the_end_and_the_budget():
    for cycles, budget in ((40, 150), (4500, 150), (301, 10)):
        frames = frame_cycles(cycles, budget)
        assert frames[0] == 0 and frames[-1] == cycles and len(frames) <= budget
        assert np.all(np.diff(frames) > 0)


def test_kat_replay_writes_the_same_bytes_every_time(tiny_run, tmp_path, capsys):
    outputs = []
    for name in ("a", "b"):
        gif, png, svg = (tmp_path / f"{name}.{ext}" for ext in ("gif", "png", "svg"))
        argv = ["replay", str(tiny_run), "--out", str(gif), "--frames", str(png), "--max-frames", "30"]
        assert main(argv) == 0
        assert main(["replay", str(tiny_run), "--task", "5v4", "--frames", str(svg)]) == 0
        outputs.append([p.read_bytes() for p in (gif, png, svg)])
    assert outputs[0] == outputs[1]
    gif = Image.open(tmp_path / "a.gif")
    assert gif.n_frames > 10 and gif.size[0] > 100
    assert b"<dc:date>" not in outputs[0][2]
    assert "held" in capsys.readouterr().out


def test_baseline_replay_and_clear_errors(tmp_path, capsys):
    argv = ["replay", "--policy", "handcoded", "--task", "3v2", "--frames", str(tmp_path / "h.png")]
    assert main(argv) == 0
    with pytest.raises(SystemExit) as exc:
        main(["replay", "--frames", str(tmp_path / "h.png")])
    assert exc.value.code == 2
    with pytest.raises(SystemExit):
        main(["replay", "--policy", "hold", "--out", str(tmp_path / "h.webm")])
    assert "must end in one of .gif, .mp4" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="not a finished NE run"):
        main(["replay", str(tmp_path), "--out", str(tmp_path / "x.gif")])


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not installed")
def test_mp4_is_deterministic(tiny_run, tmp_path):
    a, b = tmp_path / "a.mp4", tmp_path / "b.mp4"
    for path in (a, b):
        assert main(["replay", str(tiny_run), "--out", str(path), "--max-frames", "20"]) == 0
    assert a.read_bytes() == b.read_bytes() and a.stat().st_size > 1000


def test_a_full_state_champion_plays_only_its_own_task(tmp_path, capsys):
    run = tmp_path / "full"
    spec = RunSpec("neat", "os", "3v2", 1, 1, TINY.replace(neat_inputs="full"))
    write_run(evolve(spec, progress=None), run)
    assert not load_champion(run).task_independent
    with pytest.raises(SystemExit) as exc:
        main(["replay", str(run), "--task", "4v3", "--out", str(tmp_path / "x.gif")])
    assert exc.value.code == 2 and "full state of 3v2" in capsys.readouterr().err
    assert main(["replay", str(run), "--frames", str(tmp_path / "x.png")]) == 0
