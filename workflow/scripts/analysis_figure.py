"""Snakemake adapter: one figure as PNG and SVG (logic in kat.analysis.figures)."""

from kat.serve.client import hand_off

# on a warm job server (`kat serve`, started by the Snakefile) this script runs in a fork of it, with the
# analysis libraries already imported, and this process exits here with the job's status
hand_off()

import time
from pathlib import Path

from kat.analysis.data import StudyData
from kat.analysis.figures import write_figures
from kat.audit.provenance import record_outputs

sm = snakemake  # noqa: F821
start = time.time()
data = StudyData.load(Path(sm.input.runs_parquet).parent)
written = write_figures(data, Path(sm.output.png).parent, ids=[sm.params.figure_id])
study_config = {k: sm.config.get(k) for k in ("study", "ne", "td", "sim")}
record_outputs(list(sm.output), sm.rule, {"figure": sm.params.figure_id}, study_config, list(sm.input), start,
               time.time(), code=sm.params.provenance["kat_source"])
Path(sm.log[0]).write_text("".join(f"{p}\n" for p in written))
