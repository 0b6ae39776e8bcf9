"""Modified dynamic boundary condition, mDBC (English et al. 2022; docs/physics.md §10).

For each wall particle b with a normal (unit n, distance d to the interface), the ghost node
x_g = x_b + 2 d n lies mirrored in the fluid. Over the fluid particles j within 2h of x_g, with
V_j = m_j / rho_j, W = W(x_g - x_j) and y_j = (x_j - x_g) / dp (dp-scaled, so that the
thresholds below do not depend on units):
    A = sum_j V_j [ W, W y_j^T ; dp grad W, dp grad W y_j^T ],  c = sum_j m_j [ W ; dp grad W ],
    A [rho_g ; dp grad rho_g] = c   (3x3 in 2D, 4x4 in 3D; Shepard rho_g = c_0 / A_00 fallback).
Slip modes (English et al. 2022; DualSPHysics 5.4's mDBC2):
    1   rho_b = rho_g + grad rho_g . (x_b - x_g) when |det A| >= 1e-3, else Shepard (rho0 when
        no fluid is near); the wall keeps its velocity; DBC continuity runs on top.
    2, 3, 11  submersion S = -sum_j V_j (x_g - x_j) . grad W; S <= 0 switches the particle off
        (no force on the fluid). Else rho_g from the corrected system when A_00 >= 0.1,
        |det A| >= 1e-3 and the condition number ||A|| ||A^-1|| <= 50 (Shepard otherwise, at least
        rho0 when A_00 < 0.1), then the pressure clone
            P_b = P_g + rho0 [(g* - a_b) . n] [(x_b - x_g) . n],  P = c0^2 (rho - rho0) (linearised)
        with g* the imposed body acceleration (gravity + body force) and a_b the wall's own,
        and the velocity the fluid sees in its viscous terms, tangential part of
            u_b = 2 U - u_g (2, no-slip),  u_g (3, free slip),  U (11),
        with u_g the Shepard velocity at the ghost and U the wall's own velocity.
A ghost node that falls across a periodic edge is wrapped into the box; its neighbours are then
found with their periodic images, as for a particle there.

The scan over a ghost node's neighbours adds plain sums (GhostSums, with r = x_g - x_j and
grad W = F r): A's entries are A_00 = sum V W, A_0u = -sum V W r_u / dp, A_u0 = dp sum V F r_u,
A_uw = -sum V F r_u r_w (symmetric), c = (sum m W, dp sum m F r) and S = -(the trace of the
V F r r^T sums). Summed as scalars they stay in registers; adding each neighbour into the
matrix in memory made the update about 15% slower.

The condition number is that of the dp-scaled matrix above, so the limit 50 means the same at any
dp and in any unit. DualSPHysics builds A in metres and scales its condition number by dp^2
(kappa = dp^2 ||A|| ||A^-1||). Its rows mix units (1, m, 1/m), so the row-sum norms are
dominated by different entries at different dp and h/dp, and one fixed dp^2 factor does not
cancel that: a case can pass the test at one resolution and fall back to Shepard at another.
Scaling the system itself makes every entry dimensionless and the test scale-free.
"""

import math
from collections import namedtuple

import numpy as np
from numba import prange

from sphcore.core.codes import FLUID
from sphcore.core.jit import jit, pjit, shared
from sphcore.core.kernels import kernel_f, kernel_w
from sphcore.core.neighbours import BLOCK, image_offset, image_shift, point_cell, wrap_point
from sphcore.physics.eos import pressure_of

DET_MIN = 1e-3
COND_MAX = 50.0
KSUM_MIN = 0.1

# dp [m], c0 [m/s], rho0 [kg/m^3], g (3,) imposed body acceleration, gravity + body force [m/s^2]
Mdbc = namedtuple("Mdbc", ["dp", "c0", "rho0", "g"])

# A ghost node's sums over its fluid neighbours j (module docstring), V = m_j / rho_j:
# vw = sum V W [1], vw_r = sum V W r [m], vf_r = sum V F r [1/m], vf_rr = sum V F r r^T [1]
# (xx, xy, xz, yy, yz, zz), mw = sum m W [kg/m^3], mf_r = sum m F r [kg/m^4],
# vw_u = sum V W u_j [m/s] (the Shepard velocity's numerator)
GhostSums = namedtuple(
    "GhostSums",
    ["vw", "vw_rx", "vw_ry", "vw_rz", "vf_rx", "vf_ry", "vf_rz", "vf_xx", "vf_xy", "vf_xz", "vf_yy", "vf_yz", "vf_zz",
     "mw", "mf_rx", "mf_ry", "mf_rz", "vw_ux", "vw_uy", "vw_uz"],
)  # fmt: skip
NO_GHOST_SUMS = GhostSums(*([0.0] * len(GhostSums._fields)))


