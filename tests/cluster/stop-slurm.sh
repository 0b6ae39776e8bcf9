#!/bin/bash
# Stop the daemons started by start-slurm.sh, by their PID files (slurmd, slurmctld, munged).
for f in /run/slurm/slurmd.pid /run/slurm/slurmctld.pid /run/munge/munged.pid; do
  [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null && echo "stopped $(basename "$f" .pid)"
done
exit 0
