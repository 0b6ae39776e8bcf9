"""The advanced shifting model's two neighbour passes (physics/shifting.py's docstring gives
the model): before the step every fluid particle is classified (splash, free-surface candidate
kept unless a neighbour lies in its umbrella, inside) with its normal; then each one's shift
dr = A h min(h, d) g from grad C, tangential near the surface, is written for the corrector."""

import math

import numpy as np
from numba import prange

from sphcore.core.codes import FLUID
from sphcore.core.jit import jit, pjit, shared
from sphcore.core.kernels import as_any, kernel_f, kernel_w
from sphcore.core.neighbours import BLOCK, any_in_reach, is_periodic, offset, within
from sphcore.physics.shifting import clamp_shift, stops

CORNER = 0.52  # [rad] surface normals further apart than this mark a corner (no shift)

INTERIOR, SURFACE, NONE = 0, 1, 2  # the classes of the advanced model (NONE: never shifted)


@shared
def _normal(gx, gy, gz, l11, l12, l13, l22, l23, l33, dim):
    """-L^-1 grad C normalised (the outward surface normal), L symmetric; zeros if singular."""
    if dim == 2:
        det = l11 * l22 - l12 * l12
        if det == 0.0:
            return 0.0, 0.0, 0.0
        nx = -(l22 * gx - l12 * gy) / det
        ny = -(-l12 * gx + l11 * gy) / det
        nz = 0.0
    else:
        c11 = l22 * l33 - l23 * l23
        c12 = l13 * l23 - l12 * l33
        c13 = l12 * l23 - l13 * l22
        det = l11 * c11 + l12 * c12 + l13 * c13
        if det == 0.0:
            return 0.0, 0.0, 0.0
        c22 = l11 * l33 - l13 * l13
        c23 = l12 * l13 - l11 * l23
        c33 = l11 * l22 - l12 * l12
        nx = -(c11 * gx + c12 * gy + c13 * gz) / det
        ny = -(c12 * gx + c22 * gy + c23 * gz) / det
        nz = -(c13 * gx + c23 * gy + c33 * gz) / det
    s = math.sqrt(nx * nx + ny * ny + nz * nz)
    if s == 0.0:
        return 0.0, 0.0, 0.0
    return nx / s, ny / s, nz / s


# the sums of pass 1 over a particle's neighbours: grad C (3), div r, L (l11, l12, l13, l22, l23,
# l33) and the wall contact (0 none, 1 a wall in reach, 2 a wall that stops the shift)
NO_CLASS_SUMS = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0)


@shared(inline=True)
def class_pair(term, kernel, sums, j, kind, mass, rho, dx, dy, dz, r2):
    """Pass 1's sums (NO_CLASS_SUMS) with neighbour j at r_ij = (dx, dy, dz) [m], r2 = |r_ij|^2
    added."""
    t = sums[10]
    if kind[j] != FLUID:
        t = max(t, 2 if stops(term, kind[j]) else 1)
        if not term.walls:
            return sums[0], sums[1], sums[2], sums[3], sums[4], sums[5], sums[6], sums[7], sums[8], sums[9], t
    vF = mass[j] / rho[j] * kernel_f(kernel, math.sqrt(r2))
    return (
        sums[0] + vF * dx,
        sums[1] + vF * dy,
        sums[2] + vF * dz,
        sums[3] - vF * r2,
        sums[4] - vF * dx * dx,
        sums[5] - vF * dx * dy,
        sums[6] - vF * dx * dz,
        sums[7] - vF * dy * dy,
        sums[8] - vF * dy * dz,
        sums[9] - vF * dz * dz,
        t,
    )


@shared
def candidate_class(term, sums):
    """The class by div r from pass 1's sums, before the umbrella test: (INTERIOR, NONE, or
    SURFACE for a free-surface candidate, and a candidate's normal (3 floats))."""
    divr = sums[3]
    if term.tfs <= 0.0:  # no free-surface treatment
        return INTERIOR, 0.0, 0.0, 0.0
    if divr < term.splash:
        return NONE, 0.0, 0.0, 0.0
    if divr < term.tfs:
        nx, ny, nz = _normal(sums[0], sums[1], sums[2], sums[4], sums[5], sums[6], sums[7], sums[8], sums[9], term.dim)
        return SURFACE, nx, ny, nz
    return INTERIOR, 0.0, 0.0, 0.0


