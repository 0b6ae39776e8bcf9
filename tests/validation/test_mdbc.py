"""mDBC walls (English et al. 2022; docs/physics.md §10): the corrected ghost interpolation, and validation
against analytic solutions with the DBC figures printed beside.

References: sphcore/data (its README gives the sources): hydrostatic p = rho0 g (H - y); Morris et
al. (1997) start-up Poiseuille and Couette series.
"""

import math

import numpy as np
import pytest
import xarray as xr

from sphcore.config.scene import load_scene
from sphcore.core.codes import FLUID
from sphcore.run.loop import Run
from sphcore.walls.ghosts import solve_small

from ..conftest import POISEUILLE, SCENES, reference, run_scene, still_tank

G = 9.81
MDBC = ["boundary.default.method=mdbc"]


def test_small_solver_matches_numpy():
    rng = np.random.default_rng(3)
    m, x = np.empty((4, 8)), np.full(4, np.nan)  # the scratch and the solution: the solver clears both
    for n in (3, 4):
        a = np.zeros((4, 4))
        a[:n, :n] = rng.normal(size=(n, n)) + 3 * np.eye(n)
        b = np.zeros(4)
        b[:n] = rng.normal(size=n)
        det, cond = solve_small(a, b, n, m, x)
        assert np.allclose(x[:n], np.linalg.solve(a[:n, :n], b[:n]), rtol=1e-12)
        assert math.isclose(det, np.linalg.det(a[:n, :n]), rel_tol=1e-10)
        assert math.isclose(cond, np.linalg.cond(a[:n, :n], np.inf), rel_tol=1e-10)
    det, cond = solve_small(np.zeros((4, 4)), np.ones(4), 3, m, x)
    assert det == 0.0 and cond == math.inf and not x.any()


def linear_density_run(tmp_path, slip):
    """A still tank whose fluid density is set to a linear field rho0 (1 + 1e-3 (2 x + 5 y))."""
    sc = load_scene(SCENES / "hydrostatic_tank_2d.yaml", ["output.vtk=false", *MDBC, f"boundary.default.slip={slip}"], dp=0.05)
    run = Run(sc, tmp_path / f"s{slip}")
    st = run.state
    field = lambda x: 1000.0 * (1 + 1e-3 * (2 * x[:, 0] + 5 * x[:, 1]))  # noqa: E731
    fl = st.kind == FLUID
    st.rho[fl] = field(st.pos[fl])
    run.stepper.sync()
    st = run.state
    a = st.aux
    floor = (st.kind != FLUID) & (a["normal_dist"] > 0) & (abs(st.pos[:, 1] + 0.025) < 1e-9) & (st.pos[:, 0] > 0.3) & (st.pos[:, 0] < 1.7)
    ghost = st.pos + 2 * a["normal_dist"][:, None] * a["normal"]
    return run, st, floor, field, ghost


def test_slip1_extrapolates_a_linear_field_exactly(tmp_path):
    run, st, floor, field, ghost = linear_density_run(tmp_path, 1)
    err = np.abs(st.rho[floor] / field(st.pos[floor]) - 1).max()
    print(f"slip 1 extrapolation of a linear density to the wall: max relative error {err:.2e}")
    assert floor.sum() > 20 and err < 1e-10


def test_slip2_clones_pressure_from_the_ghost(tmp_path):
    # P_b = c0^2 (rho_g - rho0) + rho0 |g| 2d on a floor (n = +y), rho_g the linear field at the ghost
    run, st, floor, field, ghost = linear_density_run(tmp_path, 2)
    c0, rho0 = run.model.c0, 1000.0
    d = st.aux["normal_dist"][floor]
    want = rho0 + (c0**2 * (field(ghost[floor]) - rho0) + rho0 * G * 2 * d) / c0**2
    err = np.abs(st.rho[floor] / want - 1).max()
    assert err < 1e-10, err
    assert not run.stepper.walls.off[floor].any()
    dry = (st.kind != FLUID) & (st.aux["normal_dist"] > 0) & (st.pos[:, 1] > 1.0)  # walls above the water
    assert dry.any() and run.stepper.walls.off[dry].all() and np.allclose(st.rho[dry], rho0)


