"""The fused pair loop: momentum, continuity and density diffusion for every active particle.

Gather form over the cell list: each particle sums its own neighbours, so the loop runs in
parallel without atomics and gives the same bits for the same inputs, whatever the thread count.
The parallel loop runs over blocks of BLOCK particles that share one neighbour buffer: a
particle first collects its neighbours without a branch (`neighbours.within`), then sums over
them. The terms that are on arrive as namedtuples, the ones that are off as None; numba prunes
`is not None` branches at compile time, so a scene pays only for the terms it uses.

Fluid particle a (docs/physics.md §3-4):
    dv_a/dt   = -sum_b m_b [(p_a + p_b)/(rho_a rho_b) + tensile_ab] F_ab r_ab + viscous_a
    drho_a/dt =  rho_a sum_b V_b (v_ab . r_ab) F_ab + D_a
DBC boundary particle a (fluid neighbours only): drho_a/dt = rho_a sum_j V_j (v_aj . r_aj) F_aj;
one with no fluid among its candidates (most of a dry or thick 3D wall) is not gathered at all,
found from `nfluid` (count_fluid) without looking at the candidates.
Also per particle: vdt_a = max_b |v_ab . r_ab| / (r^2 + eta^2) [1/s], the viscous part of the
CFL time step (integrators.variable_dt multiplies it by h).

The terms arrive as one `Terms` tuple (kernel, viscosity, DDT, tensile, walls, shift); `interact`
passes its members to the jitted loop as arguments, where an absent one (None) is pruned.

mDBC walls (walls/model.py) enter through `walls` (None without mDBC). A wall particle that is
off (dry) has its mass set to zero, as DualSPHysics does: it exerts no force and no continuity or
Molteni term, but it still counts as a boundary neighbour (the DDT cancellation) and still
corrects penetration. The viscous terms see a wall's slip velocity tvel instead of its own
(continuity keeps the wall's real velocity). Density diffusion across walls: with DBC walls
`molteni` and `fourtakas` cancel the whole term of a fluid particle with a boundary neighbour;
with mDBC walls (`ghost`) Molteni sums them with their ghost-interpolated density (Fourtakas
still cancels); `fourtakas_full` skips boundary neighbours.
Particle shifting (shifting.py) enters through `shift`: the Fickian model's grad C and div r,
or the advanced model's ALE terms, written to `shift_sums` (None when neither is on).
The no-penetration correction (physics/no_penetration.py) is collected into `npen` (an output
array, None unless a wall asks for it; NaN where nothing applies): numba's parallel loops do
not write back into arrays reached through a tuple argument (checked with numba 0.6x).
"""

from collections import namedtuple

import numpy as np
from numba import prange

from sphcore.core.codes import FLUID
from sphcore.core.jit import jit, pjit, shared
from sphcore.core.kernels import kernel_f, kernel_w
from sphcore.core.neighbours import BLOCK, any_in_reach, is_periodic, offset, within
from sphcore.physics.density_diffusion import cancels_near_boundary, ddt_pair, sums_mdbc_walls
from sphcore.physics.no_penetration import NO_SUMS, no_penetration, store_no_penetration
from sphcore.physics.shifting import NO_SHIFT_SUMS, add_shift_pair, own_shift, store_shift_sums
from sphcore.physics.viscosity import ETA2, acts_along_velocity, viscous_scalars

# Monaghan (2000) tensile correction (cubic spline only): inv_wdp = 1 / W(h / 1.5)
Tensile = namedtuple("Tensile", ["inv_wdp"])
# The pair terms of a run, each None when off: kernel (core/kernels.py), visc (viscosity.py), ddt
# (density_diffusion.py), tensile (above), walls (walls/model.py), shift (shifting.py: the
# Fickian sums or the ALE terms). A new term adds a member
# here and a parameter of pair_loop, in the same place.
Terms = namedtuple("Terms", ["kernel", "visc", "ddt", "tensile", "walls", "shift"])
# What the pair loop fills: ace (N, 3) [m/s^2], drho (N,) [kg/m^3/s], vdt (N,) [1/s], npen
# (N, 3) [m/s] (None without no-penetration) and shift_sums (N, 4) (None unless the shift term
# is on): Fickian grad C [1/m] and div r (NaN: a wall stops the shift), or the ALE terms of
# ace and drho per unit 1/dt
Rates = namedtuple("Rates", ["ace", "drho", "vdt", "npen", "shift_sums"])


