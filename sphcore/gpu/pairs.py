"""The pair loop on the GPU: one thread per sorted active particle, gathering over the
neighbour rows of its cell in the order of the CPU's ranges (core/neighbours.py row_range), with
the CPU's per-pair physics (physics/forces.py momentum_pair, physics/density_diffusion.py
ddt_pair, core/kernels.py kernel_f), so that it fills the same ace, drho and vdt
(physics/forces.py's docstring has the equations). No atomics and no neighbour list.

The terms are compiled into the kernel as constants (a kernel per run's terms, memoised): a
term that is off is None there and its branch is pruned, as on the CPU, and no None is passed
to a kernel (a GPU refuses it as an argument)."""

import functools
import math

from numba import cuda

from sphcore.core.codes import FLUID
from sphcore.core.kernels import kernel_f
from sphcore.core.neighbours import adjacent, row_range
from sphcore.physics.density_diffusion import ddt_pair
from sphcore.physics.eos import pressure_of
from sphcore.physics.forces import momentum_pair, store_rates, tensile_r
from sphcore.physics.viscosity import ETA2, acts_along_velocity


@functools.cache
def pair_kernel(kernel, visc, ddt, tensile):
    """The kernel pairs(pos, vel, rho, irho, p, mass, kind, start, cell, nfluid, n, div, period,
    n_active, ace, drho, vdt) of these terms (namedtuples of floats; None: off); nfluid: the
    fluid among the first k sorted particles (gpu.sort.count_fluid), so that a boundary particle
    visits only the rows that hold fluid, as any_in_reach spares the CPU's the dry ones."""
    h = kernel.h
    s2 = 4.0 * h * h
    eta2 = ETA2 * h * h

    @cuda.jit
    def pairs(pos, vel, rho, irho, p, mass, kind, start, cell, nfluid, n, div, period, n_active, ace, drho, vdt):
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
        near_bound = False
        for oz in range(-div[2], div[2] + 1):
            z, iz, on_z = adjacent(cz, oz, n[2], period[2])
            for oy in range(-div[1], div[1] + 1):
                y, iy, on_y = adjacent(cy, oy, ny, period[1])
                if not (on_z and on_y):
                    continue
                row = nx * (y + ny * z)
                for seg in range(3):
                    first, end, ix, on = row_range(seg, start, row, cx, div[0], nx, period[0])
                    if not on or not (fluid_i or nfluid[end] > nfluid[first]):
                        continue  # a boundary particle sees fluid only: rows without any are skipped
                    sx, sy, sz = ix * period[0], iy * period[1], iz * period[2]
                    for j in range(first, end):
                        dx = xi - pos[j, 0] - sx
                        dy = yi - pos[j, 1] - sy
                        dz = zi - pos[j, 2] - sz
                        r2 = dx * dx + dy * dy + dz * dz
                        fluid_j = kind[j] == FLUID
                        if r2 >= s2 or j == i or not (fluid_i or fluid_j):
                            continue
                        r = math.sqrt(r2)
                        F = kernel_f(kernel, r)
                        dvx, dvy, dvz = ui - vel[j, 0], vi - vel[j, 1], wi - vel[j, 2]
                        vr = dvx * dx + dvy * dy + dvz * dz
                        m_j, rho_j, irho_j = mass[j], rho[j], irho[j]
                        ir = 1.0 / (r2 + eta2)
                        dr += m_j * irho_j * vr * F
                        vmax = max(vmax, abs(vr) * ir)
                        if not fluid_i:
                            continue
                        s, s_v = momentum_pair(kernel, visc, tensile, r, r2, ir, F, vr, p_i, p[j], irho_i, irho_j, rho_i, rho_j, R_i)
                        if visc is not None and acts_along_velocity(visc):
                            ax += m_j * s_v * dvx
                            ay += m_j * s_v * dvy
                            az += m_j * s_v * dvz
                        s *= m_j
                        ax += s * dx
                        ay += s * dy
                        az += s * dz
                        if ddt is not None:
                            if fluid_j:
                                dd += ddt_pair(ddt, dx, dy, dz, r2, ir, F, rho_i, rho_j, m_j * irho_j)
                            else:
                                near_bound = True
        store_rates(i, ddt, near_bound, rho_i, ax, ay, az, dr, dd, vmax, ace, drho, vdt)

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
