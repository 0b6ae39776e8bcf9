#!/bin/bash
# Install and start a single-node SLURM cluster (munge, slurmctld, slurmd from Debian's packages;
# no systemd, no cgroups, no accounting) on this machine (the recipe the README's SLURM section describes).
# Run as root on Debian 12. Idempotent: an already running cluster is left alone.
# Stop it with tests/cluster/stop-slurm.sh (by the daemons' PID files).
set -euo pipefail
if command -v sinfo >/dev/null && sinfo -h -n localhost -o %t 2>/dev/null | grep -qx idle; then
  echo "slurm: already up"; exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null

# munge: the package's postinst writes /etc/munge/munge.key; make one if it is missing
[ -s /etc/munge/munge.key ] || { mungekey --create 2>/dev/null || dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none; }
chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
install -d -o munge -g munge -m 755 /run/munge
install -d -o slurm -g slurm /var/spool/slurmctld /var/log/slurm /run/slurm
install -d /var/spool/slurmd

CPUS=$(nproc)
MEM=$(( $(free -m | awk '/^Mem:/{print $2}') * 85 / 100 ))   # must not exceed what slurmd -C reports
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=localcluster
SlurmctldHost=localhost
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurm/slurmctld.pid
SlurmdPidFile=/run/slurm/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=500
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=300
KillWait=5
SlurmdTimeout=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=${CPUS} RealMemory=${MEM} State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

su -s /bin/sh munge -c /usr/sbin/munged      # pid in /run/munge/munged.pid
munge -n | unmunge >/dev/null
/usr/sbin/slurmctld                          # pid in /run/slurm/slurmctld.pid
/usr/sbin/slurmd -N localhost                # pid in /run/slurm/slurmd.pid
for _ in $(seq 60); do
  sinfo -h -n localhost -o %t 2>/dev/null | grep -qx idle && break; sleep 1
done
sinfo
