"""Snakemake adapter: gather every run into results/aggregate (logic in kat.study.aggregate), reading exactly
the declared inputs (every artifact it reads), which its provenance records."""

from kat.serve.client import hand_off

# on a warm job server (`kat serve`, started by the Snakefile) this script runs in a fork of it, with the
# analysis libraries already imported, and this process exits here with the job's status
hand_off()

import time
from pathlib import Path

from kat.audit.provenance import record_outputs, stable_record
from kat.study.aggregate import aggregate_files

sm = snakemake  # noqa: F821
start = time.time()
study_config = {k: sm.config.get(k) for k in ("study", "ne", "td", "sim")}
inputs = list(sm.input)
meta = stable_record(sm.rule, {}, study_config, inputs, code=sm.params.kat_source)
paths = aggregate_files(inputs, Path(sm.output.runs_parquet).parent, meta, results=sm.params.results)
record_outputs(list(sm.output), sm.rule, {}, study_config, inputs, start, time.time(),
               code=sm.params.kat_source)
Path(sm.log[0]).write_text("".join(f"{p}\n" for p in paths.values()))
