# TD cells: SARSA(lambda) and Q(lambda) source runs (3v2) and target runs with (bt) and without (nt)
# weight transfer. A bt run reads the source run of the same algorithm and seed.


def td_source_of(wildcards):
    if wildcards.transfer != "bt":
        return []
    cell = dict(wildcards, task=STUDY.source_task, transfer="source")
    return [f"{RESULTS}/{TD_PATTERN.format(**cell)}/{a}" for a in TD_ARTIFACTS]


rule td_run:
    input:
        source=td_source_of,
    output:
        **{a.replace(".", "_"): td_run(a) for a in TD_ARTIFACTS},
    log:
        f"{RESULTS}/logs/{TD_PATTERN}.log",
    benchmark:
        f"{RESULTS}/benchmarks/{TD_PATTERN}.tsv"
    params:
        spec=lambda wildcards: STUDY.td_spec(wildcards),
        checkpoint_every=STUDY.td_checkpoint_every,
        kat_source=script_code("td_run.py"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/td_run.py"