@shared(inline=True)
def in_umbrella(h, nx, ny, nz, dx, dy, dz, r2):
    """True when the neighbour at r_ij = (dx, dy, dz) [m] (r2 = |r_ij|^2) lies in the umbrella
    region around T = x_i + h n (Marrone et al. 2010): fluid beyond a surface candidate."""
    ex, ey, ez = -dx - h * nx, -dy - h * ny, -dz - h * nz  # x_j - T
    if r2 >= 2.0 * h * h:
        return ex * ex + ey * ey + ez * ez < h * h
    en = ex * nx + ey * ny + ez * nz
    px, py, pz = ex - en * nx, ey - en * ny, ez - en * nz
    return abs(en) + math.sqrt(px * px + py * py + pz * pz) < h


@shared
def store_class(i, sums, c, nx, ny, nz, gradc, normal, cls, touch):
    """Pass 1's result for particle i: grad C, the wall contact, the class and the normal."""
    gradc[i, 0], gradc[i, 1], gradc[i, 2] = sums[0], sums[1], sums[2]
    touch[i] = sums[10]
    cls[i] = c
    normal[i, 0], normal[i, 1], normal[i, 2] = nx, ny, nz


@pjit
def _classify(term, kernel, pos, rho, mass, kind, cells, gradc, normal, cls, touch):
    """Pass 1 of the advanced model over the sorted active fluid: grad C (gradc), the class by
    div r with the umbrella test for candidates (cls), their normal (normal), and whether a wall
    is in reach (touch: 1) or a wall stops the shift (touch: 2)."""
    n_active = cells.start[cells.start.size - 2]
    h = term.h
    s2 = 4.0 * h * h
    periodic = is_periodic(cells)
    for block in prange((n_active + BLOCK - 1) // BLOCK):
        nb = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n_active, (block + 1) * BLOCK)):
            cls[i] = NONE
            if kind[i] != FLUID:
                continue
            m = within(pos[i, 0], pos[i, 1], pos[i, 2], i, pos, cells, cells.cell[i], s2, nb, r2s)
            sums = NO_CLASS_SUMS
            for q in range(m):
                dx, dy, dz = offset(periodic, cells, pos[i, 0], pos[i, 1], pos[i, 2], pos, nb[q])
                sums = class_pair(term, kernel, sums, nb[q], kind, mass, rho, dx, dy, dz, r2s[q])
            c, nx, ny, nz = candidate_class(term, sums)
            if c == SURFACE:
                for q in range(m):
                    dx, dy, dz = offset(periodic, cells, pos[i, 0], pos[i, 1], pos[i, 2], pos, nb[q])
                    if in_umbrella(h, nx, ny, nz, dx, dy, dz, r2s[q]):
                        c = INTERIOR
                        break
            store_class(i, sums, c, nx, ny, nz, gradc, normal, cls, touch)


@jit
def _count_surface(cls, nsurf):
    """nsurf[k] = surface particles among the sorted particles 0 .. k-1."""
    nsurf[0] = 0
    for k in range(cls.size):
        nsurf[k + 1] = nsurf[k] + (cls[k] == SURFACE)


@shared
def shift_begins(i, kind, cls, touch, dr):
    """dr[i] zeroed; True when particle i may be shifted (fluid, not splash, no wall stopping it)."""
    dr[i, 0] = 0.0
    dr[i, 1] = 0.0
    dr[i, 2] = 0.0
    return kind[i] == FLUID and cls[i] != NONE and touch[i] != 2


@shared
def no_surface_sums(h):
    """What pass 2's sums over a particle's surface neighbours start from: the distance d to the
    nearest [m] (2h: none), their kernel-weighted normals (3) and weights, whether two normals
    make a corner."""
    return 2.0 * h, 0.0, 0.0, 0.0, 0.0, False


