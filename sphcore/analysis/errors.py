"""Error measures that converge with dp, each against a reference independent of the run
(docs/physics.md §15), and the power-law fits of a convergence study.

- start-up Poiseuille and Couette flow: the L2 error of the velocity profile against the series
  of Morris, Fox & Zhu (1997), averaged over the published times tau = nu t / L^2;
- still water: the pressure error of the first wall layer under the fluid, and the gap between
  that layer and the fluid;
- the Colagrossi/Marrone dam break: the front at fixed times T = t sqrt(g/H) against a
  H/400 WCSPH reference, and the wall pressure at P1 (its mean over T = 4..5 and the impact time)
  against the same reference and De Courcy et al. (2024);
- sloshing: the free-oscillation period against linear theory;
- any steady monitor: its mean over a window and the standard error of that mean (batch means).

Every function takes plain arrays (or a state dataset's arrays) and returns plain floats.
"""

import math

import numpy as np

from sphcore.core.codes import FIXED, FLUID

# the profile times of Morris et al. (1997), tau = nu t / L^2
MORRIS_TAUS = (0.0225, 0.045, 0.1125)


def startup_series(eta, tau, flow="poiseuille", terms=400):
    """The start-up profile of Morris et al. (1997) at eta = y/L and tau = nu t/L^2 (tau = inf:
    the steady profile), in units of its steady scale: u/u_max with u_max = F L^2/(8 nu)
    (Poiseuille, body force F, plates at rest) or u/v0 (Couette, upper plate moving at v0)."""
    eta = np.asarray(eta, dtype=float)
    if flow == "poiseuille":
        u = 4.0 * eta * (1.0 - eta)
        if not math.isinf(tau):
            for n in range(terms):
                k = 2 * n + 1
                u -= 32.0 / math.pi**3 * np.sin(k * math.pi * eta) * math.exp(-(k * k) * math.pi**2 * tau) / k**3
        return u
    if flow == "couette":
        u = eta.copy()
        if not math.isinf(tau):
            for n in range(1, terms + 1):
                u += 2.0 / math.pi * (-1) ** n / n * np.sin(n * math.pi * eta) * math.exp(-(n * n) * math.pi**2 * tau)
        return u
    raise ValueError(f"startup_series: flow {flow!r} is neither 'poiseuille' nor 'couette'")


def profile_error(y, u, tau, L, flow="poiseuille", y0=0.0):
    """L2 error of a velocity profile u(y) [in units of the steady scale: u_max or v0] against
    the start-up series at tau: sqrt(mean((u - u_exact)^2)) over the points, which is relative
    to the steady centreline speed (Poiseuille) or the plate speed (Couette)."""
    eta = (np.asarray(y) - y0) / L
    return float(np.sqrt(np.mean((np.asarray(u) - startup_series(eta, tau, flow)) ** 2)))


def snapshot_at(times, t, what="snapshot"):
    """Index of the record at time t [s]; an error when none lies within 1% of t (or 1e-9 s)."""
    times = np.asarray(times, dtype=float)
    k = int(np.argmin(abs(times - t)))
    if abs(times[k] - t) > max(0.01 * t, 1e-9):
        raise ValueError(f"{what}: no record at t = {t:g} s (nearest {times[k]:g} s); set time.output_interval to divide it")
    return k


def startup_error(times, pos, vel, kind, L, nu, u_ref, flow="poiseuille", taus=MORRIS_TAUS, y0=0.0):
    """Mean over taus of the L2 profile error of the fluid's u_x(y) (records of a state dataset:
    times (T,), pos and vel (T, N, 3), kind (N,)), relative to u_ref [m/s] (u_max or v0)."""
    fluid = np.asarray(kind) == FLUID
    errs = []
    for tau in taus:
        k = snapshot_at(times, tau * L * L / nu, f"start-up profile at tau = {tau:g}")
        # against the series at the record's own time: an output falls on the step after its time
        errs.append(profile_error(pos[k, fluid, 1], vel[k, fluid, 0] / u_ref, times[k] * nu / (L * L), L, flow, y0))
    return float(np.mean(errs))


