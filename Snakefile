# wearlib: the cascaded wheel-wear workflow (DESIGN.md sections 1-3; docs/workflow.md).
#   snakemake --cores 2                      the campaign of config/config.yaml
#   snakemake --cores 2 --configfile my.yaml another campaign (merged over config/config.yaml)
#   snakemake --report report.html           the browsable report of the last run
# Rules know nothing of physics: every script in workflow/scripts calls one wearlib function.

from snakemake.utils import min_version, validate

min_version("9.0")

configfile: "config/config.yaml"


# Unknown keys, wrong types and out-of-range values stop here, before any job (additionalProperties: false).
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/contact.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/wear.smk"
include: "workflow/rules/update.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        all_targets(),
    default_target: True
