"""Validation on small cases against analytic solutions and experiments (DBC walls).

References: sphcore/data (its README gives the sources):
hydrostatic p = rho0 g (H - y); Morris et al. (1997) start-up Poiseuille series;
Martin & Moyce (1952) dam-break front.
"""

import math

import numpy as np
import pytest

from sphcore.analysis.references import martin_moyce_error

from ..conftest import POISEUILLE, reference, run_scene, still_tank

G = 9.81


def test_hydrostatic_tank_dbc(shared_runs, figures):
    # dp = 0.045 puts exactly 20 layers in H = 0.9 m; 5 sqrt(H/g) = 1.51 s (the run test_mdbc.py
    # compares mDBC against)
    H, dp = 0.9, 0.045
    t_end = 5 * math.sqrt(H / G)
    s, st, mon = still_tank(shared_runs)
    late = mon.time.values > t_end - 0.3  # average out the acoustic oscillation (period ~4H/c0)
    p_mid = float(mon.p_mid.values[late].mean())
    err_mid = p_mid / (1000 * G * (H - 0.45)) - 1
    p_bot = float(mon.p_bottom.values[late].mean())
    err_bot = p_bot / (1000 * G * H) - 1
    fluid = st.kind.values == 0
    y = st.pos.values[-1, fluid, 1]
    gap = (y.min() - 0.5 * dp) / dp  # first fluid layer above its initial height dp/2 (wall layer at -dp/2)
    ke_per_mass = float(mon.kinetic_energy.values[-1]) / (1000 * 2.0 * H)
    print(
        f"DBC hydrostatic: mid-depth p error {err_mid:+.4f}, bottom p error {err_bot:+.4f}, "
        f"gap {gap:.3f} dp above the initial layer, KE/mass {ke_per_mass / (G * H):.2e} gH"
    )
    fig = figures("hydrostatic_tank")
    fig.check("dbc_p_mid_error", err_mid, tol=2e-3, what="DBC, mid-depth pressure error (last 0.3 s)", gate="< 0.03")
    fig.check("dbc_p_bottom_error", err_bot, tol=2e-3, what="DBC, bottom gauge pressure error", gate="< 0.03")
    fig.check("dbc_gap_dp", gap, tol=5e-3, unit="dp", what="DBC, first fluid row above its drawn height", gate="< 0.05 dp")
    fig.check(
        "dbc_ke_per_mass_gH", ke_per_mass / (G * H), tol=2e-5, unit="gH", what="DBC, kinetic energy per mass at the end", gate="< 1e-4 gH"
    )
    assert abs(err_mid) < 0.03
    # the gauge on the interface (y = 0, fluid within its kernel sum) reads 2% low (measured -2.0%)
    assert abs(err_bot) < 0.03
    # the fluid stays where it was drawn, dp from the first wall layer (measured -0.0004 dp)
    assert abs(gap) < 0.05
    assert ke_per_mass < 1e-4 * G * H
    assert sum(s.excluded.values()) == 0


def test_poiseuille_dbc(shared_runs, figures):
    ref = reference("poiseuille_startup_series.csv")
    s, st, mon = shared_runs("poiseuille_2d", POISEUILLE["dbc"])
    L, umax, dp = 1e-3, 1.25e-5, 2.5e-5
    fluid = st.kind.values == 0
    assert st.attrs["steady"] == 1  # the run stopped itself at steady state (scene's steady block)
    for tau, col in ((0.2, "tau_0.2"), (st.time.values[-1], "tau_inf")):
        k = int(np.argmin(abs(st.time.values - tau)))
        assert abs(st.time.values[k] - tau) < 1e-3
        y = st.pos.values[k, fluid, 1] / L
        u = st.vel.values[k, fluid, 0] / umax
        centre = abs(y - 0.5) < 0.6 * dp / L
        want = float(np.interp(0.5, ref["eta"], ref[col]))
        got = float(u[centre].mean())
        print(f"Poiseuille DBC tau = {tau}: centreline u/umax {got:.4f} vs {want:.4f} ({got / want - 1:+.3f})")
        name = "steady" if col == "tau_inf" else f"tau{tau:g}"
        figures("poiseuille_couette").check(
            f"poiseuille_dbc_L40_centre_{name}",
            got / want - 1,
            tol=2e-3,
            what=f"Poiseuille L/40 DBC, centreline u at tau = {col[4:]}, relative error",
            gate="< 0.10",
        )
        assert abs(got / want - 1) < 0.10


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
@pytest.mark.parametrize("dp", [0.04, 0.02])
def test_dambreak_front(tmp_path, figures, dp):
    s, st, mon = run_scene(tmp_path, "dambreak_2d", ["time.tmax=0.75", "time.output_interval=0.005"], dp=dp)
    err = martin_moyce_error(mon.time.values, mon.front.values)
    print(f"dam break dp = {dp}: front error {err:.3f} (best time shift up to T = 0.2)")
    figures("dam_break").check(
        f"martin_moyce_front_dp{dp}",
        err,
        tol=5e-3,
        what=f"Martin & Moyce front, RMS of x/a, dp {dp} (best time shift up to T = 0.2)",
        gate="< 0.10",
    )
    assert err < 0.10
