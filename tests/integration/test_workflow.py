"""The Snakemake workflow: lint, dry runs of every shipped config, a tiny study end to end
(outputs, report, cost table), no-op second run, reruns limited to what a change touches, and
config errors before any job."""

import csv
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

from sphcore.study.layout import STUDY_OUTPUTS

from ..conftest import ROOT

SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]

TINY = {
    "threads": 2,
    "vtk": False,
    "studies": {
        "tiny": {
            "scene": "config/scenes/poiseuille_2d.yaml",
            "coarse": {"dp": 5e-5, "tmax": 1.5},
            "fine": {"dp": [2.5e-5], "restart_tmax": 0.2, "direct_tmax": 1.5},
            "ladder": [3.33333e-5, 2.5e-5],  # L/30, then L/40
            "steady": {"quantities": ["u_centre_x"], "window": 0.2, "rtol": 0.002},
            "reference": {"kind": "steady_value", "quantity": "u_centre_x", "value": 1.25e-5},
        }
    },
}


def smk(workdir, *args, config=None, env=None):
    cmd = [*SNAKEMAKE, "--directory", str(workdir)]
    if config is not None:
        cmd += ["--configfile", str(config)]
    return subprocess.run(cmd + list(args), capture_output=True, text=True, env=env)


def write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


def test_lint_only_the_accepted_warning():
    r = subprocess.run([*SNAKEMAKE, "--lint", "--directory", str(ROOT)], capture_output=True, text=True)
    lints = [ln.strip() for ln in (r.stdout + r.stderr).splitlines() if ln.strip().startswith("* ")]
    # accepted (README): no conda/container per rule, the workflow runs in the pip-installed env
    assert lints and all("conda environment or container" in ln for ln in lints), lints


@pytest.mark.parametrize("config", [None] + sorted(p.name for p in (ROOT / "config" / "studies").glob("*.yaml")))
def test_dry_run_of_shipped_configs(tmp_path, config):
    cfg = None if config is None else ROOT / "config" / "studies" / config
    if cfg is None:  # the default config is read relative to the working directory
        (tmp_path / "config").mkdir()
        (tmp_path / "config" / "config.yaml").write_text((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))
    r = smk(tmp_path, "-n", config=cfg)
    assert r.returncode == 0, r.stdout + r.stderr
    assert job_counts(r.stdout) == expected_jobs(yaml.safe_load((cfg or ROOT / "config" / "config.yaml").read_text(encoding="utf-8")))


def job_counts(stdout):
    """{rule: count} from the first 'Job stats' table of a dry run."""
    lines = stdout[stdout.index("Job stats:") :].splitlines()[3:]
    rows = [ln.split() for ln in lines[: lines.index("")]] if "" in lines else [ln.split() for ln in lines]
    return {name: int(n) for name, n in rows}


def expected_jobs(cfg):
    """The jobs a study config asks for: per variant one coarse run, and per fine dp a direct run,
    plus (with the chain) initial conditions and a restart, and per level of a ladder its initial
    conditions and its run (the runs are all `simulate` jobs); one time_steps per study with a
    `timing` block, one analyse per study, one all."""
    jobs = {"analyse": 0, "all": 1}
    for s in cfg["studies"].values():
        nv, nf, nl = max(1, len(s.get("variants", []))), len(s["fine"]["dp"]), len(s.get("ladder", []))
        chain = s.get("chain", True)
        runs = nv * (chain or nl > 0) + nv * nf + nv * nf * chain + nv * nl  # coarse, direct, restart, ladder
        ics, timing = nv * nf * chain + nv * nl, int("timing" in s)
        for rule, n in (("simulate", runs), ("initial_conditions", ics), ("time_steps", timing), ("analyse", 1)):
            if n:
                jobs[rule] = jobs.get(rule, 0) + n
    jobs["total"] = sum(jobs.values())
    return jobs


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
    work = tmp_path_factory.mktemp("study")
    cfg = write(work / "tiny.yaml", TINY)
    r = smk(work, "--cores", "2", config=cfg)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return work, cfg


