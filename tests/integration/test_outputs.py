"""Outputs: state.nc / monitors.nc as the README describes them, VTK for ParaView, `sphcore info`, no
overwrite without asking, conservation and determinism."""

import subprocess
import sys

import numpy as np
import pytest
import pyvista as pv
import xarray as xr

from sphcore.config.scene import load_scene
from sphcore.run.loop import Run

from ..conftest import SCENES

SHORT = ["time.tmax=0.02", "time.output_interval=0.005"]


@pytest.fixture(scope="module")
def db_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("db") / "run"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphcore",
            "run",
            str(SCENES / "dambreak_2d.yaml"),
            "--out",
            str(out),
            "--dp",
            "0.05",
            "--quiet",
            *sum((["--set", a] for a in SHORT), []),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    return out, r.stdout


def test_state_file(db_run):
    out, stdout = db_run
    assert "particle-steps/s" in stdout and "excluded: none" in stdout
    ds = xr.open_dataset(out / "state.nc")
    n = ds.sizes["particle"]
    assert ds.sizes["component"] == 2 and ds.sizes["time"] == 5
    assert ds.pos.dims == ("time", "particle", "component") and ds.rho.dims == ("time", "particle")
    assert ds.kind.dims == ("particle",) and ds.normal.dims == ("particle", "component")
    assert ds.pos.attrs["units"] == "m" and ds.p.attrs["units"] == "Pa" and ds.time.attrs["units"] == "s"
    np.testing.assert_allclose(ds.time.values, [0, 0.005, 0.01, 0.015, 0.02], atol=2e-4)
    for k in (
        "scene",
        "dp",
        "h",
        "c0",
        "B",
        "kernel",
        "boundary_modes",
        "sphcore_version",
        "wall_time_s",
        "steps",
        "timer_forces_s",
        "term_viscosity",
    ):
        assert k in ds.attrs, k
    assert ds.attrs["dp"] == 0.05 and ds.attrs["complete"] == 1
    assert sorted(ds.idp.values) == list(range(n))
    # pressure is the EOS of density
    B, rho0, gamma = ds.attrs["B"], ds.attrs["rho0"], ds.attrs["gamma"]
    np.testing.assert_allclose(ds.p.values, B * ((ds.rho.values / rho0) ** gamma - 1), rtol=1e-10, atol=1e-6)
    assert not list(out.glob("*.part"))


def test_mass_conserved(db_run):
    out, _ = db_run
    ds = xr.open_dataset(out / "state.nc")
    mon = xr.open_dataset(out / "monitors.nc")
    fluid = ds.kind.values == 0
    m = ds.mass.values[fluid]
    m0 = 1000.0 * 0.05**2 * fluid.sum()  # rho0 dp^2 per fluid particle at the start
    active = ds.status.values[:, fluid] == 0
    # at every output the mass of the active fluid plus that of the excluded fluid is the initial
    # mass, and the monitors count the same particles as the state's status
    np.testing.assert_allclose((m * active).sum(1) + (m * ~active).sum(1), m0, rtol=1e-12)
    assert (mon.fluid_count.values == active.sum(1)).all()
    assert (mon.fluid_count.values + mon.excluded_count.values == fluid.sum()).all()
    # weak compressibility: the mean density of the (closed-bottom) tank stays within the Mach^2
    # bound of rho0 (c0 = 20 sqrt(g hswl): (v/c0)^2 ~ 1/400 at the front speed 2 sqrt(g hswl)),
    # plus the hydrostatic mean rho0 g hswl / (2 c0^2) = 1/800
    c0 = ds.attrs["c0"]
    bound = 1.5 * ((mon.max_speed.values.max() / c0) ** 2 + 9.81 * 2.0 / (2 * c0**2))  # with a margin
    dev = np.abs(mon.mean_density.values / 1000.0 - 1)
    print(f"mean density within {dev.max():.2e} of rho0 (bound {bound:.2e})")
    assert dev.max() <= bound


def test_monitors_file(db_run):
    out, _ = db_run
    m = xr.open_dataset(out / "monitors.nc")
    for k in ("kinetic_energy", "max_speed", "mean_density", "fluid_count", "dt", "front", "eta_column", "p_right_wall"):
        assert k in m, k
    assert m.sizes["time"] == 5 and m.kinetic_energy.values[0] == 0.0 and m.kinetic_energy.values[-1] > 0
    # the column top starts at 2 m: the 0.4 kernel-sum surface lies within dp of it
    assert abs(float(m.eta_column.values[0]) - 2.0) < 0.05


def test_vtk_series(db_run):
    out, _ = db_run
    pvd = (out / "vtk" / "particles.pvd").read_text(encoding="utf-8")
    assert pvd.count("<DataSet") == 5
    cloud = pv.read(out / "vtk" / "particles_0004.vtp")
    for k in ("vel", "rho", "p", "kind", "mk", "idp", "status"):
        assert k in cloud.point_data, k
    assert cloud.n_points == xr.open_dataset(out / "state.nc").sizes["particle"]


def test_info(db_run):
    out, _ = db_run
    r = subprocess.run([sys.executable, "-m", "sphcore", "info", str(out / "state.nc")], capture_output=True, text=True)
    assert r.returncode == 0 and "particle =" in r.stdout and "dp: 0.05" in r.stdout and "pos(" in r.stdout


def test_no_overwrite_without_force(db_run):
    out, _ = db_run
    before = (out / "state.nc").stat().st_mtime_ns
    r = subprocess.run(
        [sys.executable, "-m", "sphcore", "run", str(SCENES / "dambreak_2d.yaml"), "--out", str(out), "--dp", "0.05"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "--force" in r.stderr
    assert (out / "state.nc").stat().st_mtime_ns == before


def test_same_inputs_same_bits(tmp_path):
    runs = []
    for k in range(2):
        sc = load_scene(SCENES / "dambreak_2d.yaml", ["output.vtk=false", *SHORT], dp=0.05)
        Run(sc, tmp_path / f"r{k}").run()
        runs.append(xr.open_dataset(tmp_path / f"r{k}" / "state.nc"))
    for v in ("pos", "vel", "rho"):
        assert np.array_equal(runs[0][v].values, runs[1][v].values), v
