"""Plane Poiseuille flow of the *discrete* SPH equations on the drawn 2D lattice (docs/physics.md §15).

Between plates at y = 0 and y = L, periodic in x, the particles stay on their rows y_i = (i + 1/2) dp
and every row moves as one: u_i(t). Summing the laminar term (viscosity.py, Lo & Shao 2002 with
rho = rho0) over each row gives a linear system of N = L/dp equations,

    du_i/dt = 2 nu sum_rows j  fv(y_i - y_j) (u_i - u_j)  +  2 nu sum_wall rows b  fv(y_i - y_b) (u_i - u_b)  +  F,
    fv(dy) = sum_x dp^2 F(r) r^2 / (r^2 + eta^2),  r = sqrt(x^2 + dy^2),  eta^2 = 0.01 h^2,

with the wall rows' velocity u_b = 0 (DBC, mDBC slip 1 and 11: walls at rest) or, for mDBC slip 2,
u_b = -u_g, the Shepard velocity at the ghost node mirrored across the plate (walls/ghosts.py),
which falls on fluid row m for wall row m.

Its solution is what a run converges to at that dp and h/dp, so the run minus this solution is the
implementation's error, and this solution minus the analytic series is the method's discretisation
error at that resolution. It shows why the start-up error of mDBC slip 2 falls slower than dp:
a floor that does not shrink with dp at fixed h/dp (eta^2 and the lattice's second moment make the
effective viscosity about 2% low at h = sqrt(2) dp), and a wall row that stays 20-30% slow
(the one-sided Shepard velocity at the ghost), which partly cancel at coarse dp.

Everything is in units of L, L^2/nu and u_max = F L^2 / (8 nu): y = eta, t = tau.
"""

import math

import numpy as np

from sphcore.analysis.errors import MORRIS_TAUS, profile_error, startup_series
from sphcore.config.resolution import smoothing_length
from sphcore.core.kernels import evaluate, make_kernel
from sphcore.physics.viscosity import ETA2


def row_sums(kernel, dp, reach, eta2=ETA2):
    """(w, fv) (reach + 1,): the sums over one lattice row at vertical offset k dp (k = 0..reach)
    of dp^2 W(r) and of dp^2 F(r) r^2 / (r^2 + eta^2) (the particle at r = 0 adds W(0) and 0)."""
    h = kernel.h
    x = np.arange(-(reach + 1), reach + 2) * dp
    w, fv = np.zeros(reach + 1), np.zeros(reach + 1)
    for k in range(reach + 1):
        r = np.hypot(x, k * dp)
        wk, fk = evaluate(kernel, r)
        w[k] = dp * dp * wk.sum()
        far = r > 0.0
        fv[k] = dp * dp * (fk[far] * r[far] ** 2 / (r[far] ** 2 + eta2 * h * h)).sum()
    return w, fv


def poiseuille_operator(n, coefh=1.0, kernel="wendland", layers=None, walls="mirror", eta2=ETA2):
    """(y (n,), M (n, n), f (n,)): du/dt = M u + f on n fluid rows between the plates (units above);
    layers: wall rows per plate (default: enough for the kernel); walls: 'mirror' (mDBC slip 2) or
    'rest' (DBC, slip 1, slip 11); eta2: eta^2 / h^2 (the solver's 0.01 unless asked what it costs)."""
    if walls not in ("mirror", "rest"):
        raise ValueError(f"poiseuille_operator: walls {walls!r} is neither 'mirror' nor 'rest'")
    dp = 1.0 / n
    k = make_kernel(kernel, smoothing_length(coefh, 2, dp), 2)
    reach = int(math.ceil(2.0 * k.h / dp))
    layers = reach if layers is None else layers
    w, fv = row_sums(k, dp, reach, eta2)
    pad = np.zeros(max(n + layers, reach) + 1)
    wk, fk = pad.copy(), pad.copy()
    wk[: reach + 1], fk[: reach + 1] = w, fv
    rows = np.arange(n)
    off = np.abs(rows[:, None] - rows[None, :])
    # fluid rows: 2 fv (u_i - u_j); the own row's term vanishes
    M = -2.0 * fk[off]
    M[rows, rows] = 2.0 * (fk[off].sum(axis=1) - fk[0])  # fk[0] is the own row's
    shepard = wk[off] / wk[off].sum(axis=1, keepdims=True)  # row m: the ghost's weights when it sits on fluid row m
    for m in range(layers):
        # wall row m of each plate: (i + m + 1) dp below fluid row i, or (n - i + m) dp above it; its ghost on row m or n-1-m
        for ghost_row, dist in ((m, rows + m + 1), (n - 1 - m, n - rows + m)):
            c = 2.0 * fk[dist]
            M[rows, rows] += c
            if walls == "mirror":  # -2 fv u_b with u_b = -sum_j S_gj u_j
                M += np.outer(c, shepard[ghost_row])
    y = (rows + 0.5) * dp
    return y, M, np.full(n, 8.0)


def lattice_poiseuille(n, taus, coefh=1.0, kernel="wendland", layers=None, walls="mirror", eta2=ETA2):
    """u/u_max (len(taus), n) of the discrete start-up flow from rest at tau = nu t / L^2 (inf: the
    steady state), and y/L (n,) of the rows."""
    y, M, f = poiseuille_operator(n, coefh, kernel, layers, walls, eta2)
    steady = np.linalg.solve(M, -f)
    lam, vec = np.linalg.eig(M)
    coef = np.linalg.solve(vec, steady)
    out = []
    for tau in taus:
        if math.isinf(tau):
            out.append(steady)
        else:  # u = u_s - exp(M t) u_s: the flow starts from rest
            out.append(steady - (vec @ (np.exp(lam * tau) * coef)).real)
    return y, np.array(out)


def convergence_table(resolutions=(10, 20, 40, 80, 160, 320), coefh=1.0, eta2s=(ETA2, 0.0)):
    """Rows (walls, eta2, L/dp, start-up error, steady centre and first-row speed over the series'):
    the start-up error is the studies' (errors.startup_error: L2 over the rows, mean over Morris'
    taus), of the discrete solution against the series."""
    taus = [*MORRIS_TAUS, math.inf]
    rows = []
    for walls in ("mirror", "rest"):
        for eta2 in eta2s:
            for n in resolutions:
                y, u = lattice_poiseuille(n, taus, coefh, walls=walls, eta2=eta2)
                err = np.mean([profile_error(y, u[k], tau, 1.0) for k, tau in enumerate(MORRIS_TAUS)])
                exact = startup_series(y, math.inf)
                rows.append((walls, eta2, n, float(err), float(u[-1][n // 2 - 1] / exact[n // 2 - 1] - 1), float(u[-1][0] / exact[0] - 1)))
    return rows


if __name__ == "__main__":  # python -m sphcore.analysis.lattice: the table of README, "What accuracy costs"
    print("walls   eta^2/h^2  L/dp  start-up error  steady centre  steady first row")
    for walls, eta2, n, err, centre, first in convergence_table():
        print(f"{walls:7s} {eta2:9.2g} {n:5d}  {100 * err:13.3f}%  {100 * centre:+12.2f}%  {100 * first:+15.1f}%")