@shared(inline=True)
def surface_pair(kernel, sums, i, j, surface_i, kind, cls, mass, rho, normal, r2):
    """Pass 2's sums with neighbour j (r2 = |r_ij|^2 [m^2]) added when it is a surface particle;
    surface_i: i is one itself (then the angle between the normals counts)."""
    if kind[j] != FLUID or cls[j] != SURFACE:
        return sums
    r = math.sqrt(r2)
    vw = mass[j] / rho[j] * kernel_w(kernel, r)
    corner = sums[5]
    if surface_i:
        dot = normal[i, 0] * normal[j, 0] + normal[i, 1] * normal[j, 1] + normal[i, 2] * normal[j, 2]
        corner = corner or math.acos(min(1.0, max(-1.0, dot))) > CORNER
    return min(sums[0], r), sums[1] + vw * normal[j, 0], sums[2] + vw * normal[j, 1], sums[3] + vw * normal[j, 2], sums[4] + vw, corner


@shared
def store_shift(term, i, sums, cls, touch, gradc, normal, dr):
    """Particle i's advanced shift dr[i] [m] from pass 2's sums: down grad C, tangential only on
    or near the surface, none for a surface particle that touches a wall or sits on a corner."""
    h = term.h
    c = cls[i]
    d, sx, sy, sz, pou, corner = sums
    gx, gy, gz = gradc[i, 0], gradc[i, 1], gradc[i, 2]
    if c == SURFACE or pou > 0.0:  # on or near the surface: tangential only
        if touch[i] or corner:
            return
        if c == SURFACE:
            nx, ny, nz = normal[i, 0], normal[i, 1], normal[i, 2]
        else:
            s = max(math.sqrt(sx * sx + sy * sy + sz * sz), 1e-300)
            nx, ny, nz = sx / s, sy / s, sz / s
        theta = min(1.0, max(0.0, (2.0 * h - d) / h))
        gn = theta * (gx * nx + gy * ny + gz * nz)
        gx, gy, gz = gx - gn * nx, gy - gn * ny, gz - gn * nz
    a = term.ah * min(h, d)
    dr[i, 0] = clamp_shift(a * gx, term.max_shift)
    dr[i, 1] = clamp_shift(a * gy, term.max_shift)
    if term.dim == 3:
        dr[i, 2] = clamp_shift(a * gz, term.max_shift)


@pjit
def _shift(term, kernel, pos, rho, mass, kind, cells, gradc, normal, cls, touch, nsurf, dr):
    """Pass 2 of the advanced model: the shift dr (N, 3) [m] of every sorted active particle.
    A particle with no surface particle among its candidate cells (most of the bulk) is not
    gathered: its d is 2h and it is shifted fully."""
    n_active = cells.start[cells.start.size - 2]
    h = term.h
    s2 = 4.0 * h * h
    for block in prange((n_active + BLOCK - 1) // BLOCK):
        nb = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n_active, (block + 1) * BLOCK)):
            if not shift_begins(i, kind, cls, touch, dr):
                continue
            m = 0
            surface_i = cls[i] == SURFACE
            if surface_i or any_in_reach(cells, cells.cell[i], nsurf):
                m = within(pos[i, 0], pos[i, 1], pos[i, 2], i, pos, cells, cells.cell[i], s2, nb, r2s)
            sums = no_surface_sums(h)
            for q in range(m):
                sums = surface_pair(kernel, sums, i, nb[q], surface_i, kind, cls, mass, rho, normal, r2s[q])
            store_shift(term, i, sums, cls, touch, gradc, normal, dr)


def advanced_shift(term, kernel, state, cells, work):
    """The advanced model's shift at the current (sorted) positions into state.aux["shift"];
    work: the per-particle arrays (gradc, normal, cls, touch) of `advanced_work`. The kernel is
    passed on as an AnyKernel: both passes compile once for every kernel."""
    st, kernel = state, as_any(kernel)
    gradc, normal, cls, touch, nsurf = work
    _classify(term, kernel, st.pos, st.rho, st.mass, st.kind, cells, gradc, normal, cls, touch)
    _count_surface(cls, nsurf)
    _shift(term, kernel, st.pos, st.rho, st.mass, st.kind, cells, gradc, normal, cls, touch, nsurf, st.aux["shift"])


def advanced_work(n: int):
    """Scratch arrays of the advanced model for n particles: gradc, normal (n, 3), cls, touch (n,)
    and the surface prefix count nsurf (n + 1,)."""
    return (np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n, np.int8), np.zeros(n, np.int8), np.zeros(n + 1, np.int64))
