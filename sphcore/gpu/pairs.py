"""The pair loop on the GPU: one thread per sorted active particle, gathering over the
neighbour ranges of its cell in the order of the CPU's table (core/neighbours.py cell_range),
with the CPU's per-pair physics (physics/forces.py momentum_pair and slip_velocity,
physics/density_diffusion.py ddt_pair, physics/no_penetration.py, core/kernels.py kernel_f), so
that it fills the same ace, drho, vdt and npen to rounding (physics/forces.py's docstring has
the equations, the mDBC walls' part included; the CPU evaluates each pair once for both
particles, so it sums them in another order). No atomics and no neighbour list.

The terms are compiled into the kernel as constants (a kernel per run's terms, memoised): a
term that is off is None there and its branch is pruned, as on the CPU, and no None is passed
to a kernel (a GPU refuses it as an argument): the wall arrays of a run without mDBC are
one-element placeholders that the kernel never reads."""

import functools
import math
from collections import namedtuple

from numba import cuda

from sphcore.core.codes import FLUID
from sphcore.core.jit import shared
from sphcore.core.kernels import kernel_f
from sphcore.core.neighbours import cell_range, image_offset
from sphcore.physics.density_diffusion import ddt_pair
from sphcore.physics.eos import pressure_of
from sphcore.physics.forces import momentum_pair, slip_velocity
from sphcore.physics.no_penetration import NO_SUMS, no_penetration, store_no_penetration
from sphcore.physics.shifting import NO_SHIFT_SUMS, Ale, add_shift_pair, own_shift, store_shift_sums
from sphcore.physics.tensile import tensile_r
from sphcore.physics.viscosity import ETA2, acts_along_velocity

# The mDBC walls as the pair kernel is built for them (None: DBC walls): dp [m], and whether
# some wall asks for no-penetration
WallTerm = namedtuple("WallTerm", ["dp", "nopen"])


@shared
def store_rates(i, ddt, near_bound, rho_i, ax, ay, az, dr, dd, vmax, ace, drho, vdt):
    """What a particle's gather found, into the rates of particle i: ace = (ax, ay, az), drho =
    rho_i dr (the continuity sum) + dd (the DDT, cancelled near a boundary where the model says
    so), vdt = vmax."""
    ace[i, 0] = ax
    ace[i, 1] = ay
    ace[i, 2] = az
    if ddt is not None:
        if near_bound and ddt.cancels:
            dd = 0.0
        drho[i] = rho_i * dr + dd
    else:
        drho[i] = rho_i * dr
    vdt[i] = vmax


@cuda.jit(device=True)
def _ale_term(dr):
    """The pair loop's ALE term over the shift dr (N, 3) [m] of the step."""
    return Ale(dr)


