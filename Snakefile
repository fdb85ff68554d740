# kat: the keepaway transfer study as a Snakemake workflow.
# Validates the configuration, includes the rule files, and defines `all`.

from snakemake.utils import validate

configfile: "config/config.yaml"

validate(config, "workflow/schemas/config.schema.yaml")

report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/baselines.smk"
include: "workflow/rules/ne.smk"
include: "workflow/rules/td.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/analysis.smk"


rule all:
    input:
        baseline_outputs(),
        rules.aggregate.output,
        analysis_outputs(),
