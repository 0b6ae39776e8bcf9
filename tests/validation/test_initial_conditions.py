"""Initial conditions from a previous run (docs/physics.md §11): Shepard exactness, the
redrawn surface, volume, quiescence of the restart, a flowing channel, and bad input."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphcore.config.scene import SceneError, load_scene
from sphcore.core.kernels import evaluate, make_kernel
from sphcore.remap.init_from import remap, write_initial_state
from sphcore.remap.source import make_source, read_source, shepard
from sphcore.run.loop import Run

from ..conftest import POISEUILLE, SCENES, run_scene

G = 9.81


def lattice_2d(x0, x1, y0, y1, dp):
    x = np.arange(x0 + dp / 2, x1, dp)
    y = np.arange(y0 + dp / 2, y1, dp)
    X, Y = np.meshgrid(x, y, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel()])


def source_of(pos, p, vel=None, dp=0.02, coefh=1.0, rho=1000.0):
    n = len(pos)
    vel = np.zeros((n, 2)) if vel is None else vel
    return make_source(pos, vel, p, np.full(n, rho), np.full(n, rho * dp**2), np.zeros(n), 2, dp, coefh * math.sqrt(2) * dp)


def test_shepard_constant_field_is_exact():
    dp = 0.02
    pos = lattice_2d(0, 1, 0, 1, dp) + np.random.default_rng(0).normal(0, 0.1 * dp, (2500, 2))
    src = source_of(pos, np.full(len(pos), 1234.5))
    pts = np.zeros((500, 3))
    pts[:, :2] = np.random.default_rng(1).random((500, 2))
    ksum, p, v = shepard(pts, src)
    assert np.nanmax(abs(p / 1234.5 - 1)) < 1e-12 and np.nanmax(abs(v)) == 0.0


def test_shepard_linear_field_is_first_order_in_the_interior():
    errs = []
    for dp in (0.04, 0.02, 0.01):
        pos = lattice_2d(0, 1, 0, 1, dp)
        src = source_of(pos, 1000 + 500 * pos[:, 0] + 200 * pos[:, 1], dp=dp)
        pts = np.zeros((400, 3))
        pts[:, :2] = 0.3 + 0.4 * np.random.default_rng(2).random((400, 2))
        _, p, _ = shepard(pts, src)
        errs.append(np.max(abs(p - (1000 + 500 * pts[:, 0] + 200 * pts[:, 1]))))
    print("Shepard linear-field max error per dp 0.04, 0.02, 0.01:", errs)
    # first order: the error (a lattice-offset effect) halves with dp (measured rate 1.00, 1.01)
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert ((rates > 0.9) & (rates < 1.1)).all(), rates
    assert errs[0] < 500 * 0.04  # and below the field change over one dp


def test_one_source_particle_gives_the_kernel_shape():
    src = source_of(np.array([[0.5, 0.5]]), np.array([7.0]))
    r = np.linspace(0, 0.06, 13)
    pts = np.zeros((13, 3))
    pts[:, 0] = 0.5 + r
    pts[:, 1] = 0.5
    ksum, p, _ = shepard(pts, src)
    w, _ = evaluate(make_kernel("wendland", src.h, 2), r)
    np.testing.assert_allclose(ksum, 0.02**2 * w, rtol=1e-12)  # V_j W(r)
    assert np.allclose(p[w > 0], 7.0)


@pytest.fixture(scope="module")
def coarse_tank(tmp_path_factory):
    """The hydrostatic tank at dp = 0.06 (H/15), run to rest (1 s)."""
    tmp = tmp_path_factory.mktemp("coarse")
    s, st, mon = run_scene(tmp, "hydrostatic_tank_2d", ["time.tmax=1.0", "time.output_interval=0.1"], dp=0.06)
    return tmp / "run" / "state.nc", mon


def fine_scene(dp=0.03, *overrides):
    return load_scene(SCENES / "hydrostatic_tank_2d.yaml", ["output.vtk=false", *overrides], dp=dp)


def surface_height(parts, dp, dim=2):
    fl = parts.kind == 0
    x = np.floor(parts.pos[fl, 0] / dp).astype(int)
    tops = {}
    for k, z in zip(x, parts.pos[fl, dim - 1]):
        tops[k] = max(tops.get(k, -1e9), z)
    return np.array(list(tops.values())) + dp / 2


def test_still_tank_to_half_dp(coarse_tank, figures):
    path, _ = coarse_tank
    src = read_source(path)
    ic = remap(src, fine_scene())
    r = ic.report
    top = surface_height(ic.parts, 0.03)
    print("still tank remap:", r)
    fig = figures("coarse_to_fine")
    fig.check(
        "still_tank_surface_mm",
        1e3 * abs(top - 0.9).max(),
        tol=1.0,
        unit="mm",
        what="still tank dp 0.06 -> 0.03: largest surface departure from 0.9 m",
        gate="<= 30 mm (dp_new)",
    )
    fig.check(
        "still_tank_volume",
        r["volume_new"] / r["volume_prev"] - 1,
        tol=1e-3,
        what="still tank dp 0.06 -> 0.03: fluid volume against the source's",
        gate="1% plus a layer",
    )
    # new surface within dp_new of the previous one (0.9 m); volume within 1% plus one dp layer
    assert abs(top - 0.9).max() <= 0.03
    assert abs(r["volume_new"] / r["volume_prev"] - 1) < 0.01 + 0.03 * 2.0 / r["volume_prev"]
    assert r["hydrostatic_fallback"] == 0 and r["dp_ratio"] == 0.5
    # pressure: hydrostatic to within 3% of rho g H at mid-depth
    fl = ic.parts.kind == 0
    mid = fl & (abs(ic.parts.pos[:, 1] - 0.45) < 0.02) & (abs(ic.parts.pos[:, 0] - 1.0) < 0.5)
    B = (20 * math.sqrt(G * 0.9)) ** 2 * 1000 / 7  # the fine run's EOS: c0 = 20 sqrt(g H)
    p = B * ((ic.rho[mid] / 1000) ** 7 - 1)
    assert abs(p.mean() / (1000 * G * 0.45) - 1) < 0.03


def test_rows_kept_under_the_surface():
    from sphcore.remap.init_from import keep_rows

    # ten free columns of rows at (k + 1/2) dp up to 1.05, under a surface rising from 0.910 to 0.946
    dp = 0.1
    pos = np.zeros((110, 3))
    pos[:, 0] = np.repeat((np.arange(10) + 0.5) * dp, 11)
    pos[:, 1] = np.tile((np.arange(11) + 0.5) * dp, 10)
    surface = 0.91 + 0.004 * np.floor(pos[:, 0] / dp)
    fluid, wall = np.ones(110, bool), np.zeros(110, bool)
    rows = lambda keep: np.bincount(np.floor(pos[keep, 0] / dp).astype(int), minlength=10)  # noqa: E731
    # nearest rows: 9 per column (their surface, 0.9, within dp/2 of the previous one)
    assert (rows(keep_rows(pos, fluid, wall, surface, dp, 2, 0.13)) == 9).all()
    # 94 to keep: the four columns whose surface lies highest gain the row over their top
    assert rows(keep_rows(pos, fluid, wall, surface, dp, 2, 0.13, count=94)).tolist() == [9] * 6 + [10] * 4
    # 86 to keep: the four that rounded up most (the lowest surfaces) lose their top
    assert rows(keep_rows(pos, fluid, wall, surface, dp, 2, 0.13, count=86)).tolist() == [8] * 4 + [9] * 6
    # a lid over the first columns keeps them out of that
    lid = np.array([[0.05, 1.05, 0.0]])  # within h_prev of the point h_prev over the top (0.85 m)
    keep = keep_rows(np.vstack([pos, lid]), np.r_[fluid, False], np.r_[wall, True], np.r_[surface, 0.0], dp, 2, 0.13, count=86)
    assert rows(keep[:110]).tolist() == [9, 9] + [8] * 4 + [9] * 4  # it covers columns 0 and 1


def test_tilted_surface_is_reproduced():
    # a sloshing-like snapshot: still-water lattice under the line z = 0.5 + 0.1 (x - 1)
    dp_prev = 0.02
    pos = lattice_2d(0, 2, 0, 0.75, dp_prev)
    line = 0.5 + 0.1 * (pos[:, 0] - 1.0)
    pos = pos[pos[:, 1] < line]
    p = 1000 * G * np.maximum(0.5 + 0.1 * (pos[:, 0] - 1.0) - pos[:, 1], 0)
    src = source_of(pos, p, dp=dp_prev)
    sc = load_scene(SCENES / "hydrostatic_tank_2d.yaml", ["output.vtk=false", "geometry[1].max=[2.0, 0.3]"], dp=dp_prev / 2)
    ic = remap(src, sc)
    fl = ic.parts.kind == 0
    x = ic.parts.pos[fl, 0]
    z = ic.parts.pos[fl, 1]
    err = []
    for xc in np.arange(0.2, 1.8, 0.1):
        col = abs(x - xc) < 0.006
        err.append(z[col].max() + 0.005 - (0.5 + 0.1 * (xc - 1.0)))
    print("tilted surface: new minus previous surface per column, max |.|", max(map(abs, err)))
    assert max(map(abs, err)) <= dp_prev / 2


def test_restart_is_quiescent(coarse_tank, tmp_path, figures):
    path, _ = coarse_tank
    sc = fine_scene(0.03, "time.duration=0.5", "time.output_interval=0.01")
    ic = remap(read_source(path), sc)
    write_initial_state(ic, sc, tmp_path / "ic" / "state.nc", picture=False)
    Run.from_initial(sc, tmp_path / "ic" / "state.nc", tmp_path / "restart").run()
    Run(sc, tmp_path / "fresh_hydro").run()
    Run(fine_scene(0.03, "time.duration=0.5", "time.output_interval=0.01", "initial.density=uniform"), tmp_path / "fresh_uniform").run()
    ke = {
        k: float(xr.open_dataset(tmp_path / k / "monitors.nc").kinetic_energy.mean()) for k in ("restart", "fresh_hydro", "fresh_uniform")
    }
    print("mean kinetic energy over the first 0.5 s [J/m]:", ke)
    fig = figures("coarse_to_fine")
    for k in ke:
        fig.check(
            f"still_tank_ke_{k}",
            ke[k],
            tol=0.05 * ke[k],
            unit="J/m",
            what=f"still tank at dp 0.03, mean kinetic energy over 0.5 s: {k.replace('_', ' ')}",
        )
    assert ke["restart"] < 0.01 * ke["fresh_uniform"]  # the gate
    assert ke["restart"] < ke["fresh_hydro"]  # and quieter than a fresh hydrostatic fill
    st = xr.open_dataset(tmp_path / "restart" / "state.nc")
    assert st.attrs["provenance_source_file"] == str(path.resolve()) and st.attrs["provenance_dp_ratio"] == 0.5


@pytest.mark.parametrize("walls", ["dbc", pytest.param("mdbc", marks=pytest.mark.slow)])  # mdbc slow: the default suite under 15 minutes
def test_channel_at_steady_state_keeps_its_flow(tmp_path, shared_runs, walls, figures):
    # Poiseuille at L/20 run to steady state, remapped to L/40 and restarted until steady; the
    # restart must sit on the fine steady state (the direct L/40 run the validation tests use),
    # within 2% in mean velocity. With mDBC (slip 2) the normals are regenerated at the new dp.
    over = POISEUILLE[walls]
    s, st, mon = run_scene(tmp_path, "poiseuille_2d", over, dp=5e-5, name="coarse")
    sc = load_scene(SCENES / "poiseuille_2d.yaml", ["output.vtk=false", *over])
    ic = remap(read_source(tmp_path / "coarse" / "state.nc"), sc)
    write_initial_state(ic, sc, tmp_path / "ic" / "state.nc", picture=False)
    Run.from_initial(sc, tmp_path / "ic" / "state.nc", tmp_path / "restart").run()
    direct = shared_runs("poiseuille_2d", over)[1]

    def mean_u(d, k=-1):
        fl = (d.kind.values == 0) & (d.status.values[k] == 0)
        return float(d.vel.values[k, fl, 0].mean())

    u_ic, u_restart = (mean_u(xr.open_dataset(tmp_path / n / "state.nc")) for n in ("ic", "restart"))
    u_direct = mean_u(direct)
    print(f"channel ({walls}): mean u at remap {u_ic:.4g}, after the restart {u_restart:.4g}, direct fine {u_direct:.4g}")
    figures("coarse_to_fine").check(
        f"poiseuille_{walls}_restart_vs_direct",
        u_restart / u_direct - 1,
        tol=1e-3,
        what=f"Poiseuille L/20 -> L/40 ({walls}): steady mean u of the restart against the direct run",
        gate="within 2%",
    )
    assert abs(u_restart / u_direct - 1) < 0.02
    assert ic.report["hydrostatic_fallback"] == 0


def sphcore(*args):
    return subprocess.run([sys.executable, "-m", "sphcore", *args], capture_output=True, text=True)


def test_bad_input_is_refused_and_nothing_is_written(coarse_tank, tmp_path):
    path, _ = coarse_tank
    scene2d = str(SCENES / "hydrostatic_tank_2d.yaml")
    cases = {
        "missing file": ([str(tmp_path / "nope.nc"), "--scene", scene2d], "no such file"),
        "time not in file": ([str(path), "--scene", scene2d, "--time", "15"], "no snapshot at t = 15"),
        "not a state": ([str(path.parent / "monitors.nc"), "--scene", scene2d], "not an sphcore state"),
        "not netCDF": ([scene2d, "--scene", scene2d], "not a netCDF file"),
        "other dimension": ([str(path), "--scene", str(SCENES / "dambreak_3d.yaml")], "3D"),
        "dp without particles": ([str(path), "--scene", scene2d, "--dp", "2.0"], "dp"),
    }
    for name, (args, what) in cases.items():
        out = tmp_path / name.replace(" ", "_") / "state.nc"
        r = sphcore("init-from", *args, "--out", str(out))
        print(name, "->", r.stderr.strip())
        assert r.returncode == 2 and "error" in r.stderr and what in r.stderr, (name, r.stderr)
        assert not out.parent.exists(), name


def test_cli_round_trip(coarse_tank, tmp_path):
    path, _ = coarse_tank
    out = tmp_path / "ic" / "state.nc"
    r = sphcore("init-from", str(path), "--scene", str(SCENES / "hydrostatic_tank_2d.yaml"), "--dp", "0.03", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "removed above the previous surface" in r.stdout and out.with_suffix(".png").is_file()
    assert (out.parent / "vtk" / "particles.pvd").is_file()
    with xr.open_dataset(out) as ic:  # what the study counts as the remap's cost: without compiling
        assert 0.0 < ic.attrs["ic_work_s"] < 120.0 and ic.attrs["ic_compile_s"] >= 0.0
    r = sphcore(
        "run",
        str(SCENES / "hydrostatic_tank_2d.yaml"),
        "--dp",
        "0.03",
        "--initial",
        str(out),
        "--out",
        str(tmp_path / "fine"),
        "--set",
        "time.duration=0.01",
        "--set",
        "time.output_interval=0.01",
        "--quiet",
    )
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(path) as src, xr.open_dataset(out) as ic, xr.open_dataset(tmp_path / "fine" / "state.nc") as f:
        t_src = float(src.time.values[-1])  # the restart continues the source's clock
        assert float(ic.time.values[0]) == t_src and float(f.time.values[0]) == t_src
        assert float(f.time.values[-1]) >= t_src + 0.01
    r = sphcore(
        "run",
        str(SCENES / "hydrostatic_tank_2d.yaml"),
        "--dp",
        "0.02",
        "--initial",
        str(out),
        "--out",
        str(tmp_path / "wrongdp"),
        "--quiet",
    )
    assert r.returncode == 2 and "--dp 0.03" in r.stderr and not (tmp_path / "wrongdp").exists()


def test_scene_error_for_other_dimension(coarse_tank):
    path, _ = coarse_tank
    with pytest.raises(SceneError, match="3D"):
        remap(read_source(path), load_scene(SCENES / "dambreak_3d.yaml"))


@pytest.mark.parametrize("dp_new", [0.06, 0.075])
def test_equal_and_coarser_dp(coarse_tank, dp_new):
    path, _ = coarse_tank
    ic = remap(read_source(path), fine_scene(dp_new, "geometry[0].layers=2"))  # 2 layers fit the domain
    r = ic.report
    top = surface_height(ic.parts, dp_new)
    print(f"remap 0.06 -> {dp_new}: surface {top.min():.4f}..{top.max():.4f}, volume {r['volume_new'] / r['volume_prev'] - 1:+.4f}")
    assert abs(top - 0.9).max() <= dp_new + 1e-9
    assert abs(r["volume_new"] / r["volume_prev"] - 1) < 0.01 + dp_new * 2.0 / r["volume_prev"]
    assert r["hydrostatic_fallback"] <= 0.001 * r["fluid"]  # a few corner particles


def test_3d_remap():
    # a 3D still layer filling the tank floor (hydrostatic), remapped from dp 0.05 to 0.04. (A
    # free vertical face, as the dam-break column has, is over-filled by up to 2h_prev: the
    # per-column surface threshold cannot tell it from a wall; see remap/init_from.py.)
    layer = ["output.vtk=false", "geometry[1].max=[1.6, 0.67, 0.3]"]
    from sphcore.physics.eos import pressure
    from sphcore.prepare.model import initial_density, make_model
    from sphcore.prepare.particles import build_particles

    sc = load_scene(SCENES / "dambreak_3d.yaml", layer, dp=0.05)
    parts = build_particles(sc)
    model = make_model(sc, parts.pos, parts.kind)
    fl = parts.kind == 0
    rho = initial_density(model, parts.pos, parts.kind)[fl]
    src = make_source(
        parts.pos[fl],
        np.zeros((fl.sum(), 3)),
        pressure(model.eos, rho, np.empty_like(rho)),
        rho,
        np.full(fl.sum(), model.mass),
        np.zeros(fl.sum()),
        3,
        0.05,
        model.h,
    )
    ic = remap(src, load_scene(SCENES / "dambreak_3d.yaml", layer, dp=0.04))
    r = ic.report
    z = ic.parts.pos[ic.parts.kind == 0, 2]
    print(
        "3D remap:",
        {k: r[k] for k in ("fluid", "removed_above_surface", "hydrostatic_fallback")},
        f"volume {r['volume_new'] / r['volume_prev'] - 1:+.4f}, top {z.max() + 0.02:.3f}",
    )
    assert abs(z.max() + 0.02 - 0.3) <= 0.04  # the column's surface (0.3 m) within dp_new
    # within 1% plus one dp_new layer (the tank outline snaps to each lattice)
    assert abs(r["volume_new"] / r["volume_prev"] - 1) < 0.01 + 0.04 * 1.6 * 0.67 / r["volume_prev"]
    assert r["hydrostatic_fallback"] <= 0.001 * r["fluid"]  # a few corner particles


def test_named_fields_are_carried_over(coarse_tank, tmp_path):
    # a per-particle tracer in the source (here: each particle's initial height, units m) is
    # Shepard-interpolated like p and v; a linear field comes back to O(dp) in the interior
    import shutil

    import netCDF4

    path, _ = coarse_tank
    src_path = tmp_path / "with_tracer.nc"
    shutil.copy(path, src_path)
    with netCDF4.Dataset(src_path, "a") as ds:
        v = ds.createVariable("height0", "f8", ("time", "particle"))
        v.units = "m"
        v[:] = np.broadcast_to(ds["pos"][0, :, 1], ds["p"].shape)
    out = tmp_path / "ic" / "state.nc"
    r = sphcore(
        "init-from",
        str(src_path),
        "--scene",
        str(SCENES / "hydrostatic_tank_2d.yaml"),
        "--dp",
        "0.03",
        "--field",
        "height0",
        "--no-picture",
        "--out",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(out) as ds:
        assert ds["height0"].attrs["units"] == "m"
        fl = ds.kind.values == 0
        h0, y = ds["height0"].values[fl], ds.pos.values[0, fl, 1]
        interior = (y > 0.12) & (y < 0.7)
        err = np.abs(h0[interior] - y[interior]).max()  # the still tank has not moved since
        print(f"named field: tracer error in the interior {err / 0.03:.3f} dp_new")
        assert err < 0.5 * 0.03
        assert np.isnan(ds["height0"].values[~fl]).all()
    r = sphcore(
        "init-from",
        str(src_path),
        "--scene",
        str(SCENES / "hydrostatic_tank_2d.yaml"),
        "--dp",
        "0.03",
        "--field",
        "salinity",
        "--out",
        str(tmp_path / "bad" / "state.nc"),
    )
    assert r.returncode == 2 and "no per-particle variable 'salinity'" in r.stderr
    assert not (tmp_path / "bad").exists()


# moving walls remapped mid-motion to dp/2: (coarse dp, source time [s], the forcing period [s],
# gauges, the least fluid-to-wall distance [dp_new] the fill gives). The sloshing tank at 2 s is
# 4.7 mm off its drawn place and moves as one: its fluid is drawn in its frame, a fresh run's
# 1 dp from the walls. The wavemaker's piston at 0.3 s and 2.8 s is 3 cm (1.5 dp_new) in: the
# lattice stays, the fill keeps FILL_CLEARANCE (0.9 dp) from the moved piston (1 dp from the floor).
MOVING = {
    "sloshing_2d": (0.04, 2.0, 1 / 0.8462, ("eta_left", "eta_right"), 1.0),
    "wavemaker_2d": (0.04, 0.3, 1.25, ("eta_1m",), 0.75),
}
# the restarts compared with the coarse run start later for the wavemaker: by 0.3 s its coarse
# run still settles on the beach (1.5 of its 2.3 J/m of kinetic energy beyond x = 3 m), which the
# remap's Shepard average does not carry
FOLLOW_FROM = {"sloshing_2d": 2.0, "wavemaker_2d": 2.8}


def moving_remap(shared_runs, tmp_path, name, target=(), t0=None):
    """The coarse run to mid-motion (shared; to t0 [s], default the table's), remapped to dp/2
    (its scene with `target` overrides)."""
    dp, t_src, _, _, _ = MOVING[name]
    t0 = t_src if t0 is None else t0
    sets = ["time.output_interval=0.05", "initial.remap_surface=keep_mass"]
    _, st, _ = shared_runs(name, [*sets, f"time.tmax={t0}"], dp)
    source = st.encoding["source"]
    sc = load_scene(SCENES / f"{name}.yaml", ["output.vtk=false", *sets, *target], dp=dp / 2)
    ic = remap(read_source(source), sc)
    write_initial_state(ic, sc, tmp_path / "ic" / "state.nc", picture=False)  # the normals are checked there
    return source, sc, ic


@pytest.mark.parametrize("name", MOVING)
def test_moving_walls_are_remapped_where_they_stand(shared_runs, tmp_path, name):
    from sphcore.core.nearest import nearest_to
    from sphcore.walls.motion import walls_at

    source, sc, ic = moving_remap(shared_runs, tmp_path, name)
    dp, t0, _, _, least = MOVING[name]
    dp_new = dp / 2
    with xr.open_dataset(tmp_path / "ic" / "state.nc") as d, xr.open_dataset(source) as s:
        pos = np.zeros((d.sizes["particle"], 3))
        pos[:, :2] = d.pos.values[-1]
        kind = d.kind.values
        t = float(d.time.values[-1])
        assert t == float(s.time.values[-1]) >= t0
        # the walls stand where the motion has them at the source's time
        from sphcore.prepare.particles import build_particles

        drawn = build_particles(sc)
        want = walls_at(sc.motion, drawn.pos, drawn.kind, drawn.mk, t)[drawn.kind != 0]
        np.testing.assert_allclose(np.sort(pos[kind != 0, 0]), np.sort(want[:, 0]), atol=1e-9)
        # c0 and B are the source's (coefsound sqrt(g hswl) with the source's hswl)
        for key in ("c0", "B", "hswl"):
            assert d.attrs[key] == s.attrs[key], key
    fluid = kind == 0
    gap = nearest_to(pos[fluid], pos[~fluid], 2 * dp_new) / dp_new
    r = ic.report
    print(f"{name} remapped at t = {t:.4f} s: fluid to walls >= {gap.min():.4f} dp, volume {r['volume_new'] / r['volume_prev'] - 1:+.2e}")
    assert gap.min() >= least * (1 - 1e-9)
    assert abs(r["volume_new"] / r["volume_prev"] - 1) < 1e-3  # keep_mass: the source's mass to a particle
    restart = Run.from_initial(sc, tmp_path / "ic" / "state.nc", tmp_path / "restart")
    with xr.open_dataset(source) as s:
        assert restart.model.c0 == s.attrs["c0"] and restart.model.eos.B == s.attrs["B"]


@pytest.mark.slow  # two coarse runs, two restarts over a forcing period at dp_new (about 5 minutes)
@pytest.mark.parametrize("name", MOVING)
def test_a_moving_walls_restart_follows_the_coarse_run(shared_runs, tmp_path, name, figures):
    # the restart at dp/2 against the coarse run resumed from its checkpoint over the next
    # forcing period: each gauge within 15% of its range, the mean kinetic energy within 10%.
    # The largest kinetic energy is not compared: the finer wave loses less to viscosity (the
    # wavemaker's ends the period 47% above the coarse run's); measured at dp 0.04 -> 0.02:
    # sloshing from 2 s eta 9.2% and 9.1%, wavemaker from 2.8 s eta_1m 11.5%
    _, _, T, gauges, _ = MOVING[name]
    source, sc, ic = moving_remap(shared_runs, tmp_path, name, [f"time.duration={T}"], FOLLOW_FROM[name])
    Run.from_initial(sc, tmp_path / "ic" / "state.nc", tmp_path / "b").run()
    import shutil

    coarse = tmp_path / "a"
    shutil.copytree(Path(source).parent, coarse)
    t_src = float(xr.open_dataset(source).time.values[-1])
    Run.resume(coarse, [f"time.tmax={t_src + T}"]).run()
    u, r = (xr.open_dataset(tmp_path / k / "monitors.nc") for k in ("a", "b"))
    after = u.time.values > t_src
    t = u.time.values[after]
    follow = {q: (u[q].values[after], np.interp(t, r.time.values, r[q].values)) for q in ("kinetic_energy", *gauges)}
    a, b = follow.pop("kinetic_energy")
    ke = b.mean() / a.mean() - 1
    print(f"{name}: mean kinetic energy over the next period {ke:+.3f} against the coarse run")
    fig = figures("coarse_to_fine")
    fig.check(
        f"{name}_restart_ke",
        ke,
        tol=0.01,
        what=f"{name} dp 0.04 -> 0.02: mean kinetic energy over the next period against the coarse run",
        gate="within 10%",
    )
    assert abs(ke) < 0.10
    for q, (a, b) in follow.items():
        err = np.abs(b - a).max() / np.ptp(a)
        print(f"{name}: {q} within {err:.3f} of its range")
        fig.check(
            f"{name}_restart_{q}",
            err,
            tol=0.01,
            what=f"{name} dp 0.04 -> 0.02: {q} against the coarse run, largest difference over its range",
            gate="< 0.15",
        )
        assert err < 0.15, q


def test_a_remap_keeps_the_sources_speed_of_sound(shared_runs, tmp_path):
    # the dam break (c0 = coefsound sqrt(g hswl)) remapped mid-collapse, when its fluid is lower
    # than the column it started as: the restart keeps the source's hswl, c0 and B
    _, st, _ = shared_runs("dambreak_2d", ["time.tmax=0.2", "time.output_interval=0.1"], 0.04)
    sc = load_scene(SCENES / "dambreak_2d.yaml", ["output.vtk=false"], dp=0.02)
    write_initial_state(remap(read_source(st.encoding["source"]), sc), sc, tmp_path / "ic" / "state.nc", picture=False)
    restart = Run.from_initial(sc, tmp_path / "ic" / "state.nc", tmp_path / "restart")
    assert restart.model.hswl == st.attrs["hswl"]
    assert restart.model.c0 == st.attrs["c0"] and restart.model.eos.B == st.attrs["B"]
