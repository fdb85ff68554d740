"""Snakemake adapter: the claims report (logic in kat.analysis.claims)."""

from kat.serve.client import hand_off

# on a warm job server (`kat serve`, started by the Snakefile) this script runs in a fork of it, with the
# analysis libraries already imported, and this process exits here with the job's status
hand_off()

import time
from pathlib import Path

from kat.analysis.catalogue import write_claims
from kat.analysis.data import StudyData
from kat.audit.provenance import record_outputs
from kat.sim.params import SimParams

sm = snakemake  # noqa: F821
start = time.time()
data = StudyData.load(Path(sm.input.runs_parquet).parent)
prov = sm.params.provenance
context = (f"Computed from `{Path(sm.input.runs_parquet).parent}` ({sm.params.seeds} runs per cell), kat "
           f"commit {prov['commit']}{' (uncommitted changes)' if prov['dirty'] else ''}, config digest "
           f"{prov['config_digest']}; {SimParams.from_dict(sm.config.get('sim')).label()}.")
written = write_claims(data, sm.output.md, sm.output.csv, context)
study_config = {k: sm.config.get(k) for k in ("study", "ne", "td", "sim")}
record_outputs(list(sm.output), sm.rule, {}, study_config, list(sm.input), start, time.time(),
               code=sm.params.provenance["kat_source"])
Path(sm.log[0]).write_text("".join(f"{p}\n" for p in written))
