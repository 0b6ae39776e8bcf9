# SLURM through snakemake-executor-plugin-slurm (pip install -e ".[cluster]"):
#   snakemake --workflow-profile profiles/slurm --configfile config/studies/<study>.yaml
# Adapt the two site lines (slurm_partition, slurm_account) to your cluster; README "Running on
# a SLURM cluster" explains every line.
executor: slurm                          # every job becomes an sbatch job
jobs: 50                                 # at most this many jobs queued or running at once
latency-wait: 60                         # seconds to wait for outputs on a shared file system
rerun-incomplete: true                   # outputs of a killed job are rebuilt, never trusted
retries: 1                               # a failed job (e.g. over its memory or time) runs once more; the
                                         # rules then ask for twice the memory and time (attempt 2)
slurm-status-command: squeue             # sites without accounting: sacct fails there and the run hangs
slurm-init-seconds-before-status-checks: 10   # first status query after submission [s]
seconds-between-status-checks: 10        # then every this many seconds
slurm-keep-successful-logs: true         # keep every job's SLURM log (.snakemake/slurm_logs/rule_*/), not only failed ones
default-resources:
  slurm_partition: "main"                # your site's partition
  slurm_account: ""                      # your account ("" for none; or slurm-no-account: true)
  mem_mb: 2000                           # jobs that do not estimate their own (analysis, report)
  runtime: 15                            # minutes, likewise
# simulate (coarse, direct, restart) and initial_conditions ask for what sphcore.study.estimate predicts from the
# scene at their dp (config `resources`); set-resources here would override them per rule, e.g.
# set-resources:
#   simulate:
#     slurm_partition: "long"
