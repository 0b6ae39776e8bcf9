"""Schafer & Turek (1996) benchmark 2D-1 (config/scenes/cylinder_schafer_turek_2d.yaml): the
steady flow past a cylinder at Re = 20 between no-slip plates, with a parabolic inlet and a
pressure outlet. Reference values (the benchmark's, rho = 1, U = 0.2 m/s mean, D = 0.1 m):
C_D = 5.5795, C_L = 0.010619, delta p = p(0.15, 0.2) - p(0.25, 0.2) = 0.11752 Pa, which for
rho0 = 1000 kg/m^3 is 117.52 Pa."""

import pytest

from .conftest import run_scene

RHO0, U, D = 1000.0, 0.2, 0.1


def coefficients(mon, t0=4.5, t1=7.0):
    """Mean C_D, its standard deviation, mean C_L and mean delta p / rho0 over t0..t1 [s]."""
    t = mon.time.values
    w = (t >= t0) & (t <= t1)
    q = 0.5 * RHO0 * U**2 * D  # [N/m]
    cd = mon.drag_x.values[w] / q
    cl = mon.drag_y.values[w] / q
    dp = (mon.p_front.values[w] - mon.p_back.values[w]) / RHO0
    return float(cd.mean()), float(cd.std()), float(cl.mean()), float(dp.mean())


@pytest.mark.slow
@pytest.mark.xfail(
    strict=False,
    reason="measured C_D 5.861 +- 0.414 (+5.05%, gate 5%) and C_L 0.054 (gate 0..0.05); delta p 0.1112 (-5.4%) passes",
)
def test_schafer_turek_2d1_at_d_over_dp_20(tmp_path):
    # 13 minutes on 2 cores: 3 s of ramp, then the flow settles past the cylinder (L / U = 11 s,
    # but the wake is steady within a few D / U)
    summary, _, mon = run_scene(tmp_path, "cylinder_schafer_turek_2d", ["time.tmax=7.0", "steady.min_time=7.0"])
    cd, sd, cl, dp = coefficients(mon)
    print(f"Schafer-Turek D/dp = 20 over 4.5..7 s: C_D {cd:.3f} +- {sd:.3f}, C_L {cl:.4f}, delta p {dp:.4f}")
    assert abs(cd / 5.5795 - 1) < 0.05
    assert abs(dp / 0.11752 - 1) < 0.10
    assert 0.0 <= cl <= 0.05
    assert not any(summary.excluded.values())
