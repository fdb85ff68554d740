"""Snakemake adapter: one TD cell (logic in kat.study.run_td_cell), then its provenance sidecars."""

import sys
import time
from pathlib import Path

from kat.provenance import stable_record, write_sidecar
from kat.study import Study, run_td_cell

sm = snakemake  # noqa: F821
cell = {k: sm.wildcards[k] for k in ("algorithm", "task", "transfer", "seed")}
source = Path(sm.input.source[0]).parent if sm.input.source else None
start = time.time()
# an interrupted run resumes from its checkpoint (not an output: Snakemake leaves it in place)
every = int((sm.config.get("checkpoints") or {}).get("td_every", 10))
# the stable part also goes into the run's Parquet metadata; the sidecars add hashes, times, host
stable = stable_record(sm.rule, cell, dict(sm.params.study), list(sm.input))
with open(sm.log[0], "w") as log:
    sys.stderr = log
    run_td_cell(Study.from_config(sm.config), cell, Path(sm.output.log_parquet).parent, source, progress=log,
                provenance=stable, checkpoint_every=every)
end = time.time()
for output in sm.output:
    write_sidecar(output, stable, start, end)
