"""Snakemake adapter: one thesis table and its side-by-side (logic in kat.analysis.catalogue)."""

from kat.serve.client import hand_off

# on a warm job server (`kat serve`, started by the Snakefile) this script runs in a fork of it, with the
# analysis libraries already imported, and this process exits here with the job's status
hand_off()

import time
from pathlib import Path

from kat.analysis.catalogue import write_table_files
from kat.analysis.data import StudyData
from kat.audit.provenance import record_outputs
from kat.sim.params import SimParams

sm = snakemake  # noqa: F821
start = time.time()
data = StudyData.load(Path(sm.input.runs_parquet).parent)
note = f"Produced with the {SimParams.from_dict(sm.config.get('sim')).label()}."
written = write_table_files(data, sm.params.table_id, Path(sm.output.csv).parent, note)
study_config = {k: sm.config.get(k) for k in ("study", "ne", "td", "sim")}
record_outputs(list(sm.output), sm.rule, {"table": sm.params.table_id}, study_config, list(sm.input), start,
               time.time(), code=sm.params.provenance["kat_source"])
Path(sm.log[0]).write_text("".join(f"{p}\n" for p in written))
