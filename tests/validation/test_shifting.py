"""Particle shifting (physics/shifting.py): the sums and the shift on a lattice, the advanced
model's surface treatment, the effects rule, and the flows it is for: the Taylor-Green vortex
(analytic, sphcore/data/taylor_green_2d_decay.csv), still water and the dam break."""

import math

import numpy as np
import pytest
import xarray as xr

from sphcore.analysis.disorder import median_kernel_sums, spread
from sphcore.analysis.errors import oscillation_period
from sphcore.analysis.references import martin_moyce_error
from sphcore.config.scene import SceneError, load_scene
from sphcore.core.codes import FLUID
from sphcore.core.kernels import as_any
from sphcore.physics import shift_corrections, shifting, shifting_advanced
from sphcore.physics.flows import decay_rate
from sphcore.physics.forces import interact
from sphcore.run.loop import Run

from ..conftest import SCENES, reference, run_scene, scene_run, still_tank
from .test_schafer_turek import wake_thinning

TG = ["output.vtk=false"]


def tg_run(tmp_path, overrides=(), name="r"):
    return Run(load_scene(SCENES / "taylor_green_2d.yaml", [*TG, *overrides]), tmp_path / name)


def sums_of(run):
    """The Fickian pair-loop sums (grad C, div r) of the run's current state."""
    st = run.stepper
    st.sync()
    interact(run.state, st.cells, st.nfluid, run.model.pair_terms(shift=run.model.shifting), st.rates)
    return st.rates.shift_sums


def test_off_is_never_computed(tmp_path, monkeypatch):
    import sphcore.run.stepper as stepper

    def forbidden(*a, **k):
        raise AssertionError("shifting computed although the scene switches it off")

    for f in ("fickian_shift", "advanced_shift", "add_ale", "correct_shift", "hold_volume"):
        monkeypatch.setattr(stepper, f, forbidden)
    r = tg_run(tmp_path, ["physics.shifting.model=none", "time.tmax=0.01", "time.output_interval=0.005"])
    assert r.model.shifting is None and r.stepper.rates.shift_sums is None and r.stepper.shift_dr is None
    assert "shift" not in r.state.aux and r.model.term_names()["shifting"] == "none"
    r.run()
    assert "shifting" not in r.stepper.timers
    # each model allocates what it uses only: the sums for Fickian and ALE, the sorted shift for advanced
    fick = tg_run(tmp_path, ["physics.shifting.model=fickian"], "f")
    assert isinstance(fick.model.shifting, shifting.Fickian) and "shift" not in fick.state.aux
    adv = tg_run(tmp_path, [], "a")
    assert adv.stepper.rates.shift_sums is None and adv.state.aux["shift"].shape == (len(adv.state), 3)
    assert tg_run(tmp_path, ["physics.shifting.ale=true"], "l").model.term_names()["shifting"] == "advanced+ale"


@pytest.mark.parametrize("integrator", ["symplectic", "verlet"])
def test_each_particle_is_moved_by_its_own_advanced_shift(tmp_path, monkeypatch, integrator):
    # the advanced shift is computed before the predictor and applied in the corrector (in the
    # step for Verlet); every sort in between, and every extra one an output makes, swaps the
    # state's arrays with spare buffers: the shift that reaches the position update must be, by
    # particle id, the one computed for that particle, with extra sorts after odd steps
    import sphcore.run.stepper as stepper

    r = tg_run(tmp_path, [f"time.integrator={integrator}", "sph.coefh=0.9"])
    st = r.state
    rng = np.random.default_rng(3)
    st.pos[:, :2] += rng.uniform(-0.1, 0.1, (len(st), 2)) * 0.02  # disordered: each particle its own shift
    seen = {}

    def computed(term, kernel, state, cells, work):
        shifting_advanced.advanced_shift(term, kernel, state, cells, work)
        seen["computed"] = state.by_id(state.aux["shift"]).copy()

    def applied(name):
        integrate = getattr(stepper, name)

        def spy(*args):
            seen["applied"] = st.by_id(args[-2]).copy()  # (..., npen, shift, zone)
            return integrate(*args)

        return spy

    monkeypatch.setattr(stepper, "advanced_shift", computed)
    monkeypatch.setattr(stepper, "symplectic_correct", applied("symplectic_correct"))
    monkeypatch.setattr(stepper, "verlet_step", applied("verlet_step"))
    for k in range(5):
        r.stepper.advance()
        assert np.abs(seen["computed"]).max() > 1e-3 * 0.02
        np.testing.assert_array_equal(seen["applied"], seen["computed"], err_msg=f"step {k + 1}")
        if k % 2 == 0:
            r.stepper.sync()  # what an output does


def test_a_run_with_advanced_shifting_cut_after_odd_outputs_resumes_bit_identically(tmp_path):
    # three outputs (t = 0, 0.01, 0.02) before the cut: an odd number of extra sorts
    sets = ["time.output_interval=0.01", "sph.coefh=0.9"]
    Run(load_scene(SCENES / "taylor_green_2d.yaml", [*TG, *sets, "time.tmax=0.04"], dp=0.04), tmp_path / "whole").run()
    Run(load_scene(SCENES / "taylor_green_2d.yaml", [*TG, *sets, "time.tmax=0.02"], dp=0.04), tmp_path / "cut").run()
    Run.resume(tmp_path / "cut", ["time.tmax=0.04"]).run()
    with xr.open_dataset(tmp_path / "whole" / "state.nc") as a, xr.open_dataset(tmp_path / "cut" / "state.nc") as b:
        np.testing.assert_array_equal(a.time.values, b.time.values)
        for v in ("pos", "vel", "rho"):
            np.testing.assert_array_equal(a[v].values, b[v].values, err_msg=v)