def test_tiny_study_end_to_end(tiny_study):
    work, cfg = tiny_study
    res = work / "results" / "tiny"
    for f in STUDY_OUTPUTS.values():
        assert (res / f).is_file(), f
    run = res / "poiseuille_2d"
    steps = [("coarse", "dp5em05"), ("ic", "dp2p5em05"), ("restart", "dp2p5em05"), ("direct", "dp2p5em05")]
    steps += [("ladder_ic", "dp3p33333em05"), ("ladder", "dp3p33333em05"), ("ladder_ic", "dp2p5em05"), ("ladder", "dp2p5em05")]
    for stage, dp in steps:
        assert (run / dp / "base" / stage / "state.nc").is_file(), stage
    rows = list(csv.DictReader((res / "cost.tsv").open(), delimiter="\t"))
    assert sorted(r["stage"] for r in rows) == sorted(s for s, _ in steps)  # one row per step
    assert all(float(r["cost_s"]) > 0 for r in rows)
    coarse = next(r for r in rows if r["stage"] == "coarse")
    assert coarse["steady"] == "1" and 0 < float(coarse["time_to_steady_s"]) < 1.5
    saving, ladder = csv.DictReader((res / "chain_saving.tsv").open(), delimiter="\t")
    print("tiny study:", dict(saving), dict(ladder))
    assert (saving["route"], saving["levels"], ladder["route"], ladder["levels"]) == ("chain", "1", "ladder", "2")
    # the ladder's cost is the coarse run and both levels' initial conditions and runs
    cost = {(r["stage"], r["dp"]): float(r["cost_s"]) for r in rows}
    levels = sum(v for (stage, _), v in cost.items() if stage.startswith("ladder"))
    assert float(ladder["chain_s"]) == pytest.approx(cost[("coarse", "5e-05")] + levels, rel=1e-9)
    # the work the routes computed: the runs' pair interactions (the initial conditions compute none)
    pairs = {(r["stage"], r["dp"]): float(r["pair_interactions"]) for r in rows if r["stage"] not in ("ic", "ladder_ic")}
    assert all(v > 0 for v in pairs.values())
    coarse_pairs, direct_pairs = pairs[("coarse", "5e-05")], pairs[("direct", "2.5e-05")]
    assert float(saving["chain_over_direct_work"]) == pytest.approx((coarse_pairs + pairs[("restart", "2.5e-05")]) / direct_pairs, rel=1e-9)
    ladder_pairs = sum(v for (stage, _), v in pairs.items() if stage == "ladder")
    assert float(ladder["chain_over_direct_work"]) == pytest.approx((coarse_pairs + ladder_pairs) / direct_pairs, rel=1e-9)
    # the direct run is within its 1% tolerance by the time it is steady; a 0.2 s restart may end
    # outside it (then it has no cost to it: NaN), else it got there within its own cost
    assert 0 < float(saving["direct_s_to_tolerance"]) <= float(saving["direct_s"])
    for route in (saving, ladder):
        at_tol = float(route["chain_s_to_tolerance"])
        assert math.isnan(at_tol) or float(route["chain_s"]) - float(route["restart_s"]) < at_tol <= float(route["chain_s"])
    # a 0.2 s restart has not fully relaxed from the coarse (L/20) to the fine (L/40) steady state,
    # but it moved from the coarse value towards the direct fine run's
    direct = next(r for r in rows if r["stage"] == "direct")
    coarse_diff = float(coarse["steady_quantity"]) / float(direct["steady_quantity"]) - 1
    assert abs(float(saving["relative_difference"])) < 0.75 * abs(coarse_diff)
    assert not list(work.rglob("*.part"))
    # the same tables outside Snakemake; a missing benchmark is an error, not a zero cost
    cli = [sys.executable, "-m", "sphcore", "analyse", str(work), "--config", str(cfg), "--study", "tiny"]
    r = subprocess.run(cli, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    again = list(csv.DictReader((res / "cost.tsv").open(), delimiter="\t"))
    assert [(a["stage"], a["cost_s"]) for a in again] == [(a["stage"], a["cost_s"]) for a in rows]
    bench = work / "benchmarks" / "ic" / "tiny" / "poiseuille_2d" / "dp2p5em05" / "base.tsv"
    bench.rename(bench.with_suffix(".away"))
    try:
        r = subprocess.run(cli, capture_output=True, text=True)
    finally:
        bench.with_suffix(".away").rename(bench)
    assert r.returncode == 2 and "no benchmark of this step" in r.stderr and str(bench) in r.stderr, r.stderr
    r = smk(work, "--report", str(work / "report.html"), config=cfg)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (work / "report.html").stat().st_size > 10000


def tiny_convergence(work):
    """config/studies/convergence_walls.yaml cut to its two coarsest dp, DBC and mDBC slip 2, and
    (still water) 1 s and (sloshing) 2.5 s, beside options_cost.yaml at dp 0.06 and 0.04 with the baseline and Verlet:
    seconds per run."""
    studies = ROOT / "config" / "studies"
    cfg = yaml.safe_load((studies / "convergence_walls.yaml").read_text(encoding="utf-8"))
    for s in cfg["studies"].values():
        s["fine"]["dp"] = s["fine"]["dp"][:2]
        s["variants"] = [v for v in s["variants"] if v["name"] in ("dbc", "mdbc_slip2")]
    still = cfg["studies"]["walls_hydrostatic"]
    still["fine"]["direct_tmax"] = 1.0
    still["reference"]["times"] = [0.5, 1.0]
    cfg["studies"]["walls_sloshing"]["fine"]["direct_tmax"] = 2.5  # two upward crossings
    options = yaml.safe_load((studies / "options_cost.yaml").read_text(encoding="utf-8"))["studies"]["options_cost"]
    options["fine"]["dp"] = [0.06, 0.04]
    options["variants"] = options["variants"][:2]
    options["timing"] = {"steps": 20, "rounds": 3}
    cfg["studies"]["options_cost"] = options
    for s in cfg["studies"].values():
        s["scene"] = str(ROOT / s["scene"])
    return write(work / "tiny_convergence.yaml", cfg)


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
def test_tiny_convergence_study_end_to_end(tmp_path):
    cfg = tiny_convergence(tmp_path)
    r = smk(tmp_path, "--cores", "2", config=cfg)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "alternated in one process [2 cores held]" in r.stdout + r.stderr  # nothing runs beside the timing
    extra = {
        "walls_poiseuille": [],
        "walls_hydrostatic": ["p_wall_error_0.5s", "gap_dp_0.5s", "p_wall_error_1s", "gap_dp_1s"],
        "walls_dambreak": ["front_error_H", "p1_mean_error", "p1_mean_error_decourcy", "impact_T_error"],
        "walls_sloshing": ["period_s", "period_error"],
    }
    for study, columns in extra.items():
        res = tmp_path / "results" / study
        rows = list(csv.DictReader((res / "cost.tsv").open(), delimiter="\t"))
        assert sorted((r["variant"], r["stage"]) for r in rows) == [(v, "direct") for v in ("dbc", "dbc", "mdbc_slip2", "mdbc_slip2")]
        for r in rows:
            values = [float(r[k]) for k in ["error", *columns]]
            print(study, r["variant"], r["dp"], dict(zip(["error", *columns], np.round(values, 4))))
            assert all(np.isfinite(values)), (study, r)
        fits = list(csv.DictReader((res / "convergence.tsv").open(), delimiter="\t"))
        assert [f["variant"] for f in fits] == ["dbc", "mdbc_slip2"]
        for f in fits:
            print(study, f)
            # a tiny run's time is noise (other jobs, late compilation): finite is all it shows
            assert np.isfinite(float(f["order"])) and np.isfinite(float(f["cost_exponent"]))
        for png in ("accuracy_vs_cost.png", "accuracy_vs_particles.png"):
            assert (res / png).stat().st_size > 10000
    options = list(csv.DictReader((tmp_path / "results" / "options_cost" / "options.tsv").open(), delimiter="\t"))
    assert [(o["dp"], o["variant"]) for o in options] == [(dp, v) for dp in ("0.06", "0.04") for v in ("baseline", "verlet")]
    for o in options:
        print("options", o)
        keys = ("cost_over_baseline", "stepping_over_baseline", "error_over_baseline", "step_over_baseline", "timed_stepping_over_baseline")
        ratios = [float(o[k]) for k in keys]
        assert ratios == [1.0] * 5 if o["variant"] == "baseline" else all(np.isfinite(ratios) & (np.array(ratios) > 0))
    # the timed stepping ratio is the timed step ratio times the runs' step counts (no timed gate
    # here: the machine is shared; bench/ and the README's table hold the figures); Verlet takes
    # the symplectic scheme's CFL step, so the same number of steps
    for o in options[1::2]:
        assert float(o["steps_over_baseline"]) == pytest.approx(1.0, abs=0.02)
        product = float(o["steps_over_baseline"]) * float(o["step_over_baseline"])
        assert float(o["timed_stepping_over_baseline"]) == pytest.approx(product, rel=1e-9)
    timing = list(csv.DictReader((tmp_path / "results" / "options_cost" / "step_timing.tsv").open(), delimiter="\t"))
    expected = [(dp, v, "3") for dp in ("0.06", "0.04") for v in ("baseline", "verlet")]
    assert [(t["dp"], t["variant"], t["rounds"]) for t in timing] == expected
    # outside Snakemake the same table comes back from the timing; without it, a clear error
    cli = [sys.executable, "-m", "sphcore", "analyse", str(tmp_path), "--config", str(cfg), "--study", "options_cost"]
    r = subprocess.run(cli, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    again = list(csv.DictReader((tmp_path / "results" / "options_cost" / "options.tsv").open(), delimiter="\t"))
    assert [a["timed_stepping_over_baseline"] for a in again] == [o["timed_stepping_over_baseline"] for o in options]
    step_timing = tmp_path / "results" / "options_cost" / "step_timing.tsv"
    step_timing.rename(step_timing.with_suffix(".away"))
    r = subprocess.run(cli, capture_output=True, text=True)
    assert r.returncode == 2 and "no step timing" in r.stderr and str(step_timing) in r.stderr, r.stderr
    # the start-up profile converges from L/10 to L/20 with either wall
    poiseuille = list(csv.DictReader((tmp_path / "results" / "walls_poiseuille" / "convergence.tsv").open(), delimiter="\t"))
    assert all(float(f["order"]) > 0 for f in poiseuille)


@pytest.mark.slow  # the tiny study twice (about 6 minutes)
def test_the_savings_from_work_and_stepping_do_not_depend_on_the_schedule(tmp_path):
    # the tiny study from an empty numba cache with a busy process beside it, then again with the
    # cache filled and the machine to itself: the pair interactions are the same to the last one,
    # so the saving from the work is the same; costed at the rates its timing job measured alone
    # (every dp in one process, alternated), the saving agrees within 5% (1.8% and 1.4% measured
    # for the chain and the ladder; the stepping time differed by 85% and 90%). The time stepping
    # leaves the compilation out but not the load: printed, not compared
    cache = tmp_path / "numba-cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    timed = yaml.safe_load(yaml.safe_dump(TINY))
    timed["studies"]["tiny"]["timing"] = {"steps": 20, "rounds": 7}
    savings = {}
    for name in ("cold_and_busy", "warm_and_alone"):
        work = tmp_path / name
        work.mkdir()
        cfg = write(work / "tiny.yaml", timed)
        hog = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if name == "cold_and_busy" else None
        try:
            r = smk(work, "--cores", "2", config=cfg, env=env)
        finally:
            if hog is not None:
                hog.kill()
        assert r.returncode == 0, r.stderr[-3000:]
        savings[name] = list(csv.DictReader((work / "results" / "tiny" / "chain_saving.tsv").open(), delimiter="\t"))
    for a, b in zip(savings["cold_and_busy"], savings["warm_and_alone"]):
        print(
            f"tiny study {a['route']}: whole jobs {float(a['chain_over_direct']):.3f} cold and busy against "
            f"{float(b['chain_over_direct']):.3f} warm; time stepping {float(a['chain_over_direct_stepping']):.3f} against "
            f"{float(b['chain_over_direct_stepping']):.3f}; work {float(a['chain_over_direct_work']):.4f} against "
            f"{float(b['chain_over_direct_work']):.4f}; at the rates measured alone {float(a['chain_over_direct_timed']):.3f} "
            f"against {float(b['chain_over_direct_timed']):.3f}"
        )
        assert float(a["chain_over_direct_work"]) == float(b["chain_over_direct_work"])
        assert float(a["chain_over_direct_timed"]) == pytest.approx(float(b["chain_over_direct_timed"]), rel=0.05)


def test_a_gpu_study_asks_one_gpu_for_each_simulation_and_none_for_the_remaps(tmp_path):
    # device: gpu runs every simulation with --device gpu and gives it the `gpu` resource (on
    # SLURM, snakemake-executor-plugin-slurm's --gpus=1); the remaps stay on the CPU
    found = {}
    for device in ("gpu", "cpu"):
        r = smk(tmp_path, "-n", "--cores", "2", config=write(tmp_path / f"{device}.yaml", {**TINY, "device": device}))
        assert r.returncode == 0, r.stderr[-2000:]
        found[device] = re.findall(r"Job \d+: (\w+) run of tiny at \S+ \(base\) \[[^]]*?(, 1 GPU)?\]", r.stdout + r.stderr)
    assert len(found["gpu"]) == 5 and all(gpu for _, gpu in found["gpu"]), found  # coarse, restart, direct, 2 ladder levels
    assert len(found["cpu"]) == 5 and not any(gpu for _, gpu in found["cpu"]), found


def test_second_run_is_a_noop(tiny_study):
    work, cfg = tiny_study
    r = smk(work, "-n", config=cfg)
    assert r.returncode == 0 and "Nothing to be done" in (r.stdout + r.stderr)


def test_new_fine_dp_reruns_only_what_depends_on_it(tiny_study, tmp_path):
    work, _ = tiny_study
    data = yaml.safe_load(yaml.safe_dump(TINY))
    data["studies"]["tiny"]["fine"]["dp"] = [2.5e-5, 4e-5]
    r = smk(work, "-n", config=write(tmp_path / "changed.yaml", data))
    assert r.returncode == 0, r.stderr
    jobs = {}
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            jobs[parts[0]] = int(parts[1])
    # each simulation's message names its stage: "Job 4: restart run of tiny at dp4em05 (base) [...]"
    stages = re.findall(r"Job \d+: (\w+) run of tiny at (dp\w+)", r.stdout + r.stderr)
    assert sorted(stages) == [("direct", "dp4em05"), ("restart", "dp4em05")]  # the coarse run is reused
    assert jobs["simulate"] == 2 and jobs["initial_conditions"] == 1 and jobs["analyse"] == 1


BAD = {
    "unknown key": (lambda s: s.update(colour="red"), "colour"),
    "missing scene": (lambda s: s.update(scene="config/scenes/nope.yaml"), "no such scene file"),
    "empty dp list": (lambda s: s["fine"].update(dp=[]), "dp"),
    "fine coarser than coarse": (lambda s: s["fine"].update(dp=[1e-4]), "not finer than the coarse dp"),
    "ladder going coarser": (lambda s: s.update(ladder=[2e-5, 3e-5]), "ladder[1]: 3e-05 is not finer than the level before it"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_config_fails_before_any_job(tmp_path, case):
    fn, what = BAD[case]
    data = yaml.safe_load(yaml.safe_dump(TINY))
    fn(data["studies"]["tiny"])
    r = smk(tmp_path, "-n", config=write(tmp_path / "bad.yaml", data))
    assert r.returncode != 0 and what in (r.stdout + r.stderr), r.stdout + r.stderr
    assert not (tmp_path / "results").exists()


@pytest.mark.parametrize("case", sorted(BAD))
def test_analyse_makes_the_workflows_checks(tmp_path, case):
    # `sphcore analyse` reads the same configuration: the same faults, refused the same way
    fn, what = BAD[case]
    data = yaml.safe_load(yaml.safe_dump(TINY))
    fn(data["studies"]["tiny"])
    bad = write(tmp_path / "bad.yaml", data)
    r = subprocess.run(
        [sys.executable, "-m", "sphcore", "analyse", str(tmp_path), "--config", str(bad)], cwd=ROOT, capture_output=True, text=True
    )
    assert r.returncode == 2 and what in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "results").exists()


@pytest.mark.slow  # 66 s: moved out of the default suite to keep it under 15 minutes
def test_killed_run_resumes_with_rerun_incomplete(tmp_path):
    import os
    import signal
    import time

    cfg = write(tmp_path / "tiny.yaml", TINY)
    proc = subprocess.Popen(
        [*SNAKEMAKE, "--directory", str(tmp_path), "--configfile", str(cfg), "--cores", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    direct = tmp_path / "results/tiny/poiseuille_2d/dp2p5em05/base/direct"
    deadline = time.time() + 120
    while not (direct / "monitors.nc.part").exists():  # the direct fine run (~5 s) is under way
        assert proc.poll() is None and time.time() < deadline, "the study ended before it could be stopped"
        time.sleep(0.05)
    time.sleep(0.3)
    os.killpg(proc.pid, signal.SIGKILL)  # the machine went down: Snakemake and its job die at once
    proc.communicate(timeout=60)
    assert not (direct / "state.nc").exists()  # nothing that looks complete
    assert smk(tmp_path, "--unlock", config=cfg).returncode == 0
    r = smk(tmp_path, "--cores", "2", "--rerun-incomplete", config=cfg)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert (tmp_path / "results/tiny/cost.tsv").is_file()
    assert not list(tmp_path.rglob("*.part"))
    import xarray as xr

    with xr.open_dataset(direct / "state.nc") as ds:
        assert ds.attrs["complete"] == 1 and ds.attrs["steady"] == 1


@pytest.mark.slow  # 49 s: moved out of the default suite to keep it under 15 minutes
def test_slurm_profile_lints_and_sizes_jobs_by_dp(tmp_path):
    # the dam-break convergence study (four direct runs, dp 0.08 .. 0.025) dry-run with the
    # SLURM profile: each job prints what it will ask for; finer runs must ask for more
    profile = ["--workflow-profile", str(ROOT / "profiles" / "slurm")]
    study = ROOT / "config" / "studies" / "dambreak_convergence.yaml"
    r = subprocess.run(
        [*SNAKEMAKE, "--lint", "--directory", str(ROOT), *profile, "--configfile", str(study)], capture_output=True, text=True
    )
    lints = [ln.strip() for ln in (r.stdout + r.stderr).splitlines() if ln.strip().startswith("* ")]
    assert lints and all("conda environment or container" in ln for ln in lints), lints
    cfg = write(tmp_path / "study.yaml", {**yaml.safe_load(study.read_text(encoding="utf-8")), "resources": {"min_runtime": 1}})

    def asks(*extra):
        r = smk(tmp_path, "-n", *profile, *extra, config=cfg)
        assert r.returncode == 0, r.stderr[-2000:]
        return {
            float(dp.replace("p", ".")): (int(th), int(mb), int(mins))
            for dp, th, mb, mins in re.findall(
                r"direct run of \S+ at dp(\S+) \(base\) \[(\d+) threads, (\d+) MB, (\d+) min\]", r.stdout + r.stderr
            )
        }

    got = asks()
    assert sorted(got) == [0.025, 0.04, 0.05, 0.08], got
    mem = [got[dp][1] for dp in sorted(got, reverse=True)]
    mins = [got[dp][2] for dp in sorted(got, reverse=True)]
    print("dam break direct runs, dp 0.08 -> 0.025: mem_mb", mem, "runtime [min]", mins)
    assert mem == sorted(mem) and mem[-1] > mem[0]
    assert mins == sorted(mins) and mins[-1] > mins[0]
    # the runtime asked for follows the job's own threads (--set-threads), not the config's
    more, fewer = asks("--cores", "4")[0.025], asks("--cores", "4", "--set-threads", "simulate=1")[0.025]
    assert more[0] == 2 and fewer[0] == 1 and fewer[2] > more[2], (more, fewer)


@pytest.mark.slow  # 41-46 s: moved out of the default suite to keep it under 15 minutes
def test_jobs_compiling_at_once_share_the_numba_cache(tmp_path):
    # several jobs start at once with an empty, shared NUMBA_CACHE_DIR: numba writes every cache
    # file under a unique temporary name and renames it (numba.core.caching._open_for_write), so
    # concurrent compiles cannot corrupt it; a later job loads from it and gets the same answer
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    scene = str(ROOT / "config" / "scenes" / "dambreak_2d.yaml")
    cmd = [
        sys.executable,
        "-m",
        "sphcore",
        "run",
        scene,
        "--dp",
        "0.05",
        "--threads",
        "1",
        "--quiet",
        "--set",
        "time.tmax=0.01",
        "--set",
        "time.output_interval=0.005",
        "--set",
        "output.vtk=false",
    ]
    procs = [
        subprocess.Popen([*cmd, "--out", str(tmp_path / f"r{k}")], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for k in range(3)
    ]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err
    r = subprocess.run([*cmd, "--out", str(tmp_path / "later")], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    import xarray as xr

    with xr.open_dataset(tmp_path / "r0" / "state.nc") as a, xr.open_dataset(tmp_path / "later" / "state.nc") as b:
        assert (a.pos.values == b.pos.values).all()