@shared
def solve_small(a, b, n, m, x):
    """Solve the n x n system a x = b (n <= 4) by Gauss-Jordan with partial pivoting, into x (4,);
    m: (4, 8) scratch. Returns (det, cond) with cond = ||a||_inf ||a^-1||_inf; det = 0 (and x = 0)
    when singular. The caller brings the scratch, so that it runs where nothing is allocated (a
    GPU thread: cuda.local.array)."""
    for r in range(4):
        x[r] = 0.0
        for c in range(8):
            m[r, c] = 0.0
    norm_a = 0.0
    for r in range(n):
        s = 0.0
        for c in range(n):
            m[r, c] = a[r, c]
            s += abs(a[r, c])
        m[r, 4 + r] = 1.0
        norm_a = max(norm_a, s)
    det = 1.0
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(m[r, c]) > abs(m[piv, c]):
                piv = r
        if m[piv, c] == 0.0:
            return 0.0, math.inf
        # columns c .. n - 1 and 4 .. 4 + n - 1: the others are zero in every row from here on
        if piv != c:
            for k in range(8):
                m[c, k], m[piv, k] = m[piv, k], m[c, k]
            det = -det
        pv = m[c, c]
        det *= pv
        for k in range(c, n):
            m[c, k] /= pv
        for k in range(4, 4 + n):
            m[c, k] /= pv
        for r in range(n):
            if r != c and m[r, c] != 0.0:
                f = m[r, c]
                for k in range(c, n):
                    m[r, k] -= f * m[c, k]
                for k in range(4, 4 + n):
                    m[r, k] -= f * m[c, k]
    norm_inv = 0.0
    for r in range(n):
        s = 0.0
        for c in range(n):
            x[r] += m[r, 4 + c] * b[c]
            s += abs(m[r, 4 + c])
        norm_inv = max(norm_inv, s)
    return det, norm_a * norm_inv


@shared
def add_moments(a, V, W, F, rx, ry, rz, dp, dim):
    """Add neighbour j's terms to the matrix A of the module docstring: V = V_j, W = W(x_g - x_j),
    F = dp (grad W)/(x_g - x_j), r = x_g - x_j [m]. Returns (dp grad W, y_j) as 3-tuples. The
    per-neighbour form, for the open boundaries' extrapolation (openbc/buffers.py), which sums
    its fields' right-hand sides beside it; the ghost nodes add GhostSums instead."""
    gw = (F * rx, F * ry, F * rz)
    y = (-rx / dp, -ry / dp, -rz / dp)
    a[0, 0] += V * W
    for u in range(dim):
        a[0, 1 + u] += V * W * y[u]
        a[1 + u, 0] += V * gw[u]
        for w in range(dim):
            a[1 + u, 1 + w] += V * gw[u] * y[w]
    return gw, y


@shared(inline=True)
def ghost_node(b, grid, pos, vel, kind, mode, normal, ndist, with_mode1, tvel, off, ghost):
    """Start the update of sorted particle b: a wall particle's slip velocity and `off` flag reset
    (its own velocity, not dry), ghost[b] set. Returns (whether b takes its density from a ghost
    node now, and the ghost node x_g [m], wrapped into the box, the unit normal n and 2d [m])."""
    if kind[b] == FLUID:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    mb = mode[b]
    tvel[b, 0], tvel[b, 1], tvel[b, 2] = vel[b, 0], vel[b, 1], vel[b, 2]
    off[b] = False
    ghost[b] = mb != 0 and ndist[b] > 0.0
    if not ghost[b] or (mb == 1 and not with_mode1):
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    nx, ny, nz = normal[b, 0], normal[b, 1], normal[b, 2]
    d2 = 2.0 * ndist[b]
    gx, gy, gz = wrap_point(grid, pos[b, 0] + d2 * nx, pos[b, 1] + d2 * ny, pos[b, 2] + d2 * nz)
    return True, gx, gy, gz, nx, ny, nz, d2


