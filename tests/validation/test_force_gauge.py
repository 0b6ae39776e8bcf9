"""The force gauge (run/force_gauge.py): still water in a tank pushes on it with its weight."""

import pytest

from ..conftest import run_scene


@pytest.mark.parametrize("walls", [pytest.param("dbc", marks=pytest.mark.slow), "mdbc"])
def test_still_water_pushes_on_its_tank_with_its_weight(tmp_path, walls):
    cond = "{method: mdbc, slip: 1}" if walls == "mdbc" else "{method: dbc}"
    _, st, mon = run_scene(
        tmp_path, "hydrostatic_tank_2d", ["time.tmax=1.0", "gauges=[{name: tank, type: force, mk: [0]}]", f"boundary.default={cond}"],
        dp=0.05,
    )  # fmt: skip
    fluid = st.kind.values == 0
    weight = float(st.mass.values[fluid].sum()) * 9.81  # [N/m]
    late = mon.time.values >= 0.5
    fx, fy = mon.tank_x.values[late].mean(), mon.tank_y.values[late].mean()
    # the pair forces are equal and opposite, so at rest the tank carries the fluid's weight
    # (measured: -0.9998 / -1.0007 of it, DBC / mDBC slip 1, dp 0.05); the side walls' pushes cancel
    print(f"{walls}: F_y / weight {fy / weight:.4f}, F_x / weight {fx / weight:.2e}")
    assert abs(fy / -weight - 1) < 0.002
    assert abs(fx) < 1e-3 * weight


def tank_after_steps(*sets):
    """The hydrostatic tank at dp 0.05 (DBC) stepped 20 times, sorted: (stepper, state, model)."""
    from sphcore.config.scene import load_scene
    from sphcore.prepare.model import fresh_state
    from sphcore.run.stepper import make_stepper

    from ..conftest import SCENES

    sc = load_scene(SCENES / "hydrostatic_tank_2d.yaml", ["output.vtk=false", *sets], dp=0.05)
    st = fresh_state(sc)
    s = make_stepper(sc, st)
    for _ in range(20):
        s.advance()
    s.sync()
    return s, st, s.model


def gauge(s, st, m, reference_pressure=None, mk=(0,)):
    from sphcore.run.monitors import gauge_values

    g = {"name": "f", "type": "force", "mk": list(mk), "reference_pressure": reference_pressure}
    return gauge_values(g, st, s.cells, m)


def test_the_gauge_is_the_force_the_run_applies():
    # the tank's walls are the only boundary: the pair loop's accelerations of the fluid sum to
    # minus the force on them (fluid-fluid pairs cancel), pressure, tensile and viscous terms alike,
    # with a 500 Pa background and the cubic kernel's tensile correction in the run
    import numpy as np

    from sphcore.physics.forces import interact

    s, st, m = tank_after_steps("initial.pressure=500.0", "sph.kernel=cubic", "sph.tensile_correction=true")
    assert m.tensile is not None
    interact(st, s.cells, s.nfluid, m.pair_terms(), s.rates)
    n = s.n_active()
    fluid = st.kind[:n] == 0
    on_fluid = (st.mass[:n, None][fluid] * s.rates.ace[:n][fluid]).sum(0)
    f = gauge(s, st, m)
    np.testing.assert_allclose([f["f_x"], f["f_y"]], -on_fluid[:2], rtol=1e-9, atol=1e-9 * abs(on_fluid[1]))


def test_the_relative_force_takes_the_uniform_pressures_pair_sum_out():
    # NAME_relative_x.. is the run's force less the pair sum of a uniform p_ref over the
    # fluid-body pairs, -sum_a sum_b m_a m_b (-2 p_ref / (rho_a rho_b)) F_ab r_ab, summed here
    # pair by pair over every fluid-wall pair within 2h
    import numpy as np

    from sphcore.core.kernels import evaluate

    s, st, m = tank_after_steps("initial.pressure=500.0")
    f = gauge(s, st, m, reference_pressure=500.0)
    n = s.n_active()
    pos, rho, mass, kind = st.pos[:n], st.rho[:n], st.mass[:n], st.kind[:n]
    a, b = np.flatnonzero(kind == 0), np.flatnonzero(kind != 0)
    r = pos[a][:, None, :] - pos[b][None, :, :]
    d = np.linalg.norm(r, axis=2)
    near = d < 2 * m.h
    F = np.zeros_like(d)
    F[near] = evaluate(m.kernel, d[near])[1]
    part = -(mass[a][:, None] * mass[b][None, :] * 2 * 500.0 / (rho[a][:, None] * rho[b][None, :]) * F)[..., None] * r
    part = -part.sum((0, 1))
    for k, ax in enumerate("xy"):
        assert f[f"f_{ax}"] - f[f"f_relative_{ax}"] == pytest.approx(part[k], rel=1e-9, abs=1e-9 * abs(part[1]))
    assert abs(part[1]) > 0.01 * abs(f["f_y"])  # the floor carries the background: not a small part
