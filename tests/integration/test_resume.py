"""Checkpoints: a run stopped by SIGTERM and resumed equals the uninterrupted run, bit for bit;
T + T resumed equals 2T."""

import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from ..conftest import SCENES

ARGS = ["--dp", "0.04", "--threads", "2", "--quiet", "--set", "time.output_interval=0.01"]


def sphcore(*args, **kw):
    return subprocess.run([sys.executable, "-m", "sphcore", *args], capture_output=True, text=True, **kw)


def same(a, b):
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        assert x.sizes == y.sizes
        np.testing.assert_array_equal(x.time.values, y.time.values)
        assert set(x.data_vars) == set(y.data_vars)
        for v in x.data_vars:  # every state array and monitor, bit for bit
            assert np.array_equal(x[v].values, y[v].values, equal_nan=True), v


def test_sigterm_then_resume_equals_uninterrupted(tmp_path):
    scene = str(SCENES / "dambreak_2d.yaml")
    tmax = ["--set", "time.tmax=0.15"]
    ref = tmp_path / "ref"
    assert sphcore("run", scene, "--out", str(ref), *ARGS, *tmax).returncode == 0
    cut = tmp_path / "cut"
    proc = subprocess.Popen(
        [sys.executable, "-m", "sphcore", "run", scene, "--out", str(cut), *ARGS, *tmax],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 120
    while not (cut / "vtk" / "particles_0004.vtp").exists():  # midway: 4 of 15 outputs written
        assert proc.poll() is None and time.time() < deadline, "run ended before it could be stopped"
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err and (cut / "checkpoint.h5").is_file()
    assert not (cut / "state.nc").exists() and (cut / "state.nc.part").exists()
    r = sphcore("run", "--resume", str(cut), "--threads", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    same(ref / "state.nc", cut / "state.nc")
    same(ref / "monitors.nc", cut / "monitors.nc")


def test_t_plus_t_resumed_equals_2t(tmp_path):
    scene = str(SCENES / "dambreak_2d.yaml")
    two = tmp_path / "two"
    assert sphcore("run", scene, "--out", str(two), *ARGS, "--set", "time.tmax=0.1").returncode == 0
    one = tmp_path / "one"
    assert sphcore("run", scene, "--out", str(one), *ARGS, "--set", "time.tmax=0.05").returncode == 0
    r = sphcore("run", "--resume", str(one), "--threads", "2", "--quiet", "--set", "time.tmax=0.1")
    assert r.returncode == 0, r.stderr
    same(two / "state.nc", one / "state.nc")
    with xr.open_dataset(two / "state.nc") as a, xr.open_dataset(one / "state.nc") as b:
        for k in ("particle_steps", "pair_interactions", "steps"):  # the work counted, through the checkpoint
            assert a.attrs[k] == b.attrs[k] > 0, k
        # numba's compiling after the first step, left out of a study's stepping time, is carried
        # through the checkpoint (zero when everything was cached, never negative or beyond the wall)
        for d in (a, b):
            assert 0.0 <= d.attrs["compile_after_start_s"] < d.attrs["wall_time_s"] - d.attrs["startup_s"]


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_resume_with_advanced_shifting_and_ale(tmp_path):
    # the advanced shift lives in the state between predictor and corrector (aux "shift"), the
    # ALE terms read it: T + T resumed equals 2T with both on
    scene = str(SCENES / "dambreak_2d.yaml")
    shift = ["--set", "physics.shifting.model=advanced", "--set", "physics.shifting.ale=true"]
    two = tmp_path / "two"
    r = sphcore("run", scene, "--out", str(two), *ARGS, *shift, "--set", "time.tmax=0.1")
    assert r.returncode == 0, r.stderr
    one = tmp_path / "one"
    assert sphcore("run", scene, "--out", str(one), *ARGS, *shift, "--set", "time.tmax=0.05").returncode == 0
    r = sphcore("run", "--resume", str(one), "--threads", "2", "--quiet", "--set", "time.tmax=0.1")
    assert r.returncode == 0, r.stderr
    same(two / "state.nc", one / "state.nc")
    same(two / "monitors.nc", one / "monitors.nc")


def test_resume_with_mdbc_and_moving_walls(tmp_path):
    # the sloshing tank: mDBC slip 2 + no-penetration, the tank in motion; its normals, reference
    # positions and wall accelerations travel in the checkpoint
    scene = str(SCENES / "sloshing_2d.yaml")
    args = [
        "--dp",
        "0.05",
        "--threads",
        "2",
        "--quiet",
        "--set",
        "time.output_interval=0.02",
        "--set",
        "boundary.default.no_penetration=true",
    ]
    two = tmp_path / "two"
    r = sphcore("run", scene, "--out", str(two), *args, "--set", "time.tmax=0.2")
    assert r.returncode == 0, r.stderr
    one = tmp_path / "one"
    assert sphcore("run", scene, "--out", str(one), *args, "--set", "time.tmax=0.1").returncode == 0
    r = sphcore("run", "--resume", str(one), "--threads", "2", "--quiet", "--set", "time.tmax=0.2")
    assert r.returncode == 0, r.stderr
    same(two / "state.nc", one / "state.nc")
    same(two / "monitors.nc", one / "monitors.nc")


def test_restart_from_a_snapshot_continues_the_clock_of_a_forced_tank(tmp_path):
    # the resonant sloshing tank (moving walls, x = 0.005 sin(2 pi f1 t)) stopped at t0 = 2 s and
    # restarted from its own state.nc at the same dp: its clock, and so the tank's phase, go on
    # from t0, and over the next period it follows the uninterrupted run (resumed from the
    # checkpoint, bit for bit the run that never stopped) within 2% in energy and elevation
    from sphcore.config.scene import load_scene
    from sphcore.run.loop import Run

    t0, T1 = 2.0, 1 / 0.8462
    sets = ["output.vtk=false", "time.output_interval=0.05", "fluid.coefsound=10"]
    Run(load_scene(SCENES / "sloshing_2d.yaml", [*sets, f"time.tmax={t0}"], dp=0.05), tmp_path / "a").run()
    scene = load_scene(SCENES / "sloshing_2d.yaml", [*sets, f"time.duration={T1}"], dp=0.05)
    restart = Run.from_initial(scene, tmp_path / "a" / "state.nc", tmp_path / "b")
    with xr.open_dataset(tmp_path / "a" / "state.nc") as a:
        t_src = float(a.time.values[-1])  # the step that passed t0
    assert restart.stepper.t == t_src and t_src >= t0
    restart.run()
    Run.resume(tmp_path / "a", [f"time.tmax={t_src + T1}"]).run()
    u, r = (xr.open_dataset(tmp_path / k / "monitors.nc") for k in ("a", "b"))
    assert float(r.time.values[0]) == t_src and float(r.time.values[-1]) >= t_src + T1
    after = u.time.values > t_src
    tu = u.time.values[after]
    for q in ("kinetic_energy", "eta_left", "eta_right"):
        a = u[q].values[after]
        b = np.interp(tu, r.time.values, r[q].values)
        scale = np.abs(a).max() if q == "kinetic_energy" else np.ptp(a)
        err = np.abs(b - a).max() / scale
        print(f"restart at t0 = {t0} s: {q} within {err:.4f} of the uninterrupted run over the next period")
        assert err < 0.02, q
