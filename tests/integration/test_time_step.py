"""Time stepping: the symplectic step size follows DualSPHysics (the smaller dt of the previous
predictor and corrector), the predictor enforces the density limits, a free-falling block keeps
its momentum exactly, and the thread count does not change a bit."""

import math
import subprocess
import sys

import numpy as np
import xarray as xr

import sphcore.run.stepper as stepper
from sphcore.config.scene import load_scene, scene_from_dict
from sphcore.core.codes import FLUID, OUT_RHO
from sphcore.core.integrators import Limits, symplectic_predict
from sphcore.core.passes import deal_rows
from sphcore.physics.forces import Rates, pair_loop
from sphcore.run.loop import Run

from ..conftest import SCENES

SHORT = ["output.vtk=false", "time.tmax=0.01", "time.output_interval=0.005"]


def test_symplectic_uses_the_smaller_dt_of_the_previous_predictor_and_corrector(tmp_path, monkeypatch):
    computed, used = [], []

    def recording_dt(*args):
        dt = solver_dt(*args)
        computed.append(dt)
        return dt

    def recording_predict(dt, *args):
        used.append(dt)
        return predict(dt, *args)

    solver_dt, predict = stepper.cfl_dt, stepper.symplectic_predict
    monkeypatch.setattr(stepper, "cfl_dt", recording_dt)
    monkeypatch.setattr(stepper, "symplectic_predict", recording_predict)
    sc = load_scene(SCENES / "dambreak_2d.yaml", SHORT, dp=0.05)
    run = Run(sc, tmp_path / "r")
    run.run()
    assert len(computed) == 2 * len(used) and len(used) > 10
    assert used[0] == computed[0]  # the first step: the dt of its own forces
    want = [max(min(computed[2 * k - 2], computed[2 * k - 1]), run.model.dt_min) for k in range(1, len(used))]
    assert used[1:] == want
    # the corrector's dt is the smaller one in some steps (the flow accelerates)
    assert sum(computed[2 * k + 1] < computed[2 * k] for k in range(len(used))) > 0


def test_the_predictor_excludes_a_density_out_of_limits():
    n = 2
    pos, vel = np.zeros((n, 3)), np.full((n, 3), 0.5)
    rho = np.array([1000.0, 1299.0])
    drho = np.array([10.0, 1e5])  # the second one reaches 1299 + 0.5 * 1e-3 * 1e5 = 1349
    status = np.zeros(n, np.int32)
    lim = Limits(np.array([0.0, -9.81, 0.0]), np.full(3, -1.0), np.full(3, 1.0), np.zeros(3), 1000.0, 700.0, 1300.0, 1.0)
    symplectic_predict(
        1e-3,
        n,
        pos,
        vel,
        rho,
        np.full(n, FLUID, np.int32),
        status,
        np.zeros((n, 3)),
        drho,
        lim,
        np.zeros((n, 3)),
        np.zeros((n, 3)),
        np.zeros(n),
        None,
    )
    assert status.tolist() == [0, OUT_RHO]
    assert np.all(vel[1] == 0.0) and np.all(pos[1] == 0.0)  # excluded where it stood
    assert math.isclose(vel[0, 1], 0.5 - 0.5e-3 * 9.81, rel_tol=1e-15)


def falling_block(integrator, extra=()):
    """A 0.4 m x 0.4 m fluid block (dp 0.02) at rest in an empty box, falling freely (no walls)."""
    return scene_from_dict(
        {
            "name": "falling_block",
            "dim": 2,
            "dp": 0.02,
            "domain": {"min": [-1.0, -2.0], "max": [1.0, 1.0]},
            "fluid": {"c0": 20.0},
            "geometry": [{"type": "box", "role": "fluid", "mk": 0, "min": [-0.2, 0.0], "max": [0.2, 0.4]}],
            "initial": {"density": "uniform"},
            "time": {"tmax": 0.2, "output_interval": 0.05, "integrator": integrator},
            "output": {"vtk": False},
            **dict(extra),
        },
        source="falling_block",
    )


def centre_of_mass_error(tmp_path, scene, name):
    Run(scene, tmp_path / name).run()
    st = xr.open_dataset(tmp_path / name / "state.nc")
    assert (st.status.values == 0).all()
    m = st.mass.values
    y = (st.pos.values[:, :, 1] * m).sum(1) / m.sum()
    t = st.time.values
    return np.abs(y - (y[0] - 0.5 * 9.81 * t**2)).max() / abs(0.5 * 9.81 * t[-1] ** 2)


