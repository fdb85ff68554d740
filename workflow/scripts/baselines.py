"""Snakemake adapter: evaluate the baseline policies in one task (logic lives in kat.sim.baseline_runs)."""

from kat.sim.baseline_runs import run_baselines

run_baselines(
    task=snakemake.wildcards.task,  # noqa: F821
    policies=snakemake.params.policies,  # noqa: F821
    episodes=snakemake.params.episodes,  # noqa: F821
    seed=snakemake.params.seed,  # noqa: F821
    sim=snakemake.params.sim,  # noqa: F821
    out=snakemake.output[0],  # noqa: F821
    log=snakemake.log[0],  # noqa: F821
    threads=snakemake.threads,  # noqa: F821
)