def tank_figures(shared_runs, overrides, dp=0.045, H=0.9, floor_y=0.0, x_range=(0.3, 1.7)):
    """(gap [dp], first-layer wall pressure error, KE per mass / gH) of the still tank over the
    floor part at floor_y inside x_range."""
    s, st, mon = still_tank(shared_runs, overrides, dp, H)
    assert sum(s.excluded.values()) == 0
    pos, kind = st.pos.values[-1], st.kind.values
    x, y = pos[:, 0], pos[:, 1]
    inner = (x > x_range[0]) & (x < x_range[1])
    fluid = (kind == FLUID) & inner & (y > floor_y) & (y < floor_y + dp)
    gap = (y[fluid].mean() - (floor_y - 0.5 * dp)) / dp  # outermost wall layer at floor_y - dp/2
    wall = (kind != FLUID) & inner & (abs(y - (floor_y - 0.5 * dp)) < 1e-6)
    # the wall's first layer sits dp/2 below the interface: p = rho0 g (H - floor_y + dp/2)
    p_err = float(st.p.values[-1, wall].mean()) / (1000 * G * (H - floor_y + 0.5 * dp)) - 1
    ke = float(mon.kinetic_energy.values[-1]) / float(st.mass.values[kind == FLUID].sum())
    return gap, p_err, ke / (G * H)


def tank_record(fig, name, where, m):
    """Record a still tank's (gap, wall pressure error, KE per mass) from tank_figures."""
    fig.check(f"{name}_gap_dp", m[0], tol=5e-3, unit="dp", what=f"{where}: first fluid row to the outer wall layer", gate="<= 1.1 dp")
    fig.check(f"{name}_p_wall_error", m[1], tol=2e-3, what=f"{where}: first wall layer's pressure error", gate="< 0.02")
    fig.check(f"{name}_ke_per_mass_gH", m[2], tol=2e-5, unit="gH", what=f"{where}: kinetic energy per mass at the end", gate="< 1e-4 gH")


@pytest.mark.parametrize("slip", [pytest.param(1, marks=pytest.mark.slow), 2])  # slip 1 slow: the default suite under 15 minutes
def test_hydrostatic_tank_mdbc(shared_runs, slip, figures):
    dbc = tank_figures(shared_runs, [])
    m = tank_figures(shared_runs, [*MDBC, f"boundary.default.slip={slip}"])
    print(
        f"hydrostatic tank: gap {m[0]:.3f} dp (DBC {dbc[0]:.3f}), wall pressure {m[1]:+.4f} (DBC {dbc[1]:+.4f}), "
        f"KE/mass {m[2]:.1e} gH (DBC {dbc[2]:.1e}) with mDBC slip {slip}"
    )
    tank_record(figures("hydrostatic_tank"), f"flat_mdbc{slip}", f"flat floor, mDBC slip {slip}", m)
    assert m[0] <= 1.1
    assert abs(m[1]) < 0.02
    assert m[2] < 1e-4


