"""Snakemake adapter: replay the champion of the best variant of one method in one task
(selection in kat.replay.select, rendering in kat.replay)."""

from kat.serve.client import hand_off

# on a warm job server (`kat serve`, started by the Snakefile) this script runs in a fork of it, with the
# analysis libraries already imported, and this process exits here with the job's status
hand_off()

import json
import time
from pathlib import Path

import pandas as pd

from kat.audit.provenance import record_outputs
from kat.io import atomic_path
from kat.ne.champion import load_champion
from kat.replay import record_episode, write_animation, write_frames
from kat.replay.select import best_run
from kat.study.layout import NE_PATTERN

sm = snakemake  # noqa: F821
start = time.time()
method, task = sm.wildcards.method, sm.wildcards.task
choice = best_run(pd.read_parquet(sm.input.runs_parquet), method, task)
run_dir = Path(sm.params.results) / NE_PATTERN.format(**choice)
champion = load_champion(run_dir)
label = f"{method}/{choice['variant']} {choice['transfer']} champion (seed {choice['seed']})"
rec = record_episode(task, champion.policy, champion.seed, sm.params.episode, champion.sim, label)
write_animation(rec, sm.output.gif, max_frames=sm.params.max_frames)
write_frames(rec, sm.output.frames)
summary = {**choice, "run_dir": str(run_dir), "episode": sm.params.episode,
           "hold_seconds": rec.hold_cycles / 10, "end_reason": rec.end_reason,
           "decisions": len(rec.decision_cycle), "passes": int((rec.decision_action > 0).sum())}
with atomic_path(sm.output.json) as tmp:
    tmp.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
study_config = {k: sm.config.get(k) for k in ("study", "ne", "sim")}
inputs = [sm.input.runs_parquet, str(run_dir / "champion.json"), str(run_dir / "generations.parquet")]
record_outputs(list(sm.output), sm.rule, {"method": method, "task": task, **choice}, study_config, inputs,
               start, time.time(), code=sm.params.provenance["kat_source"])
Path(sm.log[0]).write_text(json.dumps(summary, sort_keys=True) + "\n")