@shared(inline=True)
def ghost_sum(s, kernel, pos, vel, rho, mass, kind, j, gx, gy, gz, sx, sy, sz, s2):
    """The GhostSums s of the ghost node x_g with neighbour j (its image shifted by (sx, sy, sz)
    [m]) added: s itself when j is a wall particle or out of reach (s2 = (2h)^2 [m^2])."""
    if kind[j] != FLUID:
        return s
    rx, ry, rz, r2 = image_offset(gx, gy, gz, pos, j, sx, sy, sz)
    if r2 >= s2:
        return s
    r = math.sqrt(r2)
    m = mass[j]
    W = kernel_w(kernel, r)
    F = kernel_f(kernel, r)  # grad W = F (x_g - x_j)
    V = m / rho[j]
    vw = V * W
    vf = V * F
    mf = m * F
    return GhostSums(
        s.vw + vw, s.vw_rx + vw * rx, s.vw_ry + vw * ry, s.vw_rz + vw * rz,
        s.vf_rx + vf * rx, s.vf_ry + vf * ry, s.vf_rz + vf * rz,
        s.vf_xx + vf * rx * rx, s.vf_xy + vf * rx * ry, s.vf_xz + vf * rx * rz,
        s.vf_yy + vf * ry * ry, s.vf_yz + vf * ry * rz, s.vf_zz + vf * rz * rz,
        s.mw + m * W, s.mf_rx + mf * rx, s.mf_ry + mf * ry, s.mf_rz + mf * rz,
        s.vw_ux + vw * vel[j, 0], s.vw_uy + vw * vel[j, 1], s.vw_uz + vw * vel[j, 2],
    )  # fmt: skip


@shared(inline=True)
def ghost_system(s, dp, a, rhs):
    """The dp-scaled system a x = rhs of the module docstring from a ghost node's sums s (a (4, 4)
    and rhs (4,) filled whole; in 2D the z entries are zero)."""
    idp = 1.0 / dp
    a[0, 0], a[0, 1], a[0, 2], a[0, 3] = s.vw, -s.vw_rx * idp, -s.vw_ry * idp, -s.vw_rz * idp
    a[1, 0], a[1, 1], a[1, 2], a[1, 3] = s.vf_rx * dp, -s.vf_xx, -s.vf_xy, -s.vf_xz
    a[2, 0], a[2, 1], a[2, 2], a[2, 3] = s.vf_ry * dp, -s.vf_xy, -s.vf_yy, -s.vf_yz
    a[3, 0], a[3, 1], a[3, 2], a[3, 3] = s.vf_rz * dp, -s.vf_xz, -s.vf_yz, -s.vf_zz
    rhs[0], rhs[1], rhs[2], rhs[3] = s.mw, s.mf_rx * dp, s.mf_ry * dp, s.mf_rz * dp


@shared
def ghost_density(b, md, eos, dim, mode, wall_acc, vel, s, nx, ny, nz, d2, a, rhs, m, x, rho, p, tvel, off):
    """Finish the update of wall particle b from its ghost node's GhostSums s (module docstring;
    a (4, 4), rhs (4,), m (4, 8) and x (4,) scratch): rho [kg/m^3], p [Pa], and for modes 2/3/11
    the slip velocity tvel [m/s] and the dry flag `off`. wall_acc: (N, 3) [m/s^2] or None (fixed
    walls)."""
    mb = mode[b]
    S = -(s.vf_xx + s.vf_yy + s.vf_zz)
    ksum = s.vw
    if mb != 1 and S <= 0.0:  # dry: no fluid in the ghost's support (before the solve it would not use)
        off[b] = True
        rho[b] = md.rho0
        p[b] = 0.0
        tangential(tvel, b, vel[b, 0], vel[b, 1], vel[b, 2], nx, ny, nz)
        return
    if ksum > 0.0:
        shepard = s.mw / ksum
        ghost_system(s, md.dp, a, rhs)
        det, cond = solve_small(a, rhs, dim + 1, m, x)
    else:  # no fluid within reach: A = 0, singular
        shepard, det, cond = md.rho0, 0.0, math.inf
    if mb == 1:
        if abs(det) >= DET_MIN:
            # x_b - x_g = -2 d n, and x[1:] = dp grad rho_g
            rho[b] = x[0] - d2 / md.dp * (x[1] * nx + x[2] * ny + x[3] * nz)
        else:
            rho[b] = shepard
        p[b] = pressure_of(eos, rho[b])
        return
    if ksum < KSUM_MIN:
        rho_g = max(md.rho0, shepard)
    elif abs(det) >= DET_MIN and cond <= COND_MAX:
        rho_g = x[0]
    else:
        rho_g = shepard
    c2 = md.c0 * md.c0
    gn = md.g[0] * nx + md.g[1] * ny + md.g[2] * nz
    if wall_acc is not None:
        gn -= wall_acc[b, 0] * nx + wall_acc[b, 1] * ny + wall_acc[b, 2] * nz
    p_b = c2 * (rho_g - md.rho0) - md.rho0 * gn * d2
    rho[b] = md.rho0 + p_b / c2
    p[b] = pressure_of(eos, rho[b])
    if mb == 11:
        ux, uy, uz = vel[b, 0], vel[b, 1], vel[b, 2]
    else:
        iks = 1.0 / ksum
        ux, uy, uz = s.vw_ux * iks, s.vw_uy * iks, s.vw_uz * iks
        if mb == 2:
            ux = 2.0 * vel[b, 0] - ux
            uy = 2.0 * vel[b, 1] - uy
            uz = 2.0 * vel[b, 2] - uz
    tangential(tvel, b, ux, uy, uz, nx, ny, nz)