# a sharp corner: a step (mk 1) 0.315 m = 7 dp high stands on the floor of the right half; fluid fills the rest
STEP = (
    "geometry=[{type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [2.0, 1.2], hollow: true, "
    "faces: [xmin, xmax, ymin]}, {type: box, role: boundary, mk: 1, min: [0.99, 0.0], max: [2.0, 0.315]}, "
    "{type: fillbox, seed: [0.5, 0.5], min: [0.0, 0.0], max: [2.0, 0.9]}]"
)


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
@pytest.mark.parametrize("slip", [1, 2])
def test_hydrostatic_stepped_bed_mdbc(shared_runs, slip, figures):
    figs = {
        name: tank_figures(shared_runs, [STEP, *extra], floor_y=0.315, x_range=(1.2, 1.8))
        for name, extra in (("dbc", []), (f"mdbc{slip}", [*MDBC, f"boundary.default.slip={slip}"]))
    }
    m, d = figs[f"mdbc{slip}"], figs["dbc"]
    print(
        f"stepped bed, step top: gap {m[0]:.3f} dp (DBC {d[0]:.3f}), wall pressure {m[1]:+.4f} (DBC {d[1]:+.4f}), "
        f"KE/mass {m[2]:.1e} gH (DBC {d[2]:.1e}) with mDBC slip {slip}"
    )
    tank_record(figures("hydrostatic_tank"), f"step_mdbc{slip}", f"step top, mDBC slip {slip}", m)
    tank_record(figures("hydrostatic_tank"), "step_dbc", "step top, DBC", d)
    assert m[0] <= 1.1
    assert abs(m[1]) < 0.02
    assert m[2] < 1e-4