def test_taylor_correction_is_the_sph_gradient_along_the_shift(tmp_path):
    # on the periodic Taylor-Green lattice with a smooth velocity and density and a random shift
    # (up to 0.1 dp) per particle: correct_shift (taylor) adds dr . grad phi / dt to the rates, with
    # grad phi = sum_b V_b (phi_b - phi_a) grad W_ab. Checked against the same sum done by brute
    # force over all pairs (Wendland's gradient written out here), and against the exact
    # dr . grad phi of the fields (the SPH gradient's error on this lattice is a few percent).
    r = tg_run(tmp_path, ["physics.shifting.model=fickian", "physics.shifting.correction=taylor"])
    assert r.model.shifting.correction == shift_corrections.TAYLOR and r.model.term_names()["shifting"] == "fickian+taylor"
    st, dp, h = r.state, r.model.dp, r.model.h
    r.stepper.sync()
    x, y = st.pos[:, 0], st.pos[:, 1]
    k = 2 * np.pi
    st.vel[:, 0], st.vel[:, 1] = np.sin(k * y), np.cos(k * x)
    st.rho[:] = 1000.0 * (1 + 0.01 * np.sin(k * (x + y)))
    dr = np.random.default_rng(1).uniform(-0.1 * dp, 0.1 * dp, (len(st), 3))
    dr[:, 2] = 0.0
    ace, drho, inv_dt = np.zeros((len(st), 3)), np.zeros(len(st)), 1.0e3
    kern = r.model.kernel
    shift_corrections.correct_shift(
        as_any(kern),  # as the stepper passes it
        st.pos,
        st.vel,
        st.rho,
        st.mass,
        st.kind,
        st.vel,
        np.zeros(len(st), bool),
        r.stepper.cells,
        dr,
        ace,
        drho,
        inv_dt,
        shift_corrections.TAYLOR,
    )
    want_u, want_rho = np.zeros((len(st), 2)), np.zeros(len(st))
    for i in range(len(st)):
        d = st.pos[i, :2] - st.pos[:, :2]
        d -= np.round(d)  # the periodic image (the box is 1 m)
        rr = np.hypot(d[:, 0], d[:, 1])
        q = rr / h
        near = (q < 2) & (rr > 0)
        F = -5 * kern.ad / h**2 * (1 - q[near] / 2) ** 3
        w = st.mass[near] / st.rho[near] * F * (d[near] @ dr[i, :2])
        want_u[i] = w @ (st.vel[near, :2] - st.vel[i, :2])
        want_rho[i] = w @ (st.rho[near] - st.rho[i])
    assert np.abs(ace[:, :2] / inv_dt - want_u).max() < 1e-12
    assert np.abs(drho / inv_dt - want_rho).max() < 1e-12 * 1000
    exact_u = np.stack([dr[:, 1] * k * np.cos(k * y), -dr[:, 0] * k * np.sin(k * x)], 1)
    err = np.abs(ace[:, :2] / inv_dt - exact_u).max() / np.abs(exact_u).max()
    print(f"taylor correction against the exact dr . grad u: {err:.4f} of its largest value")
    assert err < 0.05


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_fickian_moves_a_displaced_particle_back(tmp_path):
    # a periodic lattice at rest; one particle moved 0.2 dp towards +x: grad C points towards
    # the crowded side, and the shift (A < 0) points back, |v| dt-scaled and clamped at 0.1 dp
    fickian = ["physics.shifting.model=fickian", "physics.shifting.coefficient=null", "physics.shifting.free_surface_threshold=null"]
    r = tg_run(tmp_path, [*fickian, "initial.flow=null"])
    dp, h, st = r.model.dp, r.model.h, r.state
    s = sums_of(r)
    assert abs(np.median(s[:, 3]) - 2.0) < 0.1  # div r ~ dim in the bulk (1.99 on this lattice)
    assert np.abs(s[:, :3]).max() < 1e-9  # a perfect lattice has no concentration gradient
    i = int(np.argmin(np.hypot(st.pos[:, 0] - 0.51, st.pos[:, 1] - 0.51)))
    ids = st.idp[i]
    st.pos[i, 0] += 0.2 * dp
    s = sums_of(r)
    i = int(np.flatnonzero(st.idp == ids)[0])
    assert s[i, 0] * h > 0.05 and abs(s[i, 1]) < 1e-9  # h dC/dx = 0.077 here
    st.vel[:] = [1.0, 0.0, 0.0]
    dt = 1e-3
    dr = np.zeros((len(st), 3))
    shifting.fickian_shift(r.model.shifting, dt, len(st), st.kind, st.vel, s, dr)
    want = -2.0 * h * 1.0 * dt * s[i, 0]  # A h |v| dt dC/dx; the threshold scales it by (div r - 1.5)/(2 - 1.5)
    scale = (s[i, 3] - 1.5) / 0.5
    assert dr[i, 0] == pytest.approx(max(want * scale, -0.1 * dp), rel=1e-12) and dr[i, 0] < 0
    shifting.fickian_shift(r.model.shifting, 1.0, len(st), st.kind, st.vel, s, dr)
    assert dr[i, 0] == pytest.approx(-0.1 * dp)  # clamped


# (scene, dp, top of the still fluid [m], the box away from the walls and the free x-face)
SURFACES = {
    "2D": ("hydrostatic_tank_2d", 0.05, 0.9, [(0.3, 1.7)]),
    "3D": ("dambreak_3d", 0.05, 0.3, [(0.16, 0.24), (0.16, 0.51)]),
}


