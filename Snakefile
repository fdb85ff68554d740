# kat: the keepaway transfer study as a Snakemake workflow.
# Validates the configuration, includes the rule files, and defines `all`.

from snakemake.utils import validate

from kat.config.validate import validate_config

configfile: "config/config.yaml"

# Every problem at once, each as "key: value — what is allowed", before any job; then the schema, which
# documents every key with the same rules (and fills in the defaults of the checkpoints section).
validate_config(config)
validate(config, "workflow/schemas/config.schema.yaml")

report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/baselines.smk"
include: "workflow/rules/ne.smk"
include: "workflow/rules/td.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/replays.smk"


# The job server (docs/guide.md, "The job server"; docs/reliability.md): on a local run, every script job
# (runs, baselines, aggregate, analysis, replays) hands its work to a warm `kat serve` that forks per job,
# instead of each paying an interpreter, kat's, pandas' and matplotlib's imports and numba's set-up. Under SLURM (the slurm executor, or Snakemake inside an
# allocation) and with KAT_JOB_SERVER=0 every job runs in-process; the outputs are the same bytes either way.
JOB_SERVER = {}


onstart:
    from kat.serve import launch
    from kat.sim.compile import ensure_compiled

    if not workflow.local_exec and getattr(workflow.executor_plugin, "name", None) == "slurm":
        from kat.study.cluster_checks import require_sound

        require_sound(workflow)  # before the first sbatch: partition, resource names, status command, runtimes

    from kat.study.free_space import require_room

    require_room(workflow, STUDY, RESULTS, config)  # a full disk said now, not by the jobs it would fail
    # the kernels, once per code version, here on the user's terminal: not silently in the job server's
    # log, nor in every SLURM job at once (the jobs load them from the shared cache; --no-hooks skips this
    # in the jobs themselves)
    ensure_compiled()
    if launch.wanted(workflow):
        JOB_SERVER["proc"] = launch.start(".snakemake/kat-serve.log")


onsuccess:
    from kat.serve import launch

    launch.stop(JOB_SERVER.pop("proc", None))


onerror:
    from kat.serve import launch

    launch.stop(JOB_SERVER.pop("proc", None))


rule all:
    input:
        baseline_outputs(),
        rules.aggregate.output,
        analysis_outputs(),
        replay_outputs(),
