"""Time integration (docs/physics.md §6) and the variable time step (§7).

Symplectic (position Verlet), forces at n then at n+1/2:
    predictor  rho^½ = rho^n + dt/2 D^n,  v^½ = v^n + dt/2 (a^n + g),  x^½ = x^n + dt/2 v^n
    corrector  v^{n+1} = v^n + dt (a^½ + g),  x^{n+1} = x^n + dt/2 (v^n + v^{n+1}),
               rho^{n+1} = rho^n (2 - eps)/(2 + eps),  eps = -(D^½/rho^½) dt
Verlet: v^{n+1} = v^{n-1} + 2 dt (a^n + g), x^{n+1} = x^n + dt v^n + dt²/2 (a^n + g),
        rho^{n+1} = rho^{n-1} + 2 dt D^n; every `verlet_steps`-th step the Euler form.
Boundary particles (DBC) integrate density only, clamped at >= rho0; fixed ones keep v = 0.
With mDBC no-penetration, a velocity component the pair loop corrected (npen[i, d] not NaN,
docs/physics.md §10) is replaced in the corrector / Verlet update by v^n_d + npen[i, d], and the particle
moves by dt times that velocity along it (the force-based update of that component is dropped).
Particle shifting (physics/shifting.py) adds its displacement to the corrector's / Verlet's
position update of fluid particles.
Buffer particles of open boundaries (openbc/; zone[i] >= 0, `zone` None without zones) keep
the velocity and density their zone gives them and move at that velocity, x^{n+1} = x^n + dt v;
they are never excluded (their zone removes them when they leave at its back).
After each full step fluid particles are excluded (status set, velocity zeroed) when their
density leaves [rho_min, rho_max], they leave the domain or they move over 0.9 cell; the
symplectic predictor already excludes a particle whose half-step density leaves the limits.
Symplectic time step (as DualSPHysics' ComputeStep_Sym): dt is computed from the forces of the
predictor and from those of the corrector, and the next step uses the smaller of the two.
"""

import math
from collections import namedtuple

import numpy as np
from numba import prange

from sphcore.core.codes import ACTIVE, FLUID, OUT_MOVE, OUT_POS, OUT_RHO
from sphcore.core.jit import jit, pjit, shared

# body acceleration (gravity + body force) g*, domain box lo/hi, periods (0: not periodic),
# density limits and the largest move allowed in one step: arrays of 3 and scalars.
Limits = namedtuple("Limits", ["g", "lo", "hi", "period", "rho0", "rho_min", "rho_max", "max_move"])


@shared(inline=True)
def _exclude(i, vel, status, code):
    status[i] = code
    vel[i, 0] = 0.0
    vel[i, 1] = 0.0
    vel[i, 2] = 0.0


@shared(inline=True)
def _wrap(i, pos, lim):
    for d in range(3):
        if lim.period[d] != 0.0:
            pos[i, d] = lim.lo[d] + (pos[i, d] - lim.lo[d]) % lim.period[d]


@shared(inline=True)
def _finish(i, pos, vel, rho, status, lim, move2):
    """Wrap a fluid particle along periodic axes, then exclude it if it broke a limit."""
    _wrap(i, pos, lim)
    code = ACTIVE
    if rho[i] < lim.rho_min or rho[i] > lim.rho_max:
        code = OUT_RHO
    else:
        for d in range(3):
            if lim.period[d] == 0.0 and (pos[i, d] < lim.lo[d] or pos[i, d] > lim.hi[d]):
                code = OUT_POS
        if move2 > lim.max_move * lim.max_move:
            code = OUT_MOVE
    if code != ACTIVE:
        _exclude(i, vel, status, code)


@shared
def _is_buffer(zone, i):
    return zone is not None and zone[i] >= 0


@shared
def predict_particle(i, hdt, pos, vel, rho, kind, status, ace, drho, lim, pos0, vel0, rho0, zone):
    """The symplectic predictor of particle i over hdt = dt/2 [s] (symplectic_predict)."""
    rho0[i] = rho[i]
    r = rho[i] + hdt * drho[i]
    if _is_buffer(zone, i):
        for d in range(3):
            pos0[i, d] = pos[i, d]
            vel0[i, d] = vel[i, d]
            pos[i, d] += hdt * vel[i, d]
    elif kind[i] == FLUID:
        rho[i] = r
        for d in range(3):
            pos0[i, d] = pos[i, d]
            vel0[i, d] = vel[i, d]
        if r < lim.rho_min or r > lim.rho_max:
            _exclude(i, vel, status, OUT_RHO)
            return
        for d in range(3):
            pos[i, d] += hdt * vel[i, d]
            vel[i, d] += hdt * (ace[i, d] + lim.g[d])
    else:
        rho[i] = max(r, lim.rho0)


@shared
def correct_particle(i, dt, pos, vel, rho, kind, status, ace, drho, lim, pos0, vel0, rho0, npen, shift, zone):
    """The symplectic corrector of particle i over dt [s] (symplectic_correct)."""
    eps = -drho[i] / rho[i] * dt
    r = rho0[i] * (2.0 - eps) / (2.0 + eps)
    if _is_buffer(zone, i):
        for d in range(3):
            pos[i, d] = pos0[i, d] + dt * vel[i, d]
        _wrap(i, pos, lim)
    elif kind[i] == FLUID:
        rho[i] = r
        move2 = 0.0
        for d in range(3):
            v = vel0[i, d] + dt * (ace[i, d] + lim.g[d])
            dx = 0.5 * dt * (vel0[i, d] + v)
            if npen is not None and not math.isnan(npen[i, d]):
                v = vel0[i, d] + npen[i, d]
                dx = dt * v
            if shift is not None:
                dx += shift[i, d]
            pos[i, d] = pos0[i, d] + dx
            vel[i, d] = v
            move2 += dx * dx
        _finish(i, pos, vel, rho, status, lim, move2)
    else:
        rho[i] = max(r, lim.rho0)