@shared
def tensile_r(p, irho):
    """Monaghan's R of a particle at pressure p [Pa] and 1/rho [m^3/kg]: 0.01 p/rho^2 under
    compression, -0.2 p/rho^2 under tension."""
    return (0.01 if p > 0.0 else -0.2) * p * irho * irho


@shared
def tensile_pair(tensile, kernel, r, R_i, R_j):
    """The tensile correction of a pair at distance r [m], (R_i + R_j) (W(r) / W(dp'))^4, added
    to (p_i + p_j)/(rho_i rho_j)."""
    fab = kernel_w(kernel, r) * tensile.inv_wdp
    fab2 = fab * fab
    return (R_i + R_j) * fab2 * fab2


@shared
def momentum_pair(kernel, visc, tensile, r, r2, ir, F, vr, p_i, p_j, irho_i, irho_j, rho_i, rho_j, R_i):
    """The acceleration of fluid particle i due to particle j per unit m_j, as (s, s_v): s along
    r_ij [1/(kg s^2)] (pressure, tensile correction, the viscous part along r) and s_v along
    v_ij (laminar viscosity; 0 otherwise). F = F(r) of the kernel, ir = 1/(r^2 + eta^2), vr =
    v_ij . r_ij with the velocity the viscous term sees, R_i = tensile_r of i (unused without
    the tensile correction)."""
    pij = (p_i + p_j) * irho_i * irho_j
    if tensile is not None:
        pij += tensile_pair(tensile, kernel, r, R_i, tensile_r(p_j, irho_j))
    s = -pij * F
    s_v = 0.0
    if visc is not None:
        s_r, s_v = viscous_scalars(visc, vr, r2, ir, F, rho_i, rho_j)
        s += s_r
    return s, s_v


@shared
def store_rates(i, ddt, near_bound, rho_i, ax, ay, az, dr, dd, vmax, ace, drho, vdt):
    """What a particle's gather found, into the rates of particle i: ace = (ax, ay, az), drho =
    rho_i dr (the continuity sum) + dd (the DDT, cancelled near a boundary where the model says
    so), vdt = vmax."""
    ace[i, 0] = ax
    ace[i, 1] = ay
    ace[i, 2] = az
    if ddt is not None:
        if near_bound and cancels_near_boundary(ddt):
            dd = 0.0
        drho[i] = rho_i * dr + dd
    else:
        drho[i] = rho_i * dr
    vdt[i] = vmax


@shared(inline=True)
def slip_velocity(tvel, j, ui, vi, wi, dx, dy, dz):
    """What the viscous terms of fluid i see of mDBC wall particle j: v_i - tvel_j [m/s] and its
    product with r_ij = (dx, dy, dz) [m], as (dvx, dvy, dvz, vr) (tvel: walls/model.py Walls)."""
    dvx = ui - tvel[j, 0]
    dvy = vi - tvel[j, 1]
    dvz = wi - tvel[j, 2]
    return dvx, dvy, dvz, dvx * dx + dvy * dy + dvz * dz


# the CPU loop's handle on store_rates, which prunes its None term: inlined (a call cost 2% in 2D)
_store_rates = jit(inline="always")(store_rates)


@jit
def count_fluid(kind, nfluid):
    """nfluid[k] = number of fluid particles among the sorted particles 0 .. k-1 (nfluid: N + 1)."""
    nfluid[0] = 0
    for k in range(kind.size):
        nfluid[k + 1] = nfluid[k] + (kind[k] == FLUID)


def interact(state, cells, nfluid, terms: Terms, rates: Rates):
    """Fill `rates` for the sorted active particles of `state` (pos, vel, rho, p, mass, kind):
    ace [m/s^2] (gravity excluded), drho [kg/m^3/s], vdt [1/s] and, with npen, the
    no-penetration corrections [m/s] (NaN: none). nfluid: (N + 1,) from count_fluid."""
    st = state
    # 1/rho once per particle, not once per pair (the same bits: numpy rounds it as a division)
    irho = np.reciprocal(st.rho)
    pair_loop(st.pos, st.vel, st.rho, irho, st.p, st.mass, st.kind, cells, nfluid, *terms, *rates)