def channel_profile(st, k, L, dp, u_ref, at=(0.5,)):
    """Mean u/u_ref of the fluid rows nearest each eta in `at` at record k."""
    fluid = st.kind.values == FLUID
    y = st.pos.values[k, fluid, 1] / L
    u = st.vel.values[k, fluid, 0] / u_ref
    return [float(u[abs(y - e) < 0.6 * dp / L].mean()) for e in at]


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
def test_poiseuille_mdbc_slip_modes(tmp_path, shared_runs, figures):
    ref = reference("poiseuille_startup_series.csv")
    L, umax, dp, F = 1e-3, 1.25e-5, 2.5e-5, 1e-4
    for slip in (2, 11):
        over = POISEUILLE["mdbc"] if slip == 2 else ["time.output_interval=0.0225", *MDBC, f"boundary.default.slip={slip}"]
        s, st, mon = shared_runs("poiseuille_2d", over)
        assert st.attrs["steady"] == 1
        for tau, col in ((0.1125, "tau_0.1125"), (st.time.values[-1], "tau_inf")):
            k = int(np.argmin(abs(st.time.values - tau)))
            got = channel_profile(st, k, L, dp, umax)[0]
            want = float(np.interp(0.5, ref["eta"], ref[col]))
            print(f"Poiseuille mDBC slip {slip} tau = {tau:.4g}: centreline {got:.4f} vs {want:.4f} ({got / want - 1:+.3f})")
            name = "steady" if col == "tau_inf" else "tau0.1125"
            figures("poiseuille_couette").check(
                f"poiseuille_mdbc{slip}_L40_centre_{name}",
                got / want - 1,
                tol=2e-3,
                what=f"Poiseuille L/40 mDBC slip {slip}, centreline u at tau = {col[4:]}, relative error",
                gate="< 0.05" if slip == 2 else "< 0.10",
            )
            # slip 2 (no-slip by the mirrored velocity) to 5%; slip 11 (u_b = wall velocity) like DBC, 10%
            assert abs(got / want - 1) < (0.05 if slip == 2 else 0.10)
    # free slip: no wall friction, the whole channel accelerates as a plug, u = F t
    s, st, mon = run_scene(
        tmp_path, "poiseuille_2d", ["time.tmax=0.2", "time.output_interval=0.05", *MDBC, "boundary.default.slip=3"], name="s3"
    )
    for k in range(1, len(st.time)):
        t = float(st.time.values[k])
        wall, centre = channel_profile(st, k, L, dp, F * t, at=(0.5 * dp / L, 0.5))
        print(f"Poiseuille mDBC slip 3 t = {t:.3g}: u/(F t) at the wall layer {wall:.4f}, centre {centre:.4f}")
        assert abs(wall - 1) < 0.05 and abs(centre - 1) < 0.05


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_couette_mdbc(tmp_path, figures):
    ref = reference("couette_startup_series.csv")
    L, v0, dp = 1e-3, 1.25e-5, 2.5e-5
    s, st, mon = run_scene(tmp_path, "couette_2d", [], name="s2")
    eta = (0.25, 0.5, 0.75)
    for tau, col in ((0.1125, "tau_0.1125"), (st.time.values[-1], "tau_inf")):
        k = int(np.argmin(abs(st.time.values - tau)))
        got = channel_profile(st, k, L, dp, v0, at=eta)
        want = [float(np.interp(e, ref["eta"], ref[col])) for e in eta]
        err = max(abs(g - w) for g, w in zip(got, want))  # relative to v0: the profile starts at 0
        print(f"Couette mDBC slip 2 tau = {tau:.4g}: u/v0 at eta {eta} = {np.round(got, 4)} vs {np.round(want, 4)}, max error {err:.4f} v0")
        name = "steady" if col == "tau_inf" else "tau0.1125"
        figures("poiseuille_couette").check(
            f"couette_mdbc2_L40_{name}",
            err,
            tol=2e-3,
            unit="v0",
            what=f"Couette L/40 mDBC slip 2, max error at eta 1/4, 1/2, 3/4, tau = {col[4:]}",
            gate="< 0.05 v0",
        )
        assert err < 0.05
    s, st, mon = run_scene(tmp_path, "couette_2d", ["boundary.default.slip=3", "time.tmax=0.3"], name="s3")
    umax = float(np.abs(st.vel.values[:, st.kind.values == FLUID]).max()) / v0
    print(f"Couette mDBC slip 3: max |u| of the fluid {umax:.2e} v0")
    assert umax < 0.01


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
def test_mixed_free_slip_walls_and_no_slip_cylinder(tmp_path):
    # without the cylinder free-slip plates let the channel accelerate as u = F t (test above);
    # the no-slip cylinder must hold the flow back while the plates still do not slow it
    F = 1e-4
    s, st, mon = run_scene(tmp_path, "channel_cylinder_2d", ["time.tmax=0.5"])
    assert st.attrs["boundary_modes"] == "mk 0: mdbc slip 3; mk 1: mdbc slip 2"
    fl = st.kind.values == FLUID
    for k in (2, 10):
        t = float(st.time.values[k])
        u, x, y = st.vel.values[k, fl, 0], st.pos.values[k, fl, 0], st.pos.values[k, fl, 1]
        far = (x < 1e-4) | (x > 1.9e-3)  # the section half a period from the cylinder
        ratio = u[far & (y < 2.5e-5)].mean() / u[far & (abs(y - 5e-4) < 1.25e-5)].mean()
        print(
            f"channel with cylinder t = {t:.2f}: mean u/(F t) {u.mean() / (F * t):.3f}, far section wall-layer/centre velocity {ratio:.3f}"
        )
        assert u.mean() / (F * t) < 0.9  # drag
        assert ratio > 0.97  # no wall friction
    assert sum(s.excluded.values()) == 0


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_no_penetration_keeps_the_fluid_off_the_walls(tmp_path):
    # the violent impacts of a dam break (dp = 0.04) on slip-2 walls; interfaces at x = 0, 4 and y = 0
    dp = 0.04
    figs = {}
    for name, extra in (("plain", []), ("nopen", ["boundary.default.no_penetration=true"])):
        s, st, mon = run_scene(
            tmp_path,
            "dambreak_2d",
            ["time.tmax=1.2", "time.output_interval=0.01", *MDBC, "boundary.default.slip=2", *extra],
            dp=dp,
            name=name,
        )
        fl = st.kind.values == FLUID
        x, y = st.pos.values[:, fl, 0], st.pos.values[:, fl, 1]
        active = st.status.values[:, fl] == 0
        figs[name] = (
            np.where(active, y, np.inf).min() / dp,
            np.where(active, x, np.inf).min() / dp,
            (4.0 - np.where(active, x, -np.inf).max()) / dp,
        )
        print(
            f"dam break, mDBC slip 2 {name}: closest approach to the floor / left / right interface "
            f"{figs[name][0]:+.3f} / {figs[name][1]:+.3f} / {figs[name][2]:+.3f} dp (negative: crossed)"
        )
    assert min(figs["nopen"]) > 0.1
    assert min(figs["nopen"]) > min(figs["plain"])


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_free_sloshing_period(tmp_path, figures):
    # the tank at rest, the surface tilted by +-2 cm (mostly mode 1): linear theory
    # omega^2 = g k tanh(k h), k = pi / L, L = 1 m, h = 0.5 m gives T1 = 1.1818 s
    L, h, a = 1.0, 0.5, 0.02
    T1 = 2 * math.pi / math.sqrt(G * math.pi / L * math.tanh(math.pi * h / L))
    tilt = f"[[0, 0], [1, 0], [1, {h - a}], [0, {h + a}]]"
    s, st, mon = run_scene(
        tmp_path,
        "sloshing_2d",
        [
            "motion=[]",
            "time.tmax=3.6",
            "time.output_interval=0.01",
            "fluid.coefsound=10",
            f"geometry[1]={{type: polygon, role: fluid, vertices: {tilt}}}",
        ],
        dp=0.025,
    )
    # the centre of mass of the fluid swings with mode 1 (mode 3 weighs 1/81 in it): its period is
    # the study's sloshing measure (median of the upward crossings' intervals)
    from sphcore.analysis.references import MEASURES

    out = MEASURES["sloshing"]({"L": L, "H": h}, st, mon)
    T = out["period_s"]
    print(f"free sloshing: period {T:.4f} s vs linear theory {T1:.4f} s ({T / T1 - 1:+.4f})")
    assert out["period_error"] == pytest.approx(T / T1 - 1, abs=1e-4)  # the measure's T1 is this one
    figures("sloshing").check(
        "free_period_error_dp0.025",
        T / T1 - 1,
        tol=2e-3,
        what="free sloshing at dp 0.025 (DBC), period against linear theory's T1 = 1.1818 s",
        gate="< 0.03",
    )
    assert abs(T / T1 - 1) < 0.03


