# Replays: for each NE method and task, one episode of the champion of the best variant (kat.replay.select)
# as a GIF and a still strip, shown in the report with the run it came from. Short by design (at most
# REPLAY_MAX_FRAMES frames, a few seconds per job), so they add little to the default study.

REPLAY_MAX_FRAMES = 100
REPLAY_EPISODE = 0  # episode index in the champion's run seed's stream


def replay_tasks():
    return [STUDY.source_task, *STUDY.target_tasks]


def replay_runs(wildcards):
    """Every run the selection may pick: its champion and its run record."""
    cells = [c for c in STUDY.ne_cells() if c["method"] == wildcards.method and c["task"] == wildcards.task]
    return [f"{RESULTS}/{NE_PATTERN.format(**c)}/{name}" for c in cells
            for name in ("champion.json", "generations.parquet")]


rule replay:
    input:
        runs_parquet=rules.aggregate.output.runs_parquet,
        runs=replay_runs,
    output:
        gif=report(f"{RESULTS}/replays/replay_{{method}}_{{task}}.gif", category="Replays",
                   caption="../report/replay.rst", labels={"method": "{method}", "task": "{task}"}),
        frames=f"{RESULTS}/replays/replay_{{method}}_{{task}}.png",
        json=f"{RESULTS}/replays/replay_{{method}}_{{task}}.json",
    log:
        f"{RESULTS}/logs/replays/replay_{{method}}_{{task}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/replays/replay_{{method}}_{{task}}.tsv"
    params:
        results=RESULTS,
        max_frames=REPLAY_MAX_FRAMES,
        episode=REPLAY_EPISODE,
        provenance=analysis_provenance("replay.py"),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    localrule: True
    script:
        "../scripts/replay.py"


def replay_outputs():
    return [f"{RESULTS}/replays/replay_{m}_{t}.{ext}" for m in STUDY.methods for t in replay_tasks()
            for ext in ("gif", "png", "json")]