@pytest.mark.parametrize("case", SURFACES)
def test_advanced_shifts_only_along_the_free_surface(tmp_path, case):
    # still water at rest, disordered by 0.1 dp: the top layer is found as surface with the
    # normal up, the bulk as interior; the top layer is shifted along the surface only, the bulk
    # in any direction
    scene, dp, top_z, box = SURFACES[case]
    sc = load_scene(SCENES / f"{scene}.yaml", ["output.vtk=false", "physics.shifting.model=advanced"], dp=dp)
    r = Run(sc, tmp_path / "r")
    st, m = r.state, r.model
    up = m.dim - 1
    rng = np.random.default_rng(1)
    fluid = st.kind == FLUID
    st.pos[fluid, : m.dim] += rng.uniform(-0.1, 0.1, (fluid.sum(), m.dim)) * dp
    r.stepper.sync()
    work = shifting_advanced.advanced_work(len(st))
    shifting_advanced.advanced_shift(m.shifting, m.kernel, st, r.stepper.cells, work)
    gradc, normal, cls, touch, _ = work
    fluid = st.kind == FLUID
    inside = fluid.copy()
    for d, (lo, hi) in enumerate(box):
        inside &= (st.pos[:, d] > lo) & (st.pos[:, d] < hi)
    top = inside & (st.pos[:, up] > top_z - dp)
    deep = inside & (st.pos[:, up] < top_z - 3 * m.h)
    assert top.sum() >= 4 and deep.sum() >= 4
    assert (cls[top] == shifting_advanced.SURFACE).all() and (cls[deep] == shifting_advanced.INTERIOR).all()
    assert normal[top, up].min() > 0.9
    dr = st.aux["shift"]
    along_normal = np.abs(np.einsum("ij,ij->i", dr[top], normal[top]))
    along_surface = np.abs(dr[top, 0]).max()
    print(
        f"advanced {case}: surface shift along the normal {along_normal.max() / dp:.2e} dp, along the surface {along_surface / dp:.2e} dp"
    )
    assert along_normal.max() < 1e-12 * dp and along_surface > 1e-4 * dp
    assert np.abs(dr[deep, up]).max() > 1e-4 * dp  # inside it also shifts vertically
    assert np.abs(dr).max() <= 0.1 * dp + 1e-15


@pytest.mark.slow
@pytest.mark.parametrize("model", ["fickian", "advanced"])
def test_3d_dambreak_steps_with_shifting(tmp_path, model):
    s, st, mon = run_scene(
        tmp_path, "dambreak_3d", ["time.tmax=0.1", "time.output_interval=0.05", f"physics.shifting.model={model}"], dp=0.05
    )
    assert sum(s.excluded.values()) == 0 and np.isfinite(st.pos.values).all()
    assert float(mon.front.values[-1]) > 0.41  # the column has started to collapse


def test_ale_terms_vanish_without_a_shift(tmp_path):
    r = tg_run(tmp_path, ["physics.shifting.ale=true"])
    st = r.stepper
    st.sync()
    r.state.aux["shift"][:] = 0.0
    interact(r.state, st.cells, st.nfluid, r.model.pair_terms(shift=shifting.pair_term(r.model.shifting, r.state)), st.rates)
    assert np.abs(st.rates.shift_sums).max() == 0.0
    r.state.aux["shift"][:, 0] = 1e-5  # a uniform shift: the consistent div du is zero, the rest is the gradient
    interact(r.state, st.cells, st.nfluid, r.model.pair_terms(shift=shifting.pair_term(r.model.shifting, r.state)), st.rates)
    assert np.isfinite(st.rates.shift_sums).all() and np.abs(st.rates.shift_sums).max() > 0


def test_the_ale_terms_count_the_walls_share_of_the_kernel(tmp_path):
    # still water at uniform density on its lattice in the DBC tank, every fluid particle shifted
    # by the same du towards the floor: nothing is convected, so the ALE density rate must vanish
    # wherever the kernel is whole, next to the walls too. Summed over fluid neighbours alone it
    # is 2 rho du . G_a there (G_a = sum_b V_b F_ab r_ab over the fluid, cut by the wall); the
    # walls (du = 0) complete G_a, as DualSPHysics counts them. Both the pair loop's term
    # (advanced) and the pass after the shift (fickian) are checked.
    from sphcore.physics import shift_corrections

    for model in ("advanced", "fickian"):
        sets = ["output.vtk=false", f"physics.shifting.model={model}", "physics.shifting.ale=true"]
        sc = load_scene(SCENES / "hydrostatic_tank_2d.yaml", sets, dp=0.05)
        r = Run(sc, tmp_path / model)
        s, st, m = r.stepper, r.state, r.model
        s.sync()
        n = len(st)
        fluid = st.kind == FLUID
        st.rho[:], st.vel[:] = 1000.0, 0.0
        du = np.zeros((n, 3))
        du[fluid, 1] = -1e-4  # [m] a shift of the step, per unit dt
        if model == "advanced":
            st.aux["shift"][:] = du
            interact(st, s.cells, s.nfluid, m.pair_terms(shift=shifting.pair_term(m.shifting, st)), s.rates)
            rate = s.rates.shift_sums[:, 3]
        else:
            ace, rate = np.zeros((n, 3)), np.zeros(n)
            args = (st.pos, st.vel, st.rho, st.mass, st.kind, st.vel, np.zeros(n, bool), s.cells, du, ace, rate, 1.0)
            shift_corrections.correct_shift(as_any(m.kernel), *args, shift_corrections.FULL_ALE)
        whole = fluid & (st.pos[:, 1] < 0.9 - 2 * m.h)  # the kernel cut by the surface only above this
        at_walls = whole & ((st.pos[:, 1] < m.h) | (st.pos[:, 0] < m.h) | (st.pos[:, 0] > 2.0 - m.h))
        scale = 1000.0 * 1e-4 / sc.dp  # rho |du| / dp [kg/m^3 per unit dt]
        print(f"{model}: ALE density rate where the kernel is whole, at most {np.abs(rate[whole]).max() / scale:.1e} rho |du| / dp")
        assert at_walls.sum() > 20 and np.abs(rate[whole]).max() < 1e-9 * scale


