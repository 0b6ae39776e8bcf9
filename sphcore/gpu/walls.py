"""The mDBC wall update on the GPU: one thread per sorted active particle running the CPU's own
steps of walls/ghosts.py (ghost_node, ghost_sum over the fluid near the ghost node, in the order
of the CPU's neighbour table, then ghost_density), so that it sets the same rho, p, tvel, off
and ghost (walls/ghosts.py's docstring has the method). The system and the solver's scratch
live in the thread's local memory.

The kernel is built per kernel function, EOS, wall constants, dimension and whether walls move
(memoised), which enter as constants, as in gpu/pairs.py; moving walls bring their
accelerations (the pressure clone's a_b)."""

import functools

from numba import cuda, float64

from sphcore.core.neighbours import Grid, cell_coords, cell_range
from sphcore.gpu.arrays import optional
from sphcore.walls.ghosts import NO_GHOST_SUMS, Mdbc, ghost_density, ghost_node, ghost_sum


def wall_constants(md: Mdbc) -> Mdbc:
    """md with its g as a tuple of floats: a constant a kernel can hold."""
    return Mdbc(float(md.dp), float(md.c0), float(md.rho0), tuple(float(v) for v in md.g))


@functools.cache
def ghost_kernel(kernel, eos, md, dim, moving):
    """The kernel ghosts(pos, vel, rho, irho, p, mass, kind, mode, normal, ndist, wall_acc, start,
    nfluid, lo, cs, n, period, div, nq, n_active, with_mode1, tvel, off, ghost) of
    walls/ghosts.py mdbc_update for these constants (md: wall_constants(); wall_acc is read only
    when `moving`); irho = 1/rho is kept current for the particles whose density it sets;
    nfluid, nq: as for gpu/pairs.py pair_kernel (ranges without fluid add nothing and are
    skipped)."""
    s2 = 4.0 * kernel.h * kernel.h
    acc_of = optional(moving)

    @cuda.jit
    def ghosts(pos, vel, rho, irho, p, mass, kind, mode, normal, ndist, wall_acc, start, nfluid, lo, cs, n, period, div, nq,
               n_active, with_mode1, tvel, off, ghost):  # fmt: skip
        b = cuda.grid(1)
        if b >= n_active:
            return
        grid = Grid(lo, cs, n, period, div)
        on, gx, gy, gz, nx, ny, nz, d2 = ghost_node(b, grid, pos, vel, kind, mode, normal, ndist, with_mode1, tvel, off, ghost)
        if not on:
            return
        cx, cy, cz = cell_coords(grid, gx, gy, gz)
        s = NO_GHOST_SUMS
        for q in range(nq):
            first, end, ix, iy, iz, ok = cell_range(q, cx, cy, cz, start, n, div, period)
            if not ok or nfluid[end] == nfluid[first]:
                continue
            sx, sy, sz = ix * period[0], iy * period[1], iz * period[2]
            for j in range(first, end):
                s = ghost_sum(s, kernel, pos, vel, rho, mass, kind, j, gx, gy, gz, sx, sy, sz, s2)
        a = cuda.local.array((4, 4), float64)
        rhs = cuda.local.array(4, float64)
        m = cuda.local.array((4, 8), float64)
        x = cuda.local.array(4, float64)
        ghost_density(b, md, eos, dim, mode, acc_of(wall_acc), vel, s, nx, ny, nz, d2, a, rhs, m, x, rho, p, tvel, off)
        irho[b] = 1.0 / rho[b]

    return ghosts
