# Coarse-to-fine SPH studies: coarse run to steady state -> initial conditions at each fine dp ->
# fine restart, beside the direct fine run from rest, then the accuracy-vs-cost analysis.
from snakemake.utils import min_version

min_version("9.17")  # the callable priority: of rule simulate


# the default study, unless the command line gives studies of its own (--configfile)
if "studies" not in config:

    configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/initial_conditions.smk"
include: "workflow/rules/analysis.smk"


rule all:
    default_target: True
    input:
        all_targets(),