def test_fickian_ale_pass_equals_the_pair_loop_ale_term(tmp_path):
    # the Fickian model's ALE terms come from one neighbour pass after its shift is known
    # (correct_shift, FULL_ALE); for the same shift they must be the advanced model's pair-loop
    # Ale sums (the same formula, summed in another loop): checked on the Taylor-Green lattice
    # with a random shift and a smooth velocity and density
    r = tg_run(tmp_path, ["physics.shifting.ale=true"])
    st = r.stepper
    st.sync()
    n = len(r.state)
    x, y = r.state.pos[:, 0], r.state.pos[:, 1]
    r.state.vel[:, 0], r.state.vel[:, 1] = np.sin(2 * np.pi * y), np.cos(2 * np.pi * x)
    r.state.rho[:] = 1000.0 * (1 + 0.01 * np.sin(2 * np.pi * (x + y)))
    dr = np.random.default_rng(2).uniform(-1e-3, 1e-3, (n, 3))
    dr[:, 2] = 0.0
    r.state.aux["shift"][:] = dr
    interact(r.state, st.cells, st.nfluid, r.model.pair_terms(shift=shifting.pair_term(r.model.shifting, r.state)), st.rates)
    ace, drho = np.zeros((n, 3)), np.zeros(n)
    s_ = r.state
    args = (s_.pos, s_.vel, s_.rho, s_.mass, s_.kind, s_.vel, np.zeros(n, bool), st.cells, dr, ace, drho, 1.0)
    shift_corrections.correct_shift(r.model.kernel, *args, shift_corrections.FULL_ALE)
    sums = st.rates.shift_sums
    assert np.abs(sums[:, 3]).max() > 0.1  # not trivially zero (0.24 here)
    assert np.abs(ace - sums[:, :3]).max() < 1e-9 * np.abs(sums[:, :3]).max()
    assert np.abs(drho - sums[:, 3]).max() < 1e-9 * np.abs(sums[:, 3]).max()
    # the volume correction is the continuity part alone
    ace[:], drho[:] = 0.0, 0.0
    shift_corrections.correct_shift(r.model.kernel, *args, shift_corrections.VOLUME)
    assert np.abs(ace).max() == 0.0 and np.abs(drho - sums[:, 3]).max() < 1e-9 * np.abs(sums[:, 3]).max()
    fick = tg_run(tmp_path, ["physics.shifting.model=fickian", "physics.shifting.ale=true"], "f")
    assert fick.model.shifting.ale and fick.model.term_names()["shifting"] == "fickian+ale"


def test_the_fickian_shift_lowers_the_kernel_sum_which_only_its_ale_term_carries(tmp_path):
    # docs/physics.md section 13: moving particle a by dr_a changes the kernel sums of a and its
    # neighbours by 2 dr_a . grad C_a in all (equal volumes), and the Fickian shift points down
    # grad C, so it lowers the total kernel sum; the bare continuity density does not follow it,
    # the ALE continuity term does (2 rho dr_a . G_a per particle at uniform density, G_a the
    # same pair sum as grad C_a). On the periodic Taylor-Green lattice jittered by 0.2 dp, at
    # rest at one density and moving at 1 m/s (the shift scales with |v|), one shift of about
    # 5e-4 dp: the total kernel sum must fall, by the ALE term's sum of drho / rho to first order
    # (measured: -0.05803 and -0.05810 over 2500 particles; without the term's rho_a (du_a - du_b)
    # part, which carries it all, the ALE sum is 0)
    r = tg_run(tmp_path, ["physics.shifting.model=fickian", "physics.shifting.free_surface_threshold=0", "initial.flow=null"])
    st, m = r.state, r.model
    fluid = st.kind == FLUID
    st.pos[fluid, :2] += np.random.default_rng(5).uniform(-0.2, 0.2, (fluid.sum(), 2)) * m.dp
    st.rho[:], st.vel[:] = 1000.0, [1.0, 0.0, 0.0]
    s = sums_of(r)
    n = len(st)
    dr = np.zeros((n, 3))
    shifting.fickian_shift(m.shifting, 1e-4, n, st.kind, st.vel, s, dr)
    ace, drho = np.zeros((n, 3)), np.zeros(n)
    args = (st.pos, st.vel, st.rho, st.mass, st.kind, st.vel, np.zeros(n, bool), r.stepper.cells, dr, ace, drho, 1.0)
    shift_corrections.correct_shift(as_any(m.kernel), *args, shift_corrections.FULL_ALE)
    phi0 = spread(m, st.pos, st.rho, st.mass, st.kind)[1].sum()
    phi1 = spread(m, st.pos + dr, st.rho, st.mass, st.kind)[1].sum()
    carried = (drho / st.rho)[fluid].sum()
    print(
        f"Fickian shift of {np.abs(dr).max() / m.dp:.1e} dp at most: total kernel sum {phi1 - phi0:.4e}, "
        f"the ALE continuity term {carried:.4e} (over {fluid.sum()} particles)"
    )
    assert phi1 - phi0 < -0.01  # the sums are of 2500 values near 1: round-off is 1e-12
    assert carried == pytest.approx(phi1 - phi0, rel=0.005)


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("physics.shifting.ale", "true", "needs a shifting model"),
        ("physics.shifting.hold_volume", "true", "needs a shifting model"),
        ("physics.shifting.free_surface_threshold", "2.0", "not below 2"),
        ("physics.shifting.coefficient", "2.0", "coefficient"),
        ("physics.shifting.model", "lagrangian", "model"),
        ("physics.shifting.correction", "taylor", "twice"),
        ("physics.shifting.correction", "volume", "twice"),
    ],
)
def test_bad_shifting_options_are_refused(key, value, words):
    model = "none" if key.endswith(("ale", "hold_volume")) else "advanced"
    ale = ["physics.shifting.ale=true"] if key.endswith("correction") else []
    with pytest.raises(SceneError) as e:
        load_scene(SCENES / "taylor_green_2d.yaml", [f"physics.shifting.model={model}", *ale, f"{key}={value}"])
    assert "physics.shifting" in str(e.value) and words in str(e.value)


def test_held_volume_is_refused_with_open_boundaries():
    with pytest.raises(SceneError) as e:
        load_scene(SCENES / "poiseuille_open_2d.yaml", ["physics.shifting.model=fickian", "physics.shifting.hold_volume=true"])
    assert "physics.shifting.hold_volume" in str(e.value) and "open boundaries" in str(e.value)


