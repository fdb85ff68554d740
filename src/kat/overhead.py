"""The fixed cost of one workflow job: a tiny NE cell run the way ``workflow/scripts/ne_run.py`` runs one
(imports, the validated study, one generation of 16 genomes x 5 trials, the artifacts and their
provenance sidecars), timed as a fresh process next to a bare ``python -c pass`` in the same run.

Used by ``python -m kat.bench overhead`` and by ``kat estimate`` (the per-job cost of every job)."""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# what ne_run.py does, without Snakemake's object: the same imports, study, run and sidecars
JOB_CODE = """
import json, sys, time
start = time.time()
from pathlib import Path
from kat.provenance import stable_record, write_sidecar
from kat.study import Study, run_ne_cell
config, cell, out = json.loads(sys.argv[1]), json.loads(sys.argv[2]), Path(sys.argv[3])
study = Study.from_config(config)
stable = stable_record("ne_run", cell, {"ne": study.ne.to_dict(), "sim": study.sim.to_dict()}, [])
paths = run_ne_cell(study, cell, out, None, progress=None, provenance=stable)
end = time.time()
for path in paths.values():
    write_sidecar(path, stable, start, end)
"""
IMPORT_CODE = "import kat.provenance, kat.study"


def tiny_config(method: str = "neat") -> dict:
    """A study of one tiny NE cell: one generation of 16 genomes x 5 trials in 3v2."""
    return {
        "study": {"source_task": "3v2", "target_tasks": ["4v3"], "seeds": 1, "ne_methods": [method],
                  "ne_variants": ["os"], "td_algorithms": ["sarsa"]},
        "ne": {"pop_size": 16, "trials": 5, "source_generations": 1, "target_generations": 1,
               "max_species": 4, "max_species_size": 8},
    }


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _wall(args: list[str], cwd: Path, cpu: list[float] | None = None) -> float:
    """Wall seconds of a fresh process; its CPU seconds are appended to ``cpu``."""
    start, start_cpu = time.perf_counter(), _children_cpu()
    subprocess.run(args, cwd=cwd, check=True, stdout=subprocess.DEVNULL)
    if cpu is not None:
        cpu.append(_children_cpu() - start_cpu)
    return time.perf_counter() - start


def _checkout() -> Path:
    """The git checkout kat runs from (as a workflow job's working directory), else the current one."""
    here = Path(__file__).resolve()
    for parent in here.parents:
        if (parent / ".git").exists():
            return parent
    return Path.cwd()


def measure(repeats: int = 3, method: str = "neat", python: str = sys.executable) -> dict:
    """Median wall times (s) of a bare interpreter, of importing what a job imports, and of the tiny job;
    ``overhead_s`` is the job minus the bare interpreter; ``job_cpu_s`` the job's CPU time (what it
    costs on an idle core: on a shared machine the wall time also holds the waiting)."""
    cwd = _checkout()
    cell = {"method": method, "variant": "os", "task": "3v2", "transfer": "source", "seed": "00"}
    bare, imports, job, cpu = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        job_args = [python, "-c", JOB_CODE, json.dumps(tiny_config(method)), json.dumps(cell), ""]
        for r in range(repeats + 1):  # the first round warms the file and numba caches, not timed
            out = Path(tmp) / f"run{r}"
            job_args[-1] = str(out)
            job_cpu: list[float] = []
            times = (_wall([python, "-c", "pass"], cwd), _wall([python, "-c", IMPORT_CODE], cwd),
                     _wall(job_args, cwd, job_cpu))
            if not (out / "generations.parquet.prov.json").exists():
                raise RuntimeError("the tiny job wrote no provenance sidecar")
            if r:
                bare.append(times[0])
                imports.append(times[1])
                job.append(times[2])
                cpu.append(job_cpu[0])
    b, i, j, c = (statistics.median(x) for x in (bare, imports, job, cpu))
    return {"bare_s": b, "imports_s": i, "job_s": j, "overhead_s": j - b, "import_overhead_s": i - b,
            "job_cpu_s": c}


def bench_overhead(repeats: int = 5, target_s: float = 0.4, out=sys.stdout) -> dict:
    """Print the fixed cost of one job for each NE method, against a bare interpreter."""
    print(f"fixed cost of one workflow job (tiny NE cell: 1 generation of 16 x 5 in 3v2, artifacts and "
          f"sidecars), median of {repeats} fresh processes", file=out)
    print(f"{'method':<10} {'python -c pass':>15} {'imports':>8} {'job':>7} {'job - bare':>11} "
          f"{'job CPU':>8} {'target':>7}", file=out)
    rows = {}
    for method in ("neat", "hyperneat"):
        m = measure(repeats, method)
        rows[method] = m
        print(f"{method:<10} {m['bare_s']:>14.3f}s {m['imports_s']:>7.3f}s {m['job_s']:>6.3f}s "
              f"{m['overhead_s']:>10.3f}s {m['job_cpu_s']:>7.3f}s "
              f"{'ok' if m['overhead_s'] <= target_s else '> ' + str(target_s):>7}",
              file=out, flush=True)
    return rows
