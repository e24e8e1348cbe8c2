# wearlib: the cascaded wheel-wear workflow (DESIGN.md sections 1-3; docs/workflow.md).
#   snakemake --cores 2                      the campaign of config/config.yaml
#   snakemake --cores 2 --configfile my.yaml another campaign (merged over config/config.yaml)
#   snakemake --report report.html           the browsable report of the last run
# Rules know nothing of physics: every script in workflow/scripts calls one wearlib function.

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("9.0")

configfile: "config/config.yaml"


# Unknown keys, wrong types and out-of-range values stop here, before any job (additionalProperties: false).
# The first line of the error names the key: "invalid configuration at 'update.max_depth_per_step_mm': ...".
try:
    validate(config, "workflow/schemas/config.schema.yaml")
except WorkflowError as err:
    import jsonschema

    cause = err.__context__  # validate() raises from inside its except ValidationError
    if not isinstance(cause, jsonschema.ValidationError):
        raise
    path = [str(p) for p in cause.absolute_path]
    if cause.validator == "additionalProperties":
        known = sorted(cause.schema.get("properties", {}))
        unknown = sorted(set(cause.instance) - set(known))
        keys = ", ".join(".".join(path + [k]) for k in unknown)
        message = f"unknown configuration key {keys}; expected one of {known}"
    else:
        message = f"invalid configuration at '{'.'.join(path) or '<top level>'}': {cause.message}"
    raise WorkflowError(f"{message}\n\n{cause}") from None


include: "workflow/rules/common.smk"
include: "workflow/rules/contact.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/wear.smk"
include: "workflow/rules/update.smk"
include: "workflow/rules/report.smk"


localrules:
    all,


rule all:
    input:
        all_targets(),
    default_target: True