@pytest.mark.slow
@pytest.mark.parametrize("shift", ["none", "fickian", "advanced"])
def test_colagrossi_dambreak_wall_pressure(tmp_path, shift, figures):
    # with shifting on the gates are the same: shifting must not damage a free-surface flow
    # Buchner (2002) probe at (5.366H, 0.2H), H = 0.6 m, dp = H/40; T = t sqrt(g/H), p/(rho g H).
    # Free-slip walls (slip 3): with artificial viscosity (alpha 0.02 acts like nu ~ 2.5e-3 m^2/s
    # here) no-slip walls (slip 1, 2) grow a thick boundary layer and the surge reaches the wall at
    # T = 2.78 instead of 2.49.
    ref = reference("buchner_p_wall_jaxsph.csv")
    o = np.argsort(ref["T"])
    T_ref, p_ref = ref["T"][o], ref["p_norm"][o]
    rise_ref = float(T_ref[np.argmax(p_ref > 0.1)])
    mean_ref = 0.548  # the figure; the digitised points give 0.548 too
    assert abs(p_ref[(T_ref > 3.3) & (T_ref < 4.5)].mean() - mean_ref) < 0.01
    H = 0.6
    s, st, mon = run_scene(
        tmp_path,
        "dambreak_2d_colagrossi",
        ["time.tmax=1.15", "time.output_interval=0.0025", *MDBC, "boundary.default.slip=3", f"physics.shifting.model={shift}"],
    )
    T = mon.time.values * math.sqrt(G / H)
    for name in ("p_wall", "p_probe"):  # the wall particles' pressure, and the fluid's beside it
        p = np.nan_to_num(mon[name].values / (1000 * G * H))
        rise = float(T[np.argmax(p > 0.1)])
        mean = float(p[(T > 3.3) & (T < 4.5)].mean())
        print(
            f"Colagrossi dam break, mDBC slip 3, shifting {shift}, {name}: rise at T = {rise:.3f} (Buchner {rise_ref:.3f}), "
            f"mean over 3.3 < T < 4.5 {mean:.3f} vs {mean_ref} ({mean / mean_ref - 1:+.3f})"
        )
        fig = figures("dam_break")
        where = f"Colagrossi H/40, mDBC slip 3, shifting {shift}, {name}"
        fig.check(f"colagrossi_{shift}_{name}_rise_T", rise, tol=0.01, what=f"{where}: pressure rise T (Buchner 2.49)", gate="within 0.1")
        fig.check(
            f"colagrossi_{shift}_{name}_mean_error",
            mean / mean_ref - 1,
            tol=0.01,
            what=f"{where}: mean over 3.3 < T < 4.5 against 0.548",
            gate="< 0.15",
        )
        assert abs(rise - 2.49) <= 0.1
        assert abs(mean / mean_ref - 1) < 0.15