def test_hold_volume_removes_the_net_volume_rate_and_nothing_else():
    # random densities and rates of fluid and wall particles: afterwards the fluid's volume rate
    # -sum m drho / rho^2 is zero, the change of each fluid rate is one factor times its rho,
    # and the walls' rates are untouched
    rng = np.random.default_rng(4)
    n = 200
    kind = np.where(rng.random(n) < 0.8, FLUID, 0).astype(np.int32)
    rho = rng.uniform(990.0, 1010.0, n)
    mass = rng.uniform(0.09, 0.11, n)
    drho = rng.normal(50.0, 20.0, n)
    held = drho.copy()
    shift_corrections.hold_volume(n, kind, rho, mass, held)
    fl = kind == FLUID
    assert abs((mass * held / rho**2)[fl].sum()) < 1e-12 * np.abs(mass * drho / rho**2)[fl].sum()
    k = (drho - held)[fl] / rho[fl]
    assert np.ptp(k) < 1e-12 * abs(k.mean()) and abs(k.mean()) > 1e-3
    assert (held[~fl] == drho[~fl]).all()


def test_held_volume_stays_while_the_shift_lets_it_drift(tmp_path):
    # the periodic Taylor-Green vortex at L/25 with Fickian shifting, 0.5 L/U: the fluid volume
    # sum m/rho of every snapshot against the first, with and without hold_volume. Measured: 2.8e-2
    # free, 1.4e-9 held (what is left is the time integration's second order and round-off)
    drift = {}
    for hold in ("false", "true"):
        over = ["physics.shifting.model=fickian", f"physics.shifting.hold_volume={hold}", "time.tmax=0.5", "time.output_interval=0.05"]
        run = Run(load_scene(SCENES / "taylor_green_2d.yaml", [*TG, *over], 0.04), tmp_path / hold)
        run.run()
        st = xr.open_dataset(tmp_path / hold / "state.nc")
        vol = (st.mass.values / st.rho.values).sum(1)
        drift[hold] = float(np.abs(vol / vol[0] - 1).max())
    print(f"Taylor-Green L/25, Fickian, 0.5 L/U: fluid volume drift {drift['false']:.2e} free, {drift['true']:.2e} held")
    assert drift["false"] > 1e-3 and drift["true"] < 1e-8


def tg_errors(mon):
    """Largest relative errors of max|u| and of the kinetic energy against the analytic decay."""
    t = mon.time.values
    b = decay_rate(0.01, 1.0)
    eu = np.abs(mon.max_speed.values / np.exp(b * t) - 1).max()
    ek = np.abs(mon.kinetic_energy.values / mon.kinetic_energy.values[0] / np.exp(2 * b * t) - 1).max()
    return eu, ek


def taylor_green_figures(tmp_path, runs, record=None):
    """Per named run of the Taylor-Green scene (its overrides): the max|u| and KE errors, the
    spread and minimum of the nearest-neighbour distance [dp] and the net momentum over sum m|v|
    at the end. `record` (the case's figures) records the errors and the spread of each run."""
    ref = reference("taylor_green_2d_decay.csv")
    assert ref["umax_over_U_Re100"][8] == pytest.approx(math.exp(decay_rate(0.01, 1.0) * 2.0), rel=1e-5)
    figures = {}
    for name, over in runs.items():
        sc = load_scene(SCENES / "taylor_green_2d.yaml", [*TG, *over])
        run = Run(sc, tmp_path / name)
        s = run.run()
        mon = xr.open_dataset(tmp_path / name / "monitors.nc")
        st = run.state
        near, phi, _ = spread(run.model, st.pos, st.rho, st.mass, st.kind)
        p = st.mass[st.kind == FLUID, None] * st.vel[st.kind == FLUID]
        figures[name] = (*tg_errors(mon), near.std(), near.min(), np.abs(p.sum(0)).max() / np.abs(p).sum())
        print(
            f"Taylor-Green Re 100, L/dp 50, {name}: max|u| error {figures[name][0]:.4f}, KE error {figures[name][1]:.4f}; "
            f"nearest-neighbour distance spread {near.std():.3f} dp (min {near.min():.3f}); "
            f"net momentum {figures[name][4]:.1e} of sum m|v|; {s.steps} steps"
        )
        if record is not None:
            what = f"Taylor-Green Re 100, L/dp 50, 2 L/U, shifting {name}"
            # a change in the order of the pair loop's sums moved the shifted vortex's errors by up
            # to 3.9e-3 and its spread by 1.7e-3 dp (rounding grown over the run: bench/README.md,
            # accuracy kept); the unshifted vortex, which falls apart, by 9.7e-3 and 3.0e-3 dp
            tol, tol_dp = (2e-2, 5e-3) if name == "none" else (5e-3, 3e-3)
            record.check(f"{name}_umax_error", figures[name][0], tol=tol, what=f"{what}: largest max|u| error against exp(bt)")
            record.check(f"{name}_ke_error", figures[name][1], tol=tol, what=f"{what}: largest kinetic energy error against exp(2bt)")
            record.check(f"{name}_spread_dp", near.std(), tol=tol_dp, unit="dp", what=f"{what}: spread of the nearest-neighbour distance")
        assert sum(s.excluded.values()) == 0
        assert (st.status[st.kind == FLUID] == 0).sum() == 2500  # every particle, so all the mass, stays in the run
    return figures


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
def test_taylor_green_decays_at_the_analytic_rate_with_shifting(tmp_path, figures):
    # Re = 100, L/dp = 50, t U/L = 0..2 (max|u| falls to 0.21 U): the gates are on the shifted run
    figures = taylor_green_figures(tmp_path, {"advanced": [], "none": ["physics.shifting.model=none"]}, figures("taylor_green"))
    eu, ek, spread_dp, nearest, momentum = figures["advanced"]
    assert eu < 0.02 and ek < 0.04
    # shifting keeps the particles evenly spread (measured: spread 0.051 dp against 0.099 dp,
    # closest pair 0.76 dp against 0.53 dp); errors measured 1.14% / 1.97% at the scene's A = -0.4
    assert spread_dp < 0.6 * figures["none"][2] and nearest > 0.7 > figures["none"][3]
    assert momentum < 1e-10  # no ALE: shifting moves particles, not momentum
    assert figures["none"][0] > 0.2  # without shifting the vortex falls apart (a test that can fail)


