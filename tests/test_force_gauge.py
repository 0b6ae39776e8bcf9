"""The force gauge (analysis/wall_force.py): still water in a tank pushes on it with its weight."""

import pytest

from .conftest import run_scene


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
    assert abs(fy / -weight - 1) < 0.01
    assert abs(fx) < 1e-3 * weight


def test_a_background_pressure_is_left_out():
    import numpy as np

    from sphcore.analysis.wall_force import force_by_fluid
    from sphcore.model import fresh_state
    from sphcore.scene import load_scene
    from sphcore.stepper import make_stepper

    from .conftest import SCENES

    # the mDBC tank after some steps (disordered a little), with 500 Pa more everywhere read
    # against p_ref = 500 Pa: the same force as without it, to round-off; against 0, not
    sc = load_scene(SCENES / "hydrostatic_tank_2d.yaml", ["output.vtk=false", "boundary.default={method: mdbc, slip: 1}"], dp=0.05)
    st = fresh_state(sc)
    s = make_stepper(sc, st)
    for _ in range(20):
        s.advance()
    body = (st.mk == 0) & (st.kind != 0)

    def total(p, p_ref):
        f = np.empty((len(st), 3))
        m = s.model
        force_by_fluid(st.pos, st.vel, st.rho, p, st.mass, st.kind, body, s.cells, m.kernel, m.visc, s.walls.tvel, s.walls.off, p_ref, f)
        return f.sum(0)

    plain = total(st.p, 0.0)
    np.testing.assert_allclose(total(st.p + 500.0, 500.0), plain, rtol=1e-9, atol=1e-9 * abs(plain[1]))
    assert abs(total(st.p + 500.0, 0.0)[1] - plain[1]) > 1e-3 * abs(plain[1])
