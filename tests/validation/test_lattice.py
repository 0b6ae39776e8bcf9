"""The discrete Poiseuille flow on the lattice (sphcore/analysis/lattice.py, docs/physics.md §15):
its row sums against brute-force sums over the 2D lattice, and the solver's start-up Poiseuille runs
against it.

The run equals its lattice solution to round-off and time stepping (measured 1e-7 u_max at
L/40 early, 8e-5 u_max near steady state), while the analytic series lies 1e-2 away; so a
mismatch here is an implementation error, and the analytic error is the method's.
"""

import math

import numpy as np
import pytest

from sphcore.analysis.errors import startup_series
from sphcore.analysis.lattice import convergence_table, lattice_poiseuille, row_sums
from sphcore.core.codes import FLUID
from sphcore.core.kernels import evaluate, make_kernel

from ..conftest import POISEUILLE


def lattice_moments(coefh, eta2):
    """Brute force over the whole 2D lattice (dp = 1): the kernel sum and the laminar term's second
    moment -sum V F y^2 r^2/(r^2 + eta^2 h^2), which is 1 for the continuous kernel without eta."""
    k = make_kernel("wendland", coefh * math.sqrt(2.0), 2)
    i = np.arange(-6, 7, dtype=float)
    x, y = (a.ravel() for a in np.meshgrid(i, i))
    r = np.hypot(x, y)
    w, f = evaluate(k, r)
    far = r > 0
    return w.sum(), -(y[far] ** 2 * f[far] * r[far] ** 2 / (r[far] ** 2 + eta2 * k.h**2)).sum()


@pytest.mark.parametrize("coefh", [1.0, 1.5])
def test_row_sums_add_up_to_the_lattice_moments(coefh):
    ksum, moment = lattice_moments(coefh, 0.01)
    k = make_kernel("wendland", coefh * math.sqrt(2.0), 2)
    w, fv = row_sums(k, 1.0, 5)
    rows = np.arange(6.0)
    assert math.isclose(w[0] + 2 * w[1:].sum(), ksum, rel_tol=1e-12)
    assert math.isclose(-2 * (rows**2 * fv).sum(), moment, rel_tol=1e-12)
    # the viscous moment that sets the floor: 0.9802 at h = sqrt(2) dp (0.9922 of it from the lattice,
    # the rest from eta^2 = 0.01 h^2), 0.9846 at 2.12 dp
    print(f"coefh {coefh}: kernel sum {ksum:.5f}, viscous moment {moment:.5f} (without eta {lattice_moments(coefh, 0.0)[1]:.5f})")
    assert abs(moment - (0.98022 if coefh == 1.0 else 0.98463)) < 1e-5


def test_lattice_flow_starts_from_rest_and_balances_the_force():
    y, u = lattice_poiseuille(20, [0.0, math.inf])
    assert np.abs(u[0]).max() < 1e-12
    # symmetric about the centre, and fast where the series says by the floor and the wall rows
    assert np.allclose(u[1], u[1][::-1], rtol=1e-10)
    steady = u[1] / startup_series(y, math.inf)
    assert abs(steady[9] - 1 - (-0.0040)) < 5e-4 and abs(steady[0] - 1 - (-0.222)) < 5e-3


@pytest.mark.parametrize("walls", ["dbc", "mdbc"])
def test_poiseuille_run_matches_its_lattice_solution(shared_runs, walls, figures):
    """The L/40 start-up runs of test_validation.py / test_mdbc.py, record by record."""
    s, st, mon = shared_runs("poiseuille_2d", POISEUILLE[walls])
    L, umax, nu, dp = 1e-3, 1.25e-5, 1e-6, 2.5e-5
    n = round(L / dp)
    fluid = st.kind.values == FLUID
    below = (~fluid) & (st.pos.values[0, :, 1] < 0)
    layers = len(np.unique(np.round(st.pos.values[0, below, 1] / dp, 6)))
    times = st.time.values[1:]
    y, u_lat = lattice_poiseuille(n, times * nu / L**2, layers=layers, walls="mirror" if walls == "mdbc" else "rest")
    worst, worst_series = 0.0, 0.0
    for k, t in enumerate(times):
        yk = st.pos.values[k + 1, fluid, 1]
        uk = st.vel.values[k + 1, fluid, 0] / umax
        row = np.clip(np.round(yk / dp - 0.5).astype(int), 0, n - 1)
        worst = max(worst, float(np.abs(uk - u_lat[k][row]).max()))
        worst_series = max(worst_series, float(np.abs(uk - startup_series(yk / L, t * nu / L**2)).max()))
    print(
        f"Poiseuille {walls} L/40, {layers} wall layers: max |run - lattice| {worst:.1e} u_max, max |run - series| {worst_series:.1e} u_max"
    )
    fig = figures("poiseuille_couette")
    fig.check(
        f"lattice_{walls}_L40_run_minus_lattice",
        worst,
        tol=2e-5,
        unit="u_max",
        what=f"Poiseuille L/40 {walls}: largest |run - lattice solution| over the records",
        gate="< 1e-3 u_max",
    )
    fig.check(
        f"lattice_{walls}_L40_run_minus_series",
        worst_series,
        tol=1e-3,
        unit="u_max",
        what=f"Poiseuille L/40 {walls}: largest |run - Morris series| over the records",
    )
    assert worst < 1e-3 and worst_series > 1e-2


def test_lattice_errors_are_the_convergence_study_s():
    # results/walls_poiseuille/cost.tsv of `snakemake --configfile config/studies/convergence_walls.yaml`
    # (the runs at L/20): mDBC slip 2 0.0034427, DBC 0.0301941; the discrete solution gives the same
    rows = {(w, n): err for w, eta2, n, err, centre, first in convergence_table((20,), eta2s=(0.01,))}
    assert abs(rows["mirror", 20] / 0.0034427 - 1) < 0.01
    assert abs(rows["rest", 20] / 0.0301941 - 1) < 0.01