@pytest.mark.slow
def test_taylor_green_with_the_ale_terms(tmp_path, figures):
    figures = taylor_green_figures(tmp_path, {"advanced+ale": ["physics.shifting.ale=true"]}, figures("taylor_green"))
    # the ALE terms are not antisymmetric in a and b: they change the momentum by their own order
    # (measured 8.0e-5 of sum m|v| after 2 L/U at A = -0.4, against 4.5e-17 without them), and
    # the vortex decays within 4% / 5% (measured 2.92% / 3.39%)
    assert figures["advanced+ale"][4] < 2e-4 and figures["advanced+ale"][0] < 0.04 and figures["advanced+ale"][1] < 0.05


@pytest.mark.slow  # both models: moved out of the default suite to keep it under 15 minutes
@pytest.mark.parametrize("model", ["fickian", "advanced"])
def test_still_water_stays_still_with_shifting(shared_runs, model, figures):
    # the DBC tank of test_validation (20 layers, 5 sqrt(H/g)) with and without shifting
    dp = 0.045
    runs = {m: still_tank(shared_runs, [f"physics.shifting.model={m}"] if m != "none" else []) for m in ("none", model)}
    late_figures = {}
    for m, (s, st, mon) in runs.items():
        late = mon.time.values > mon.time.values[-1] - 0.3
        fluid = st.kind.values == FLUID
        top = float(np.sort(st.pos.values[-1, fluid, 1])[-40:].mean())  # the top layer of the 2 m wide tank
        late_figures[m] = (float(mon.kinetic_energy.values[late].mean()), top, float(mon.eta_mid.values[late].mean()))
        assert sum(s.excluded.values()) == 0
    (ke0, top0, eta0), (ke, top, eta) = late_figures["none"], late_figures[model]
    print(
        f"still water, {model} shifting: late KE {ke:.3e} J/m against {ke0:.3e} unshifted ({ke / ke0:.2f} x); "
        f"top layer {(top - top0) / dp:+.4f} dp and surface gauge {(eta - eta0) / dp:+.4f} dp from the unshifted run"
    )
    fig = figures("hydrostatic_tank")
    fig.check(
        f"shifting_{model}_ke_over_unshifted",
        ke / ke0,
        tol=0.02,
        what=f"DBC tank, {model} shifting: late kinetic energy over the unshifted run's",
        gate="< 1.3",
    )
    fig.check(
        f"shifting_{model}_top_dp",
        (top - top0) / dp,
        tol=2e-3,
        unit="dp",
        what=f"DBC tank, {model} shifting: top layer against the unshifted run",
        gate="< 0.1 dp",
    )
    assert ke < 1.3 * ke0  # measured 1.00 x (fickian), 0.96 x (advanced)
    assert abs(top - top0) < 0.1 * dp and abs(eta - eta0) < 0.1 * dp


@pytest.mark.slow
@pytest.mark.parametrize("model", ["fickian", "advanced"])
def test_dambreak_front_with_shifting(tmp_path, model, figures):
    # the gate of test_dbc.test_dambreak_front at dp 0.04, with shifting on
    s, st, mon = run_scene(
        tmp_path, "dambreak_2d", ["time.tmax=0.75", "time.output_interval=0.005", f"physics.shifting.model={model}"], dp=0.04
    )
    err = martin_moyce_error(mon.time.values, mon.front.values)
    print(f"dam break dp = 0.04, {model} shifting: front error {err:.3f} (best time shift up to T = 0.2)")
    figures("dam_break").check(
        f"martin_moyce_front_dp0.04_{model}",
        err,
        tol=5e-3,
        what=f"Martin & Moyce front, RMS of x/a, dp 0.04, {model} shifting",
        gate="< 0.10",
    )
    assert err < 0.10
    assert sum(s.excluded.values()) == 0


@pytest.mark.slow
def test_a_shift_swells_a_dam_breaks_water_and_its_ale_terms_cut_that(tmp_path, figures):
    # dambreak_2d at dp 0.04 for 4 s (the surge hits the far wall near 1.2 s and the water churns
    # after): the free surface pins the density as an outlet does, so a shift's drift (docs/physics.md
    # section 13) shows as water that takes more room than its volume m/rho. Measured: the median
    # kernel sum at 4 s against the unshifted run's, each model bare and with ale: true: 0.870 and
    # 0.962 (Fickian), 0.699 and 0.911 (advanced); at dp 0.02 bare Fickian 0.88, advanced 0.72,
    # Fickian + ALE 0.97. The ALE terms must leave at most 0.4 of the bare shift's deficit (they
    # leave 0.29 and 0.30)
    ratio, unshifted = {}, None
    for name in ("none", "fickian", "fickian_ale", "advanced", "advanced_ale"):
        model, ale = name.split("_")[0], name.endswith("_ale")
        over = ["time.tmax=4.0", "time.output_interval=1.0", f"physics.shifting.model={model}", f"physics.shifting.ale={str(ale).lower()}"]
        run, _, st, _ = scene_run(tmp_path, "dambreak_2d", over, dp=0.04, name=name)
        (phi,) = median_kernel_sums(run.model, st.pos.values[-1], st.rho.values[-1], st.mass.values, st.kind.values, st.status.values[-1])
        unshifted = phi if name == "none" else unshifted
        ratio[name] = phi / unshifted
    print("dam break dp 0.04 at 4 s, median kernel sum over the unshifted run's " + ", ".join(f"{k} {v:.4f}" for k, v in ratio.items()))
    fig = figures("dam_break")
    for k in ("fickian", "fickian_ale", "advanced", "advanced_ale"):
        fig.check(
            f"kernel_sum_4s_dp0.04_{k}",
            ratio[k],
            tol=0.01,
            what=f"dam break dp 0.04, {k.replace('_ale', ' + ALE')} shifting: the water's median kernel sum at 4 s over unshifted",
            gate="1 - it < 0.4 (1 - the bare shift's)" if k.endswith("_ale") else "",
        )
    for model in ("fickian", "advanced"):
        assert 1 - ratio[f"{model}_ale"] < 0.4 * (1 - ratio[model]), ratio