def test_3d_slip1_extrapolates_a_linear_field_exactly(tmp_path):
    # the 4x4 system of 3D: a linear density in the fluid of a small 3D tank comes back exactly
    # at the first-layer floor particles (ghosts in the interior, away from the side walls)
    sc = load_scene(SCENES / "dambreak_3d.yaml", ["output.vtk=false", *MDBC, "boundary.default.slip=1"], dp=0.05)
    run = Run(sc, tmp_path / "r")
    st = run.state
    field = lambda x: 1000.0 * (1 + 1e-3 * (2 * x[:, 0] - 3 * x[:, 1] + 5 * x[:, 2]))  # noqa: E731
    fl = st.kind == FLUID
    st.rho[fl] = field(st.pos[fl])
    run.stepper.sync()
    st, a = run.state, run.state.aux
    xf = st.pos[st.kind == FLUID]
    lo, hi = xf.min(0) + 0.1, xf.max(0) - 0.1
    floor = (
        (st.kind != FLUID)
        & (abs(st.pos[:, 2] + 0.025) < 1e-9)
        & (a["normal_dist"] > 0)
        & (st.pos[:, 0] > lo[0])
        & (st.pos[:, 0] < hi[0])
        & (st.pos[:, 1] > lo[1])
        & (st.pos[:, 1] < hi[1])
    )
    err = np.abs(st.rho[floor] / field(st.pos[floor]) - 1).max()
    print(f"3D slip 1 extrapolation of a linear density: {floor.sum()} floor particles, max relative error {err:.2e}")
    assert floor.sum() > 10 and err < 1e-10


def test_pressure_clone_uses_the_body_force(tmp_path):
    # the same still tank driven once by gravity and once by an equal body force (gravity off): at
    # t = 0 (uniform fluid density, P_g = 0) the floor's first layer clones P_b = rho0 |g*| 2d
    def floor_pressure(overrides):
        sc = load_scene(
            SCENES / "hydrostatic_tank_2d.yaml",
            [
                "output.vtk=false",
                *MDBC,
                "boundary.default.slip=2",
                "initial.density=uniform",
                "fluid.c0=60.0",
                "time.tmax=0.0001",
                "time.output_interval=0.0001",
                *overrides,
            ],
            dp=0.05,
        )
        Run(sc, tmp_path / str(len(list(tmp_path.iterdir())))).run()
        st = xr.open_dataset(sorted(tmp_path.iterdir())[-1] / "state.nc")
        floor = (st.kind.values != FLUID) & (abs(st.pos.values[0, :, 1] + 0.025) < 1e-9) & (abs(st.pos.values[0, :, 0] - 1.0) < 0.6)
        return st.p.values[0, floor]

    by_gravity = floor_pressure([])
    by_force = floor_pressure(["fluid.gravity=[0.0, 0.0]", "physics.body_force=[0.0, -9.81]"])
    want = 1000.0 * G * 0.05  # 2d = dp for the first layer
    print(f"clone at t = 0: gravity {by_gravity.mean():.2f} Pa, body force {by_force.mean():.2f} Pa, rho0 |g| dp = {want:.2f} Pa")
    assert np.allclose(by_gravity, want, rtol=0.01) and np.allclose(by_force, by_gravity, rtol=1e-12)