def test_free_fall_keeps_the_centre_of_mass_on_its_parabola(tmp_path):
    # internal forces are antisymmetric pairs and the symplectic update is exact for a uniform
    # acceleration: the centre of mass falls as y0 - g t^2 / 2. (Verlet's v^{n+1} = v^{n-1} +
    # 2 dt_n a^n is not, with a variable dt, as in DualSPHysics; its pair forces are checked
    # for antisymmetry in test_term_matrix.py.)
    err = centre_of_mass_error(tmp_path, falling_block("symplectic"), "symplectic")
    print(f"symplectic: centre of mass off the parabola by {err:.2e} of the fall")
    assert err < 1e-9


CHILD = """
import sys
from sphcore.core.jit import set_threads
set_threads(int(sys.argv[3]))
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run
sc = load_scene(sys.argv[1], ["output.vtk=false", "time.tmax=0.05", "time.output_interval=0.025",
                              "boundary.default.method=mdbc", "boundary.default.slip=2",
                              "boundary.default.no_penetration=true"], dp=0.05)
Run(sc, sys.argv[2]).run()
"""


def test_one_and_two_threads_give_the_same_bits(tmp_path):
    # the pair loop's passes write to disjoint particles (core/passes.py) and the other loops
    # gather per particle: the thread count cannot change the order of any sum
    for k in (1, 2):
        r = subprocess.run(
            [sys.executable, "-c", CHILD, str(SCENES / "dambreak_2d.yaml"), str(tmp_path / f"t{k}"), str(k)], capture_output=True, text=True
        )
        assert r.returncode == 0, r.stderr
    a, b = (xr.open_dataset(tmp_path / f"t{k}" / "state.nc") for k in (1, 2))
    for v in ("pos", "vel", "rho", "p"):
        assert np.array_equal(a[v].values, b[v].values), v


def test_the_pair_loop_gives_the_same_bits_however_a_pass_is_dealt_out(tmp_path):
    """The rows of a pass of the pair loop write to disjoint particles (core/passes.py), so
    dealing them out to 1, 3 or 8 tasks (the order in which a thread meets them, core/passes.py
    deal_rows), or in the order of the rows, leaves every rate bit for bit: CHILD's scene after
    0.05 s (mDBC slip 2 with no-penetration)."""
    sets = ["output.vtk=false", "time.tmax=0.05", "time.output_interval=0.05", "boundary.default.method=mdbc", "boundary.default.slip=2"]
    sc = load_scene(SCENES / "dambreak_2d.yaml", [*sets, "boundary.default.no_penetration=true"], dp=0.05)
    run = Run(sc, tmp_path / "r")
    run.run()
    s, st = run.stepper, run.state
    s.sync()
    walls = s.walls.term(st)
    terms, n = run.model.pair_terms(walls, None), len(st.rho)
    out = []
    c = s.cells
    deals = [deal_rows(c.rows, c.passes, c.start, s.nfluid, tasks) for tasks in (1, 3, 8)]
    deals.append((np.arange(c.rows.shape[0]), c.passes))  # one task per pass, its rows in order
    for order, bounds in deals:
        rates = Rates(np.zeros((n, 3)), np.zeros(n), np.zeros(n), np.full((n, 3), np.nan), None)
        pair_loop(st.pos, st.vel, st.rho, 1.0 / st.rho, st.p, st.mass, st.kind, c, s.nfluid, order, bounds, *terms, *rates)
        out.append(rates)
    assert np.abs(out[0].ace).max() > 0.0 and np.abs(out[0].drho).max() > 0.0
    for other in out[1:]:
        for a, b in zip(out[0], other):
            if a is not None:
                assert np.array_equal(a, b, equal_nan=True)


def test_advance_works_without_run_and_timers_do_not_overlap(tmp_path):
    # one step by hand (no run loop), then a short mDBC run whose per-term timers add up to at
    # most the loop's wall time: the ghost update (mdbc) is no longer inside `forces`
    sc = load_scene(SCENES / "dambreak_2d.yaml", [*SHORT, "boundary.default.method=mdbc", "boundary.default.slip=2"], dp=0.05)
    run = Run(sc, tmp_path / "r")
    run.stepper.advance()
    assert run.stepper.step == 1 and run.stepper.t > 0 and not run.stepper.timers  # untimed, as the compiling first step of a run
    s = Run(sc, tmp_path / "s").run()
    assert {"neighbours", "mdbc", "forces", "dt", "integration"} <= set(s.timers)
    assert sum(s.timers.values()) <= s.wall_s - s.startup_s
