"""Progress display: plain periodic lines off a terminal, a tqdm bar on one, hooks in the long commands."""

from __future__ import annotations

import io

import numpy as np

from kat.progress import Progress


def test_plain_lines_off_a_terminal_are_periodic_and_final():
    out = io.StringIO()
    with Progress(5, "job", "gen", stream=out, interval=3600.0) as bar:
        bar.write("a message\n")
        for i in range(5):
            bar.update_to(i + 1, max="1 s")
    lines = out.getvalue().splitlines()
    assert lines[0] == "a message"
    assert len(lines) == 2 and lines[1].startswith("job: 5/5 gen (100%), ") and "ETA 0:00:00" in lines[1]
    assert lines[1].endswith(", max 1 s") and "gen/s" in lines[1]
    every = io.StringIO()
    with Progress(3, "job", "gen", stream=every, interval=0.0) as bar:
        for i in range(3):
            bar.update_to(i + 1)
    assert [line.split(":")[1].split()[0] for line in every.getvalue().splitlines()] == ["1/3", "2/3", "3/3"]


def test_a_terminal_gets_a_tqdm_bar_with_rate_and_eta():
    out = io.StringIO()
    with Progress(4, "job", "gen", stream=out, tty=True) as bar:
        bar.write("above the bar\n")
        for i in range(4):
            bar.update_to(i + 1)
    text = out.getvalue()
    assert "above the bar" in text and "4/4" in text and "gen/s" in text and "100%" in text


def test_disabled_progress_prints_nothing():
    out = io.StringIO()
    with Progress(2, "job", stream=out, enabled=False) as bar:
        bar.update_to(2)
    assert out.getvalue() == ""


def test_kat_sim_in_batches_gives_the_single_call_episodes():
    from kat.cli import evaluate_with_progress
    from kat.policies import make_baseline
    from kat.sim import Task, evaluate

    task, policy = Task.parse("3v2"), make_baseline("random")
    batched = evaluate_with_progress(task, policy, 2300, 7, None, 1, quiet=True)
    whole = evaluate(task, policy, 2300, 7)
    for name in ("episode", "hold_cycles", "passes", "end_reason", "dispersion"):
        np.testing.assert_array_equal(getattr(batched, name), getattr(whole, name))


def test_evolve_reports_every_generation():
    from kat.ne.run import RunSpec, evolve
    from kat.ne.settings import NESettings

    seen = []
    evolve(RunSpec("neat", "os", "3v2", 0, 3, NESettings(pop_size=8, trials=2, max_species=2)), progress=None,
           reporter=lambda done, row: seen.append((done, row["generation"])))
    assert seen == [(1, 0), (2, 1), (3, 2)]


def test_td_learning_reports_every_block(tmp_path):
    from kat.td.config import TDConfig
    from kat.td.run import TDRunSpec, run_td

    seen = []
    run_td(TDRunSpec("3v2", 1, TDConfig(block=40), 100), tmp_path, progress=None,
           reporter=lambda done, row: seen.append(done))
    assert seen == [40, 80, 100]
