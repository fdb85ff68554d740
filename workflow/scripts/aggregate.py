"""Snakemake adapter: gather every run into results/aggregate (logic in kat.aggregate), with provenance
whose inputs are every contributing run's artifacts."""

import time
from pathlib import Path

from kat.aggregate import aggregate
from kat.provenance import record_outputs, stable_record
from kat.study import Study

sm = snakemake  # noqa: F821
start = time.time()
study_config = {k: sm.config.get(k) for k in ("study", "ne", "td", "sim")}
inputs = list(sm.input)
meta = stable_record(sm.rule, {}, study_config, inputs)
paths = aggregate(Study.from_config(sm.config), sm.params.results, Path(sm.output.runs_parquet).parent, meta)
record_outputs(list(sm.output), sm.rule, {}, study_config, inputs, start, time.time())
Path(sm.log[0]).write_text("".join(f"{p}\n" for p in paths.values()))