@shared
def tangential(tvel, b, ux, uy, uz, nx, ny, nz):
    """tvel[b] = the part of u [m/s] tangential to the unit normal n."""
    un = ux * nx + uy * ny + uz * nz
    tvel[b, 0] = ux - un * nx
    tvel[b, 1] = uy - un * ny
    tvel[b, 2] = uz - un * nz


# the CPU loop's handle on ghost_density, which prunes its None terms: inlined
_ghost_density = jit(inline="always")(ghost_density)


@pjit
def mdbc_update(
    pos, vel, rho, p, mass, kind, mode, normal, ndist, wall_acc, cells, nfluid, grid, kernel, eos, md, dim, with_mode1, tasks,
    tvel, off, ghost,
):  # fmt: skip
    """Set rho [kg/m^3] and p [Pa] (Tait) of every sorted active wall particle with an mDBC mode
    and a normal, and for modes 2/3/11 its viscous velocity tvel [m/s] and `off` flag; ghost[b] says whether b
    takes its density from a ghost node (an mDBC mode and a normal). mode: (N,) int (0 = DBC);
    wall_acc: (N, 3) wall accelerations [m/s^2] or None (fixed walls); with_mode1: False in the
    symplectic corrector, where mode 1 keeps its integrated density (as in DualSPHysics); kernel:
    an AnyKernel (core.kernels.as_any: one compiled update for both kernels); nfluid:
    (N + 1,) fluid among the first k sorted particles (physics.forces.count_fluid); tasks: how
    many parts the blocks of particles are dealt to (the threads)."""
    start, rng, nrng = cells.start, cells.rng, cells.nrng
    n_active = start[start.size - 2]
    h = kernel.h
    s2 = 4.0 * h * h
    blocks = (n_active + BLOCK - 1) // BLOCK
    for task in prange(tasks):
        # blocks dealt out in turn (numba's schedule hands each thread one run of tasks: the walls
        # lie in a few runs of rows); the solver's scratch once per task (four allocations per
        # wall particle made the update 1.5-3x slower)
        a, rhs, m, x = np.empty((4, 4)), np.empty(4), np.empty((4, 8)), np.empty(4)
        for block in range(task, blocks, tasks):
            for b in range(block * BLOCK, min(n_active, (block + 1) * BLOCK)):
                on, gx, gy, gz, nx, ny, nz, d2 = ghost_node(b, grid, pos, vel, kind, mode, normal, ndist, with_mode1, tvel, off, ghost)
                if not on:
                    continue
                c = point_cell(grid, gx, gy, gz)
                s = NO_GHOST_SUMS
                for k in range(nrng[c]):
                    first, end = rng[c, k, 0], rng[c, k, 1]
                    if nfluid[end] == nfluid[first]:
                        continue  # no fluid in the range
                    sx, sy, sz = image_shift(cells, c, k)
                    for j in range(first, end):
                        s = ghost_sum(s, kernel, pos, vel, rho, mass, kind, j, gx, gy, gz, sx, sy, sz, s2)
                _ghost_density(b, md, eos, dim, mode, wall_acc, vel, s, nx, ny, nz, d2, a, rhs, m, x, rho, p, tvel, off)
