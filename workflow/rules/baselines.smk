# Fixed keeper policies (always hold, random, hand-coded) in every task.


def baseline_outputs():
    return expand(f"{RESULTS}/baselines/task~{{task}}.parquet", task=task_names())


rule baselines:
    output:
        f"{RESULTS}/baselines/task~{{task}}.parquet",
    log:
        f"{RESULTS}/logs/baselines/task~{{task}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/baselines/task~{{task}}.tsv"
    params:
        sim=sim_params(),
        policies=config["baselines"]["policies"],
        episodes=config["baselines"]["episodes"],
        seed=config["baselines"]["seed"],
        kat_source=script_code("baselines.py"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/baselines.py"
