"""A study's coordinates and where its files live: the methods, variants, algorithms and transfers of
its cells, the results root, each run's directory and artifacts, and the checkpoint of an unfinished
run. The workflow rules, the runs, the aggregation and ``kat verify`` all take these
names from here, so they cannot disagree."""

import re
from pathlib import Path

# the values of a cell's coordinates (kat.study); the wildcard constraints of the rules are these
METHODS = ("neat", "hyperneat")
VARIANTS = ("os", "ns", "ons", "gns", "ogn")
ALGORITHMS = ("sarsa", "q")
TRANSFERS = ("source", "bt", "nt")

RESULTS = "results"  # the workflow's results root, relative to its working directory
NE_PATTERN = "runs/ne/method~{method}/variant~{variant}/task~{task}/transfer~{transfer}/seed~{seed}"
TD_PATTERN = "runs/td/algorithm~{algorithm}/task~{task}/transfer~{transfer}/seed~{seed}"
# what a finished run leaves in its directory (kat.ne.run.write_run, kat.td.run.write_run)
NE_ARTIFACTS = (
    "generations.parquet",
    "population.parquet",
    "population.pkl",
    "champion.json",
    "timings.parquet",
)
TD_ARTIFACTS = ("log.parquet", "weights.npy", "run.json")
# present only while a run is unfinished: not an artifact, so Snakemake leaves it for the rerun
CHECKPOINT_FILE = "checkpoint.pkl"


def finished_ne_runs(results: str | Path, artifact: str = "generations.parquet",
                     variant: str = "*") -> list[tuple[dict[str, str], Path]]:
    """Every NE run under ``results`` that has written ``artifact``: its coordinates (the fields of
    NE_PATTERN, as strings) and the artifact's path, in path order; ``variant`` narrows the search."""
    pattern = re.compile(NE_PATTERN.replace("{", "(?P<").replace("}", ">[^/]+)") + "/" + re.escape(artifact)
                         + "$")
    found = []
    for path in sorted(Path(results).glob(f"runs/ne/method~*/variant~{variant}/*/*/*/{artifact}")):
        match = pattern.search(path.as_posix())
        if match is not None:
            found.append((match.groupdict(), path))
    return found
