"""The error measures of sphcore.analysis.errors on synthetic inputs: a known profile, pressure,
front or signal gives a known error. References: the start-up series and the linear sloshing
periods shipped in sphcore/data (sources in its README)."""

import math

import numpy as np
import pytest

from sphcore.analysis import errors
from sphcore.core.codes import FIXED, FLUID

from ..conftest import reference


@pytest.mark.parametrize("flow, table", [("poiseuille", "poiseuille_startup_series.csv"), ("couette", "couette_startup_series.csv")])
def test_startup_series_against_the_shipped_tables(flow, table):
    ref = reference(table)
    inner = ref["eta"] < 1.0  # the Couette series converges slowly at the moving plate itself
    for col in (c for c in ref if c.startswith("tau_")):
        tau = math.inf if col == "tau_inf" else float(col[4:])
        got = errors.startup_series(ref["eta"][inner], tau, flow, terms=4000)
        # the tables carry 6 digits
        assert np.max(abs(got - ref[col][inner])) < 2e-5, (flow, col)


def startup_state(L, nu, u_ref, taus, offset, n=40):
    """Records at each tau of a fluid column whose u is the exact profile plus offset u_ref,
    beside a wall row that must be ignored."""
    y = (np.arange(n) + 0.5) * L / n
    times = np.array([tau * L * L / nu for tau in taus])
    pos = np.zeros((len(taus), n + 3, 3))
    vel = np.zeros_like(pos)
    pos[:, :n, 1] = y
    pos[:, n:, 1] = -0.5 * L / n
    vel[:, n:, 0] = 99.0
    for k, tau in enumerate(taus):
        vel[k, :n, 0] = u_ref * (errors.startup_series(y / L, tau) + offset)
    kind = np.array([FLUID] * n + [FIXED] * 3)
    return times, pos, vel, kind


def test_startup_error_is_the_profile_offset():
    L, nu, u_ref = 1e-3, 1e-6, 1.25e-5
    times, pos, vel, kind = startup_state(L, nu, u_ref, errors.MORRIS_TAUS, 0.02)
    assert errors.startup_error(times, pos, vel, kind, L, nu, u_ref) == pytest.approx(0.02, rel=1e-9)
    times, pos, vel, kind = startup_state(L, nu, u_ref, errors.MORRIS_TAUS, 0.0)
    assert errors.startup_error(times, pos, vel, kind, L, nu, u_ref) < 1e-12
    with pytest.raises(ValueError, match="no record at t = 0.0225"):
        errors.startup_error(times[1:], pos[1:], vel[1:], kind, L, nu, u_ref)


def test_hydrostatic_errors_read_the_first_layer_and_the_gap():
    rho0, g, H, dp = 1000.0, 9.81, 0.5, 0.05
    xs = (np.arange(40) + 0.5) * dp
    wall = [(x, -0.5 * dp - k * dp) for x in xs for k in range(2)]
    fluid = [(x, (j + 0.5) * dp + 0.1 * dp) for x in xs for j in range(10)]
    pos = np.zeros((len(wall) + len(fluid), 3))
    pos[:, :2] = wall + fluid
    kind = np.array([FIXED] * len(wall) + [FLUID] * len(fluid))
    p = rho0 * g * (H - pos[:, 1])
    p[: len(wall)] *= 1.01  # the wall reads 1% high; deeper layers do not count
    p_err, gap = errors.hydrostatic_errors(pos, p, kind, rho0, g, H, dp, margin=0.2)
    assert p_err == pytest.approx(0.01, abs=1e-12)
    assert gap == pytest.approx(0.1, abs=1e-12)


def test_front_error_of_a_shifted_front():
    H, g = 0.6, 9.81
    T_ref = np.array([0.5, 1.0, 1.5, 2.0])
    x_ref = 2.0 + 0.9 * T_ref
    t = np.linspace(0.0, 1.5, 301) / math.sqrt(g / H)
    front = H * (2.0 + 0.9 * t * math.sqrt(g / H) + 0.05)
    # the run ends at T = 1.5: T = 2 is left out
    assert errors.front_error(t, front, H, T_ref, x_ref) == pytest.approx(0.05, abs=1e-9)