def wake_box(st, box=((0.3, 0.5), (0.1, 0.3))):
    """Mean transverse velocity [m/s] of the fluid in the box behind the cylinder at each output,
    and the mean streamwise speed of all fluid."""
    fl = st.kind.values == FLUID
    p, v = st.pos.values[:, fl], st.vel.values[:, fl]
    inside = (p[..., 0] > box[0][0]) & (p[..., 0] < box[0][1]) & (p[..., 1] > box[1][0]) & (p[..., 1] < box[1][1])
    return (v[..., 1] * inside).sum(1) / inside.sum(1), v[..., 0].mean(1)


def worst_disorder(run, st, t0, x_range=(-np.inf, np.inf)):
    """Over the snapshots from t0 [s] on, of the fluid with x in x_range [m]: the smallest kernel
    sum against the snapshot's median, where it lies (x, y) [m], and the closest pair [dp]."""
    worst = (np.inf, None, np.inf)
    for k in np.flatnonzero(st.time.values >= t0 - 1e-9):
        near, phi, where = spread(run.model, st.pos.values[k], st.rho.values[k], st.mass.values, st.kind.values, st.status.values[k])
        keep = (where[:, 0] > x_range[0]) & (where[:, 0] < x_range[1])
        near, phi, where = near[keep], phi[keep], where[keep]
        ratio = float(phi.min() / np.median(phi))
        worst = (min(worst[0], ratio), where[np.argmin(phi), :2] if ratio < worst[0] else worst[1], min(worst[2], float(near.min())))
    return worst


@pytest.mark.slow
def test_cylinder_wake_stays_free_of_voids_with_shifting(tmp_path, figures):
    # cylinder_wake_2d (Re ~ 100 on D and the mean speed, D/dp = 10) with its Fickian shifting and
    # held fluid volume for its full 50 D/U, and for 25 D/U unshifted and with the volume free.
    # After 20 D/U: the smallest kernel sum of the fluid against its median (a void) and the
    # closest pair of particles (clustering); from 10 D/U (the short runs) or 20 D/U on, the
    # wake's frequency from the mean transverse velocity behind the cylinder; and the mean
    # density, which the shift lets drift up in this closed channel when the volume is free
    D, nu = 0.1, 1.0e-3
    figures, figures_of = {}, figures
    runs = (
        ("fickian", [], 5.0),
        ("none", ["physics.shifting.model=none", "physics.shifting.hold_volume=false"], 2.5),
        ("free", ["physics.shifting.hold_volume=false"], 2.5),
    )
    for model, over, tmax in runs:
        sc = load_scene(SCENES / "cylinder_wake_2d.yaml", [*TG, *over, f"time.tmax={tmax}", "time.output_interval=0.02"])
        run = Run(sc, tmp_path / model)
        s = run.run()
        assert sum(s.excluded.values()) == 0
        st = xr.open_dataset(tmp_path / model / "state.nc")
        rho = xr.open_dataset(tmp_path / model / "monitors.nc").mean_density.values
        t = st.time.values
        worst = worst_disorder(run, st, 20 * D / 1.0)
        vy, U = wake_box(st)
        late = t > (1.0 if tmax < 5 else 2.0)
        x = vy[late] - vy[late].mean()
        spec = np.abs(np.fft.rfft(x * np.hanning(len(x))))
        f = np.fft.rfftfreq(len(x), t[1] - t[0])
        j = int(np.argmax(spec[1:])) + 1
        Re = float(U[late].mean()) * D / nu
        figures[model] = (*worst, x.std(), f[j] * D / U[late].mean(), spec[j] / np.median(spec[1:]), rho[-1] / rho[0] - 1, Re)
        print(
            f"cylinder wake, {model}, {tmax} s: Re {Re:.0f}; after 20 D/U kernel sum down to {worst[0]:.3f} of the median at "
            f"{np.round(worst[1], 3).tolist()} m (cylinder at [0.2, 0.2]), closest pair {worst[2]:.2f} dp; "
            f"wake v std {x.std():.3f} m/s, peak {f[j]:.2f} Hz: St {figures[model][4]:.3f} "
            f"(peak {figures[model][5]:.0f} x the median of the spectrum); mean density {100 * figures[model][6]:+.2f}%"
        )
    # measured: fickian (5 s) Re 119, kernel sum 0.917, closest pair 0.52 dp, v std 0.110 m/s, St 0.277
    # (peak 90 x), density +0.00%; none (the same background pressure) Re 115, 0.945, 0.50 dp,
    # 0.021 m/s, St 0.17 (8 x), -0.06%; free Re 96, 0.974, 0.72 dp, 0.013 m/s (4 x), +3.01%
    fick, none, free = figures["fickian"], figures["none"], figures["free"]
    record = figures_of("cylinder_wake")
    for model, f in figures.items():
        what = f"cylinder wake D/dp 10, shifting {model}"
        record.check(
            f"{model}_kernel_sum_min",
            f[0],
            tol=0.01,
            what=f"{what}: smallest kernel sum over the median after 20 D/U",
            gate="> 0.8" if model == "fickian" else "",
        )
        record.check(
            f"{model}_closest_pair_dp",
            f[2],
            tol=0.02,
            unit="dp",
            what=f"{what}: closest pair",
            gate="> 0.3 dp" if model == "fickian" else "",
        )
        record.check(
            f"{model}_strouhal", f[4], tol=0.01, what=f"{what}: Strouhal number of the wake", gate="0.2..0.35" if model == "fickian" else ""
        )
        record.check(f"{model}_density_drift", f[6], tol=2e-3, what=f"{what}: mean density drift over the run")
    assert 70 < fick[7] < 140 and 70 < none[7] < 140
    assert fick[0] > 0.8 and fick[2] > 0.3  # no void, no pairs over the whole run
    assert fick[3] > 0.05 and fick[5] > 8 and 0.2 < fick[4] < 0.35  # the wake sheds (Schafer-Turek 2D-2: St 0.30)
    assert abs(fick[6]) < 1e-6 and free[6] > 0.02  # the held volume keeps the mean density, the free one drifts
    assert free[3] < 0.5 * fick[3] and free[7] < fick[7] - 10  # and the drifting flow slows and hardly sheds


