"""The workflow on a live SLURM cluster through snakemake-executor-plugin-slurm and our profile
(profiles/slurm): every job goes through sbatch, the outputs equal a local run's, a
failing job is reported as failed and the study resumes after the fix.

Needs a reachable cluster with an idle node (tests/cluster/start-slurm.sh makes one on a Debian
machine, as root); skipped otherwise. `.ci/run` starts one."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[2]
STUDY = Path(__file__).with_name("tiny_study.yaml")
RUNS = ("coarse", "ic", "restart", "direct")


def _cluster_reason():
    if shutil.which("sbatch") is None or shutil.which("sinfo") is None:
        return "no SLURM client on PATH (start one with tests/cluster/start-slurm.sh)"
    r = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True)
    if r.returncode != 0 or not re.search(r"\bidle|mix\b", r.stdout):
        return f"no idle SLURM node reachable (sinfo: {r.stdout.strip() or r.stderr.strip()})"
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        return "snakemake-executor-plugin-slurm is not installed (pip install -e '.[cluster]')"
    return None


REASON = _cluster_reason()
pytestmark = [pytest.mark.slurm, pytest.mark.skipif(REASON is not None, reason=REASON or "")]
# the CI cluster: partition debug, no accounting, fast polling (the profile keeps the rest)
SITE = [
    "--default-resources",
    "slurm_partition=debug",
    "mem_mb=1000",
    "runtime=10",
    "--slurm-no-account",
    "--slurm-init-seconds-before-status-checks",
    "2",
    "--seconds-between-status-checks",
    "2",
]


def snakemake(workdir, *args):
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir), "--configfile", str(STUDY), *args],
        capture_output=True,
        text=True,
        timeout=1200,
    )


def on_slurm(workdir, *args):
    return snakemake(workdir, "--workflow-profile", str(ROOT / "profiles" / "slurm"), *SITE, *args)


def run_dir(workdir, stage):
    dp = "dp5em05" if stage == "coarse" else "dp2p5em05"
    return workdir / "results" / "tiny" / "poiseuille_2d" / dp / "base" / stage


def submitted(stderr):
    """(SLURM job id, stage) of each job a snakemake run submitted, the stage read from its log's
    folder (rule_simulate/tiny_poiseuille_2d_dp5em05_base_coarse/31.log)."""
    return re.findall(r"submitted with SLURM jobid (\d+) \(log: \S+_base_(\w+)/\d+\.log\)", stderr)


def test_a_study_through_slurm_reports_a_failed_job_resumes_and_equals_local(tmp_path):
    """One study on the cluster with its direct run made to fail (a file stands where its
    directory must go): the failure is reported, the other branch goes on, and after the fix only
    the missing job runs again; every run went through sbatch and equals the local run's, bit
    for bit. (One test: a second cluster study of its own cost about a minute of the suite.)"""
    local, cluster = tmp_path / "local", tmp_path / "cluster"
    r = snakemake(local, "--cores", "2")
    assert r.returncode == 0, r.stderr[-3000:]
    blocker = run_dir(cluster, "direct")
    blocker.parent.mkdir(parents=True)
    blocker.write_text("a file where the direct run's directory must go\n")  # the job cannot write
    r = on_slurm(cluster, "--keep-going")
    assert r.returncode != 0
    assert re.search(r"Error in rule simulate", r.stderr), r.stderr[-3000:]
    assert (run_dir(cluster, "restart") / "state.nc").is_file()  # the other branch went on
    assert not (cluster / "results" / "tiny" / "cost.tsv").exists()
    first = submitted(r.stderr)
    assert {stage for _, stage in first} == set(RUNS), first  # the failing direct run too (and its retry)
    blocker.unlink()  # the fix
    r = on_slurm(cluster)
    assert r.returncode == 0, r.stderr[-3000:]
    # only the missing work ran again: the direct run through sbatch, then the (local) analysis
    again = submitted(r.stderr)
    assert [stage for _, stage in again] == ["direct"], r.stderr[-3000:]
    assert re.search(r"Finished jobid: \d+ \(Rule: analyse\)", r.stderr), r.stderr[-3000:]
    # every run went through sbatch: one SLURM job id per submission, each with its log; the
    # analysis is a local rule (seconds of work on the submitting host)
    ids = [i for i, _ in first + again]
    assert len(set(ids)) == len(ids), ids
    logs = list((cluster / ".snakemake" / "slurm_logs").rglob("*.log"))
    assert {p.stem for p in logs} >= set(ids)
    for stage in RUNS:
        with xr.open_dataset(run_dir(local, stage) / "state.nc") as a, xr.open_dataset(run_dir(cluster, stage) / "state.nc") as b:
            for v in ("pos", "vel", "rho", "p"):
                assert np.array_equal(a[v].values, b[v].values), (stage, v)
    assert (cluster / "results" / "tiny" / "cost.tsv").is_file()