def test_wall_pressure_errors():
    H, g, rho0 = 0.6, 9.81, 1000.0
    T = np.linspace(0.0, 6.0, 6001)
    pn = np.where(T < 2.4, 0.0, 0.99)  # jumps to 0.99 over one record at T = 2.4
    mean_err, dT = errors.wall_pressure_errors(T / math.sqrt(g / H), pn * rho0 * g * H, rho0, H, 0.9, 2.3)
    assert mean_err == pytest.approx(0.1, abs=1e-12)
    # crossing 0.5 half-way through the record 2.399 -> 2.4
    assert dT == pytest.approx(2.4 - 0.001 * (1 - 0.5 / 0.99) - 2.3, abs=1e-9)


def test_oscillation_period_and_linear_sloshing():
    t = np.linspace(0.0, 10.0, 2001)
    assert errors.oscillation_period(t, 0.3 + 0.01 * np.sin(2 * math.pi * t / 1.3 + 0.4)) == pytest.approx(1.3, rel=1e-3)
    ref = reference("sloshing_linear_frequencies.csv")  # case columns read as NaN; L, h, n, T are numbers
    for L, h, n, T in zip(ref["L_m"], ref["h_m"], ref["mode_n"], ref["T_s"]):
        assert errors.sloshing_period(L, h, int(n)) == pytest.approx(T, rel=1e-4)


def test_power_fit():
    x = np.array([0.1, 0.05, 0.025, 0.0125])
    a, c = errors.power_fit(x, 3.0 * x**1.5)
    assert a == pytest.approx(1.5, abs=1e-12) and c == pytest.approx(3.0, rel=1e-12)
    assert math.isnan(errors.power_fit([0.1, 0.05], [0.01, math.nan])[0])


def test_dambreak_reference_reads_the_shipped_tables():
    from sphcore.analysis.references import dambreak_reference

    d = dambreak_reference()
    trixi = reference("trixi_dambreak_sph_convergence.csv")  # the wcsph H/400 row is the third
    assert d["p1_mean"] == trixi["P1_mean_T4to5"][2] == 0.91
    assert d["x_front"][-1] == trixi["xfront_over_H_at_T2.25"][2]
    assert list(d["T_front"]) == [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25]
    # De Courcy's P1 rises from 0 to 2.5 rho g H between T = 2.370 and 2.408; mean over T = 4..5
    assert 2.370 < d["impact_T"] < 2.408
    assert 0.85 < d["p1_mean_decourcy"] < 1.0


def test_sloshing_reference_of_a_synthetic_swing():
    # two fluid particles and a wall particle; the fluid swings at 1.01 T1 (T1 = 1.1818 s for
    # L = 1 m, h = 0.5 m, linear theory); the second fluid particle leaves the run at t = 4 s and
    # is parked far away, where it must not count
    import xarray as xr

    from sphcore.analysis.references import MEASURES
    from sphcore.core.codes import ACTIVE

    T1 = errors.sloshing_period(1.0, 0.5)
    t = np.linspace(0.0, 6.0, 601)
    x = 0.5 + 0.02 * np.sin(2 * math.pi * t / (1.01 * T1))
    pos = np.zeros((len(t), 3, 3))
    pos[:, 0, 0], pos[:, 1, 0], pos[:, 2, 0] = x, x, -0.05
    status = np.full((len(t), 3), ACTIVE)
    status[t >= 4.0, 1] = ACTIVE + 1
    pos[t >= 4.0, 1, 0] = 7.0  # where an excluded particle is parked
    st = xr.Dataset(
        {
            "pos": (("time", "particle", "component"), pos),
            "status": (("time", "particle"), status),
            "kind": ("particle", [FLUID, FLUID, FIXED]),
        },
        coords={"time": t},
    )
    out = MEASURES["sloshing"]({"L": 1.0, "H": 0.5}, st, None)
    assert out["period_s"] == pytest.approx(1.01 * T1, rel=1e-3)
    assert out["error"] == pytest.approx(0.01, abs=1e-3) and out["period_error"] > 0
