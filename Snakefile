# kat: the keepaway transfer study as a Snakemake workflow.
# Validates the configuration, includes the rule files, and defines `all`.

from snakemake.utils import validate

from kat.validation import validate_config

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


rule all:
    input:
        baseline_outputs(),
        rules.aggregate.output,
        analysis_outputs(),
        replay_outputs(),