def periodic_ghost_wall(shift):
    """Fluid on a lattice in a periodic-x channel, density varying along x and y, and one wall
    particle whose ghost (normal tilted towards -x) falls across the x = 0 edge; everything is
    moved by `shift` along x (wrapped). Returns the wall particle's density."""
    from sphcore.core.kernels import as_any, make_kernel
    from sphcore.core.neighbours import make_grid, sort_by_cell
    from sphcore.physics.eos import make_tait, pressure
    from sphcore.physics.forces import count_fluid
    from sphcore.walls.ghosts import Mdbc, mdbc_update

    dp, L = 0.05, 1.0
    h = 1.2 * dp
    xs, ys = np.meshgrid(np.arange(0.01, L, dp), np.arange(dp / 2, 0.5, dp))  # 0.86 lies in the ghost's reach
    fl = np.column_stack([xs.ravel(), ys.ravel()])
    wall = np.array([[0.1 * dp, -0.5 * dp]])
    pos = np.zeros((len(fl) + 1, 3))
    pos[:, :2] = np.vstack([fl, wall])
    pos[:, 0] = (pos[:, 0] + shift) % L
    x0 = (pos[:, 0] - shift) % L  # the unshifted x
    rho = 1000.0 * (1 + 1e-3 * np.sin(2 * np.pi * x0 / L) + 2e-3 * pos[:, 1])
    kind = np.zeros(len(pos), np.int32)
    kind[-1] = 1
    normal = np.zeros((len(pos), 3))
    normal[-1, :2] = (-0.8, 0.6)
    ndist = np.zeros(len(pos))
    ndist[-1] = 0.5 * dp
    grid = make_grid([0.0, -0.2, 0.0], [L, 0.6, 0.0], 2 * h, (True, False, False))
    order, cells = sort_by_cell(pos, np.ones(len(pos), bool), grid)
    pos, rho, kind, normal, ndist = pos[order], rho[order], kind[order], normal[order], ndist[order]
    n = len(pos)
    eos = make_tait(1000.0, 20.0, 7.0)
    p = pressure(eos, rho, np.empty(n))
    mode = np.where(kind != FLUID, 1, 0).astype(np.int32)
    tvel, off, ghost = np.zeros((n, 3)), np.zeros(n, bool), np.zeros(n, bool)
    nfluid = np.zeros(n + 1, np.int64)
    count_fluid(kind, nfluid)
    mdbc_update(
        pos,
        np.zeros((n, 3)),
        rho,
        p,
        np.full(n, 1000.0 * dp**2),
        kind,
        mode,
        normal,
        ndist,
        None,
        cells,
        nfluid,
        grid,
        as_any(make_kernel("wendland", h, 2)),
        eos,
        Mdbc(dp, 20.0, 1000.0, np.array([0.0, -9.81, 0.0])),
        2,
        True,
        2,
        tvel,
        off,
        ghost,
    )
    b = int(np.flatnonzero(kind != FLUID)[0])
    assert ghost[b]
    return rho[b]


def test_ghost_node_across_a_periodic_edge_is_wrapped():
    # the wall particle's ghost lies at x = -0.7 dp; moved half a period along x it lies inside:
    # the interpolated density must not depend on where the periodic edge is
    across, inside = periodic_ghost_wall(0.0), periodic_ghost_wall(0.5)
    print(f"slip 1 wall density with the ghost across the edge {across:.10f}, inside {inside:.10f}")
    assert abs(across / inside - 1) < 1e-12