@pytest.mark.slow
def test_schafer_turek_2d2_wake_sheds_with_shifting(tmp_path, figures):
    # the open-boundary wake: cylinder_schafer_turek_2d2 (Re = 100, D/dp = 10, Fickian shifting with
    # its ALE terms) for 60 D/U. After 20 D/U no interior fluid point (0.05 m off the openings) has a
    # kernel sum below 0.8 of the median; at 6 s the wake's median kernel sum is within 2% of the
    # inflow's (the shift without ALE: 0.93, the fluid thinned by the spread at a pinned density);
    # and the wake sheds near the benchmark's St = 0.295..0.305 (Schafer & Turek 1996) in the
    # transverse velocity behind the cylinder (the median period between its upward crossings over
    # 2..6 s). Measured without ALE: kernel sum down to 0.859, closest pair 0.35 dp; St 0.317, wake
    # v std 0.18 m/s, C_D mean 2.29 (unshifted: 0.843, 0.19 dp, St 0.294, C_D 2.37)
    D, U = 0.1, 1.0
    sc = load_scene(SCENES / "cylinder_schafer_turek_2d2.yaml", TG)
    run = Run(sc, tmp_path / "st2")
    s = run.run()
    assert sum(s.excluded.values()) == 0
    st = xr.open_dataset(tmp_path / "st2" / "state.nc")
    worst, _, closest = worst_disorder(run, st, 20 * D / U, x_range=(0.05, 2.15))
    thin = wake_thinning(run.model, st)
    mon = xr.open_dataset(tmp_path / "st2" / "monitors.nc")
    t, v = mon.time.values, mon.v_wake_y.values
    late = t > 20 * D / U
    St = D / (U * oscillation_period(t[late], v[late]))
    cd = 2.0 * mon.drag_relative_x.values[late] / (1000.0 * U**2 * D)  # rho0 = 1000
    print(
        f"Schafer-Turek 2D-2, Fickian shifting with ALE, D/dp = 10: after 20 D/U kernel sum down to {worst:.3f} of the median, "
        f"closest pair {closest:.2f} dp, the wake's over the inflow's {thin:.4f} at 6 s; wake v std {v[late].std():.3f} m/s, "
        f"St {St:.3f}; C_D mean {cd.mean():.2f} (benchmark about 3.2)"
    )
    fig = figures("schafer_turek")
    fig.check(
        "2d2_strouhal_dp10_fickian",
        St,
        tol=0.005,
        what="2D-2 (Re 100), D/dp 10, Fickian shifting with ALE: Strouhal number (benchmark 0.295..0.305)",
        gate="within 15% of 0.30",
    )
    fig.check(
        "2d2_kernel_sum_min_dp10_fickian",
        worst,
        tol=0.01,
        what="2D-2, D/dp 10, Fickian with ALE: smallest interior kernel sum over the median after 20 D/U",
        gate="> 0.8",
    )
    fig.check(
        "2d2_cd_mean_dp10_fickian",
        cd.mean(),
        tol=0.02,
        what="2D-2, D/dp 10, Fickian with ALE: mean C_D relative to the reference pressure (benchmark 3.22..3.24)",
    )
    fig.check(
        "2d2_thinning_dp10",
        thin,
        tol=0.005,
        what="2D-2, D/dp 10: median kernel sum of the wake over the inflow's at 6 s",
        gate="> 0.98",
    )
    assert worst > 0.8 and thin > 0.98, (worst, thin)
    assert v[late].std() > 0.05 and abs(St / 0.30 - 1) < 0.15


@pytest.mark.slow
def test_shifting_restores_a_disordered_poiseuille_flow(tmp_path):
    # start-up Poiseuille (mDBC slip 2, L/40) with its fluid drawn 0.2 dp out of place: without
    # shifting the disorder lowers the friction and the centreline runs fast; advanced shifting
    # brings it back to the ordered lattice's value (measured at t = 0.8 s: +2.7%, +1.7% Fickian,
    # +0.01% advanced against the ordered run)
    def centreline(model, jitter):
        over = ["time.output_interval=0.0225", "boundary.default.method=mdbc", "boundary.default.slip=2", "time.tmax=0.8"]
        sc = load_scene(SCENES / "poiseuille_2d.yaml", [*TG, *over, f"physics.shifting.model={model}"])
        run = Run(sc, tmp_path / f"{model}-{jitter}")
        fluid = run.state.kind == FLUID
        run.state.pos[fluid, :2] += np.random.default_rng(3).uniform(-jitter, jitter, (fluid.sum(), 2)) * sc.dp
        run.run()
        mon = xr.open_dataset(tmp_path / f"{model}-{jitter}" / "monitors.nc")
        return float(np.interp(0.8, mon.time.values, mon.u_centre_x.values))

    ordered = centreline("none", 0.0)
    err = {m: centreline(m, 0.2) / ordered - 1 for m in ("none", "fickian", "advanced")}
    print("disordered Poiseuille, centreline at t = 0.8 s against the ordered run: " + ", ".join(f"{m} {e:+.4f}" for m, e in err.items()))
    assert err["none"] > 0.02 and abs(err["advanced"]) < 0.01 and abs(err["fickian"]) < err["none"]