@functools.cache
def pair_kernel(kernel, visc, ddt, tensile, walls=None, shift=None, ale=False):
    """The kernel pairs(pos, vel, rho, irho, p, mass, kind, start, cell, nfluid, n, div, period,
    nq, n_active, tvel, off, ghost, nopen, normal, ndist, ace, drho, vdt, npen, shift_sums,
    shift_dr) of these terms (namedtuples of floats; None: off; walls: a WallTerm or None;
    shift: the Fickian term of physics/shifting.py or None; ale: the advanced model's ALE terms
    are summed, from the shift of the step shift_dr (N, 3) [m], a placeholder otherwise).
    nfluid: the fluid among the first k sorted particles (gpu.sort.count_fluid), so that a
    boundary particle visits only the ranges that hold fluid, as any_in_reach spares the CPU's
    the dry ones; nq: n_ranges of the grid; tvel, off, ghost: what walls/model.py Walls holds; nopen, normal, ndist: the
    state's wall arrays (aux nopen, normal, normal_dist); npen, shift_sums: the no-penetration and
    shifting outputs (physics/forces.py Rates)."""
    h = kernel.h
    s2 = 4.0 * h * h
    eta2 = ETA2 * h * h
    mdbc = walls is not None
    with_npen = mdbc and walls.nopen
    dp = walls.dp if mdbc else 0.0
    ddt_walls = ddt is not None and mdbc and ddt.sums_walls
    with_shift = shift is not None or ale
    if ale:
        term_of = _ale_term
    else:

        @cuda.jit(device=True)
        def term_of(dr):
            return shift

    @cuda.jit
    def pairs(pos, vel, rho, irho, p, mass, kind, start, cell, nfluid, n, div, period, nq, n_active,
              tvel, off, ghost, nopen, normal, ndist, ace, drho, vdt, npen, shift_sums, shift_dr):  # fmt: skip
        i = cuda.grid(1)
        if i >= n_active:
            return
        fluid_i = kind[i] == FLUID
        xi, yi, zi = pos[i, 0], pos[i, 1], pos[i, 2]
        ui, vi, wi = vel[i, 0], vel[i, 1], vel[i, 2]
        rho_i, irho_i, p_i = rho[i], irho[i], p[i]
        R_i = tensile_r(p_i, irho_i) if tensile is not None else 0.0
        nx, ny = n[0], n[1]
        c = cell[i]
        cx, cy, cz = c % nx, (c // nx) % ny, c // (nx * ny)
        ax, ay, az, dr, dd, vmax = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        npen_sums = NO_SUMS
        near_bound = False
        shift_acc = NO_SHIFT_SUMS
        sh = term_of(shift_dr)
        if with_shift:
            dui, dvi, dwi = own_shift(sh, i)
        for q in range(nq):
            first, end, ix, iy, iz, on = cell_range(q, cx, cy, cz, start, n, div, period)
            if not on or not (fluid_i or nfluid[end] > nfluid[first]):
                continue  # a boundary particle sees fluid only: ranges without any are skipped
            sx, sy, sz = ix * period[0], iy * period[1], iz * period[2]
            for j in range(first, end):
                dx, dy, dz, r2 = image_offset(xi, yi, zi, pos, j, sx, sy, sz)
                fluid_j = kind[j] == FLUID
                if r2 >= s2 or j == i or not (fluid_i or fluid_j):
                    continue
                r = math.sqrt(r2)
                F = kernel_f(kernel, r)
                dvx, dvy, dvz = ui - vel[j, 0], vi - vel[j, 1], wi - vel[j, 2]
                vr = dvx * dx + dvy * dy + dvz * dz
                m_j, rho_j, irho_j = mass[j], rho[j], irho[j]
                if mdbc and not fluid_j and off[j]:
                    m_j = 0.0  # a dry mDBC wall particle exerts nothing
                ir = 1.0 / (r2 + eta2)
                dr += m_j * irho_j * vr * F
                vmax = max(vmax, abs(vr) * ir)
                if not fluid_i:
                    continue
                vr_visc = vr
                if visc is not None and mdbc and not fluid_j:  # the wall's slip velocity
                    dvx, dvy, dvz, vr_visc = slip_velocity(tvel, j, ui, vi, wi, dx, dy, dz)
                s, s_v = momentum_pair(kernel, visc, tensile, r, r2, ir, F, vr_visc, p_i, p[j], irho_i, irho_j, rho_i, rho_j, R_i)
                if visc is not None and acts_along_velocity(visc):
                    ax += m_j * s_v * dvx
                    ay += m_j * s_v * dvy
                    az += m_j * s_v * dvz
                s *= m_j
                ax += s * dx
                ay += s * dy
                az += s * dz
                if with_npen and not fluid_j and nopen[j]:
                    ux, uy, uz = ui - vel[j, 0], vi - vel[j, 1], wi - vel[j, 2]
                    npen_sums = no_penetration(npen_sums, normal, ndist, dp, j, dx, dy, dz, r2, ux, uy, uz)
                if with_shift:
                    vF, uj, vj, wj = m_j * irho_j * F, vel[j, 0], vel[j, 1], vel[j, 2]
                    shift_acc = add_shift_pair(
                        shift_acc, sh, j, fluid_j, kind[j], vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j
                    )
                if ddt is not None:
                    if fluid_j or (ddt_walls and ghost[j]):
                        dd += ddt_pair(ddt, dx, dy, dz, r2, ir, F, rho_i, rho_j, m_j * irho_j)
                    else:
                        near_bound = True
        store_rates(i, ddt, near_bound, rho_i, ax, ay, az, dr, dd, vmax, ace, drho, vdt)
        if with_npen:
            store_no_penetration(i, npen, npen_sums)
        if with_shift:
            store_shift_sums(i, shift_sums, shift_acc)

    return pairs


@functools.cache
def pressure_kernel(eos):
    """The kernel pressures(rho, p, irho): p = the EOS's pressure of rho [Pa], irho = 1/rho."""

    @cuda.jit
    def pressures(rho, p, irho):
        i = cuda.grid(1)
        if i < rho.size:
            p[i] = pressure_of(eos, rho[i])
            irho[i] = 1.0 / rho[i]

    return pressures
