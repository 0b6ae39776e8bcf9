# SLURM via snakemake-executor-plugin-slurm (pip install snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/studies/<study>.yaml
executor: slurm
jobs: 50                          # jobs queued at once
latency-wait: 60                  # seconds to wait for outputs on a shared file system
rerun-incomplete: true
slurm-status-command: squeue      # sites without accounting (sacct) need squeue for status
default-resources:
  slurm_partition: "main"         # adapt to your site
  slurm_account: ""               # adapt to your site (empty: none)
  mem_mb: 4000
  runtime: 60                     # minutes
set-resources:
  analyse:
    mem_mb: 2000
    runtime: 10
  initial_conditions:
    mem_mb: 8000
    runtime: 30
