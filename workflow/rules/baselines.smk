# Fixed keeper policies (always hold, random, hand-coded) in every task.


def baseline_outputs():
    return expand("results/baselines/task~{task}.parquet", task=task_names())


rule baselines:
    output:
        "results/baselines/task~{task}.parquet",
    log:
        "results/logs/baselines/task~{task}.log",
    benchmark:
        "results/benchmarks/baselines/task~{task}.tsv"
    params:
        sim=sim_params(),
        policies=config["baselines"]["policies"],
        episodes=config["baselines"]["episodes"],
        seed=config["baselines"]["seed"],
        kat_source=KAT_SOURCE,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/baselines.py"