def hydrostatic_errors(pos, p, kind, rho0, g, H, dp, margin):
    """Still water over a flat floor at y = 0 (one record: pos (N, 3), p (N,), kind (N,)):
    the first wall layer's pressure error, mean p / (rho0 g (H + dp/2)) - 1 over the wall
    particles at y = -dp/2 that lie more than `margin` [m] inside the fluid's extent, and the
    gap, the mean height of the lowest fluid row above its drawn height dp/2, in dp."""
    kind = np.asarray(kind)
    x, y = pos[:, 0], pos[:, 1]
    fluid = kind == FLUID
    x_lo, x_hi = x[fluid].min() + margin, x[fluid].max() - margin
    inside = (x > x_lo) & (x < x_hi)
    layer = (kind == FIXED) & inside & (abs(y + 0.5 * dp) < 0.25 * dp)
    if not layer.any():
        raise ValueError("hydrostatic_errors: no wall particle at y = -dp/2 under the fluid (is the floor at y = 0?)")
    p_err = float(p[layer].mean() / (rho0 * g * (H + 0.5 * dp)) - 1.0)
    low = fluid & inside & (y < y[fluid & inside].min() + 0.5 * dp)
    gap = float((y[low].mean() - 0.5 * dp) / dp)
    return p_err, gap


def front_error(t, front, H, T_ref, x_ref, g=9.81):
    """RMS difference of the surge front x/H against a reference (x_ref/H at T_ref = t sqrt(g/H)),
    over the reference times the run covers, in units of H."""
    T = np.asarray(t) * math.sqrt(g / H)
    T_ref, x_ref = np.asarray(T_ref), np.asarray(x_ref)
    sel = T_ref <= T.max()
    if not sel.any():
        return math.nan
    x = np.interp(T_ref[sel], T, np.asarray(front) / H)
    return float(np.sqrt(np.mean((x - x_ref[sel]) ** 2)))


def impact_time(T, p_norm, threshold=0.5):
    """First T where a wall pressure p/(rho g H) reaches threshold (linear between records)."""
    T, p_norm = np.asarray(T), np.asarray(p_norm)
    above = np.flatnonzero(p_norm >= threshold)
    if len(above) == 0:
        return math.nan
    k = above[0]
    if k == 0:
        return float(T[0])
    return float(T[k - 1] + (threshold - p_norm[k - 1]) / (p_norm[k] - p_norm[k - 1]) * (T[k] - T[k - 1]))


def wall_pressure_errors(t, p, rho0, H, p_mean_ref, T_impact_ref, window=(4.0, 5.0), g=9.81, threshold=0.5):
    """The P1 sensor of the dam break: (relative error of the mean p/(rho0 g H) over the window of
    T = t sqrt(g/H), error of the impact time in T), against the reference's mean and impact T."""
    T = np.asarray(t) * math.sqrt(g / H)
    pn = np.asarray(p) / (rho0 * g * H)
    w = (T >= window[0]) & (T <= window[1]) & np.isfinite(pn)
    mean = float(pn[w].mean()) if w.any() else math.nan
    return mean / p_mean_ref - 1.0, impact_time(T, np.nan_to_num(pn), threshold) - T_impact_ref


def oscillation_period(t, signal):
    """Median period [s] between upward crossings of the signal's mean (linear between records)."""
    t, s = np.asarray(t), np.asarray(signal) - np.mean(signal)
    k = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    if len(k) < 2:
        return math.nan
    crossings = t[k] - s[k] * (t[k + 1] - t[k]) / (s[k + 1] - s[k])
    return float(np.median(np.diff(crossings)))


def window_mean(t, x, t0, t1, batch):
    """(mean, standard error of the mean, batches) of a monitor x over t0 <= t <= t1 [s].

    The window is cut into whole batches of `batch` seconds (a part left over at the end is
    dropped); the mean is that of the records in them and its standard error is
    sd(batch means) / sqrt(batches) (Flyvbjerg & Petersen 1989), right once a batch is much
    longer than the signal's correlation time. A run's output records are not independent
    samples (an acoustic mode spans several), so sd(records) / sqrt(records) would understate
    the error. NaN error with fewer than two batches."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    n = int(math.floor((t1 - t0) / batch + 1e-9))
    k = np.floor((t - t0) / batch + 1e-9).astype(int)
    inside = (t >= t0) & (t <= t1) & (k >= 0) & (k < n)
    counts = np.bincount(k[inside], minlength=n)
    means = np.bincount(k[inside], x[inside], n)[counts > 0] / counts[counts > 0]
    if means.size == 0:
        return math.nan, math.nan, 0
    se = float(means.std(ddof=1) / math.sqrt(means.size)) if means.size > 1 else math.nan
    return float(x[inside].mean()), se, int(means.size)


def sloshing_period(L, h, mode=1, g=9.81):
    """Linear free-oscillation period [s] of mode n in a 2D tank of length L and depth h:
    omega^2 = g k tanh(k h), k = n pi / L."""
    k = mode * math.pi / L
    return 2 * math.pi / math.sqrt(g * k * math.tanh(k * h))


def power_fit(x, y):
    """Least-squares fit y = c x^a in log-log over the finite positive pairs: (a, c); NaNs
    with fewer than two pairs."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2:
        return math.nan, math.nan
    a, logc = np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)
    return float(a), float(math.exp(logc))