@shared
def verlet_particle(i, dt, euler, pos, vel, rho, kind, status, ace, drho, lim, vel_m1, rho_m1, npen, shift, zone):
    """One Verlet step of particle i over dt [s] (verlet_step)."""
    if euler:
        r = rho[i] + dt * drho[i]
    else:
        r = rho_m1[i] + 2.0 * dt * drho[i]
    rho_m1[i] = rho[i]
    if _is_buffer(zone, i):
        for d in range(3):
            vel_m1[i, d] = vel[i, d]
            pos[i, d] += dt * vel[i, d]
        _wrap(i, pos, lim)
    elif kind[i] == FLUID:
        rho[i] = r
        move2 = 0.0
        for d in range(3):
            a = ace[i, d] + lim.g[d]
            dx = dt * vel[i, d] + 0.5 * dt * dt * a
            v = vel[i, d] + dt * a if euler else vel_m1[i, d] + 2.0 * dt * a
            if npen is not None and not math.isnan(npen[i, d]):
                v = vel[i, d] + npen[i, d]
                dx = dt * v
            if shift is not None:
                dx += shift[i, d]
            vel_m1[i, d] = vel[i, d]
            vel[i, d] = v
            pos[i, d] += dx
            move2 += dx * dx
        _finish(i, pos, vel, rho, status, lim, move2)
    else:
        rho[i] = max(r, lim.rho0)


# the CPU loops' handles on the same functions: inlined into the loop by numba (a call per
# particle costs the Verlet step half its speed); the GPU kernels call the functions above
_predict, _correct, _verlet = (jit(inline="always")(f) for f in (predict_particle, correct_particle, verlet_particle))


@pjit
def symplectic_predict(dt, n, pos, vel, rho, kind, status, ace, drho, lim, pos0, vel0, rho0, zone):
    """Store the state at n in pos0, vel0, rho0 and advance the first n particles to n+1/2;
    fluid whose half-step density leaves the limits is excluded where it stands. zone: the
    open-boundary zone of each particle (-1: none) or None."""
    hdt = 0.5 * dt
    for i in prange(n):
        _predict(i, hdt, pos, vel, rho, kind, status, ace, drho, lim, pos0, vel0, rho0, zone)


@pjit
def symplectic_correct(dt, n, pos, vel, rho, kind, status, ace, drho, lim, pos0, vel0, rho0, npen, shift, zone):
    """Advance the first n particles from n to n+1 with the forces at n+1/2; exclude.
    npen: no-penetration corrections (N, 3) or None; shift: the shifting displacement (N, 3)
    [m] or None; zone: as in symplectic_predict."""
    for i in prange(n):
        _correct(i, dt, pos, vel, rho, kind, status, ace, drho, lim, pos0, vel0, rho0, npen, shift, zone)


@pjit
def verlet_step(dt, euler, n, pos, vel, rho, kind, status, ace, drho, lim, vel_m1, rho_m1, npen, shift, zone):
    """One Verlet step of the first n particles (Euler form when `euler`); exclude.
    npen: no-penetration corrections (N, 3) or None; shift: the shifting displacement (N, 3)
    [m] or None; zone: as in symplectic_predict."""
    for i in prange(n):
        _verlet(i, dt, euler, pos, vel, rho, kind, status, ace, drho, lim, vel_m1, rho_m1, npen, shift, zone)


@pjit
def step_maxima(n, kind, ace, vel, vdt):
    """Over the first n particles: max |a| and max |v| of fluid, max vdt of all [SI]."""
    amax = 0.0
    vmax = 0.0
    cmax = 0.0
    for i in prange(n):
        cmax = max(cmax, vdt[i])
        if kind[i] == FLUID:
            amax = max(amax, ace[i, 0] ** 2 + ace[i, 1] ** 2 + ace[i, 2] ** 2)
            vmax = max(vmax, vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)
    return np.sqrt(amax), np.sqrt(vmax), cmax


def variable_dt(n, kind, ace, vel, vdt, h, c0, cfl, dt_visc):
    """CFL time step [s]: cfl min(sqrt(h/max|a|), h/(max(c0, 10 vmax) + h max vdt)), capped by
    the viscous limit dt_visc (inf when there is none). vdt [1/s] is the pair loop's
    max_b |v_ab . r_ab| / (r^2 + eta^2) per particle, a excludes gravity, vmax is over fluid."""
    return cfl_dt(*step_maxima(n, kind, ace, vel, vdt), h, c0, cfl, dt_visc)


def cfl_dt(amax, vmax, cmax, h, c0, cfl, dt_visc):
    """CFL time step [s] from the step's maxima (step_maxima: max |a| [m/s^2], max |v| [m/s],
    max vdt [1/s]), h [m], c0 [m/s], the CFL number and the viscous limit dt_visc [s]."""
    dt_f = np.sqrt(h / amax) if amax > 0.0 else np.inf
    dt_cv = h / (max(c0, 10.0 * vmax) + h * cmax)
    return min(cfl * min(dt_f, dt_cv), dt_visc)
