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