@pjit
def pair_loop(
    pos, vel, rho, irho, p, mass, kind, cells, nfluid, kernel, visc, ddt, tensile, walls, shift, ace, drho, vdt, npen, shift_sums
):
    """The loop of `interact` over plain arrays (irho = 1/rho [m^3/kg]) and the members of Terms
    and Rates."""
    n_active = cells.start[cells.start.size - 2]
    h = kernel.h
    s2 = 4.0 * h * h
    eta2 = ETA2 * h * h
    periodic = is_periodic(cells)
    for block in prange((n_active + BLOCK - 1) // BLOCK):
        nb = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n_active, (block + 1) * BLOCK)):
            fluid_i = kind[i] == FLUID
            xi, yi, zi = pos[i, 0], pos[i, 1], pos[i, 2]
            c = cells.cell[i]
            if fluid_i or any_in_reach(cells, c, nfluid):
                m = within(xi, yi, zi, i, pos, cells, c, s2, nb, r2s)
            else:
                m = 0  # a boundary particle sees fluid only: none in reach
            ui, vi, wi = vel[i, 0], vel[i, 1], vel[i, 2]
            rho_i = rho[i]
            irho_i = irho[i]
            p_i = p[i]
            ax = 0.0
            ay = 0.0
            az = 0.0
            dr = 0.0
            dd = 0.0
            vmax = 0.0
            near_bound = False
            R_i = tensile_r(p_i, irho_i) if tensile is not None else 0.0
            npen_sums = NO_SUMS
            if shift is not None:
                shift_acc = NO_SHIFT_SUMS
                dui, dvi, dwi = own_shift(shift, i)
            for q in range(m):
                j = nb[q]
                fluid_j = kind[j] == FLUID
                if not (fluid_i or fluid_j):
                    continue  # no boundary-boundary interaction
                dx, dy, dz = offset(periodic, cells, xi, yi, zi, pos, j)
                r2 = r2s[q]
                r = np.sqrt(r2)
                F = kernel_f(kernel, r)
                dvx = ui - vel[j, 0]
                dvy = vi - vel[j, 1]
                dvz = wi - vel[j, 2]
                vr = dvx * dx + dvy * dy + dvz * dz
                m_j = mass[j]
                if walls is not None and not fluid_j and walls.off[j]:
                    m_j = 0.0  # a dry mDBC wall particle exerts nothing
                rho_j = rho[j]
                irho_j = irho[j]
                ir = 1.0 / (r2 + eta2)
                dr += m_j * irho_j * vr * F
                vmax = max(vmax, abs(vr) * ir)
                if not fluid_i:
                    continue
                vr_visc = vr
                if visc is not None and walls is not None and not fluid_j:  # the wall's slip velocity
                    dvx, dvy, dvz, vr_visc = slip_velocity(walls.tvel, j, ui, vi, wi, dx, dy, dz)
                s, s_v = momentum_pair(kernel, visc, tensile, r, r2, ir, F, vr_visc, p_i, p[j], irho_i, irho_j, rho_i, rho_j, R_i)
                if visc is not None and acts_along_velocity(visc):
                    ax += m_j * s_v * dvx
                    ay += m_j * s_v * dvy
                    az += m_j * s_v * dvz
                s *= m_j  # s: the acceleration along r_ab
                ax += s * dx
                ay += s * dy
                az += s * dz
                if npen is not None and not fluid_j and walls.nopen[j]:
                    ux, uy, uz = ui - vel[j, 0], vi - vel[j, 1], wi - vel[j, 2]
                    npen_sums = no_penetration(npen_sums, walls.normal, walls.ndist, walls.dp, j, dx, dy, dz, r2, ux, uy, uz)
                if shift is not None:
                    vF, uj, vj, wj = m_j * irho_j * F, vel[j, 0], vel[j, 1], vel[j, 2]
                    shift_acc = add_shift_pair(
                        shift_acc, shift, j, fluid_j, kind[j], vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j
                    )
                if ddt is not None:
                    if fluid_j or (walls is not None and sums_mdbc_walls(ddt) and walls.ghost[j]):
                        dd += ddt_pair(ddt, dx, dy, dz, r2, ir, F, rho_i, rho_j, m_j * irho_j)
                    else:
                        near_bound = True
            _store_rates(i, ddt, near_bound, rho_i, ax, ay, az, dr, dd, vmax, ace, drho, vdt)
            if npen is not None:
                store_no_penetration(i, npen, npen_sums)
            if shift is not None:
                store_shift_sums(i, shift_sums, shift_acc)
