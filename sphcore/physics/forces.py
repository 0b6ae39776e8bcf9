"""The fused pair loop: momentum, continuity and density diffusion for every active particle.

Symmetric form over the cell list: each pair is evaluated once, from its lower sorted index i
(the candidates j > i of i's cell), and its share is added to both particles, since the pair
terms are equal and opposite or equal per unit neighbour mass (docs/physics.md §3-5): half the
scan over candidates and half the pair arithmetic of summing each particle's neighbours on its
own (bench/README.md). The rows of cells run in passes whose writes do not collide
(core/passes.py), so the loop runs in parallel without atomics and gives the same bits for the
same inputs, whatever the thread count. The GPU (gpu/pairs.py) gathers each particle's
neighbours instead, with the same per-pair physics: the two agree to rounding. A particle first
collects its neighbours without a branch (`neighbours.within`), then sums over them. The terms
that are on arrive as namedtuples, the ones that are off as None; numba prunes `is not None`
branches at compile time, so a scene pays only for the terms it uses.

Fluid particle a (docs/physics.md §3-4):
    dv_a/dt   = -sum_b m_b [(p_a + p_b)/(rho_a rho_b) + tensile_ab] F_ab r_ab + viscous_a
    drho_a/dt =  rho_a sum_b V_b (v_ab . r_ab) F_ab + D_a
DBC boundary particle a (fluid neighbours only): drho_a/dt = rho_a sum_j V_j (v_aj . r_aj) F_aj;
one with no fluid among its candidates (most of a dry or thick 3D wall) is not visited at all,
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
from numba import get_num_threads, prange

from sphcore.core.codes import FLUID
from sphcore.core.jit import jit, pjit, shared
from sphcore.core.kernels import kernel_f
from sphcore.core.neighbours import any_in_reach, is_periodic, offset, within
from sphcore.core.passes import deal_rows
from sphcore.physics.density_diffusion import ddt_pair, ddt_pairs
from sphcore.physics.no_penetration import NO_SUMS, no_penetration, store_no_penetration
from sphcore.physics.shifting import NO_SHIFT_SUMS, add_shift_pair, own_shift, shift_pair, store_shift_sums
from sphcore.physics.tensile import tensile_pair, tensile_r
from sphcore.physics.viscosity import ETA2, acts_along_velocity, viscous_scalars

# The pair terms of a run, each None when off: kernel (core/kernels.py), visc (viscosity.py), ddt
# (density_diffusion.py), tensile (tensile.py), walls (walls/model.py), shift (shifting.py: the
# Fickian sums or the ALE terms). A new term adds a member here and a parameter of pair_loop,
# in the same place.
Terms = namedtuple("Terms", ["kernel", "visc", "ddt", "tensile", "walls", "shift"])
# What the pair loop fills: ace (N, 3) [m/s^2], drho (N,) [kg/m^3/s], vdt (N,) [1/s], npen
# (N, 3) [m/s] (None without no-penetration) and shift_sums (N, 4) (None unless the shift term
# is on): Fickian grad C [1/m] and div r (NaN: a wall stops the shift), or the ALE terms of
# ace and drho per unit 1/dt
Rates = namedtuple("Rates", ["ace", "drho", "vdt", "npen", "shift_sums"])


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


@shared(inline=True)
def slip_velocity(tvel, j, ui, vi, wi, dx, dy, dz):
    """What the viscous terms of fluid i see of mDBC wall particle j: v_i - tvel_j [m/s] and its
    product with r_ij = (dx, dy, dz) [m], as (dvx, dvy, dvz, vr) (tvel: walls/model.py Walls)."""
    dvx = ui - tvel[j, 0]
    dvy = vi - tvel[j, 1]
    dvz = wi - tvel[j, 2]
    return dvx, dvy, dvz, dvx * dx + dvy * dy + dvz * dz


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
    # one task per thread, its rows by work (numba's schedule is static); the thread count an
    # argument: read in the loop, it would keep numba from caching it
    order, bounds = deal_rows(cells.rows, cells.passes, cells.start, nfluid, get_num_threads())
    pair_loop(st.pos, st.vel, st.rho, irho, st.p, st.mass, st.kind, cells, nfluid, order, bounds, *terms, *rates)


@jit(inline="always")
def _momentum(
    kernel, visc, tensile, walls, fluid_b, b, r, r2, ir, F, dx, dy, dz, dvx, dvy, dvz, vr, ua, va, wa,
    p_a, p_b, irho_a, irho_b, rho_a, rho_b, R_a,
):  # fmt: skip
    """The acceleration of fluid particle a due to particle b per unit m_b [m/s^2 / kg], as a
    vector: r_ab = (dx, dy, dz), v_ab = (dvx, dvy, dvz), vr = v_ab . r_ab, v_a = (ua, va, wa)
    (the viscous terms see an mDBC wall b's slip velocity). For a fluid pair b's is the negative
    of a's."""
    vr_visc = vr
    if visc is not None and walls is not None and not fluid_b:  # the wall's slip velocity
        dvx, dvy, dvz, vr_visc = slip_velocity(walls.tvel, b, ua, va, wa, dx, dy, dz)
    s, s_v = momentum_pair(kernel, visc, tensile, r, r2, ir, F, vr_visc, p_a, p_b, irho_a, irho_b, rho_a, rho_b, R_a)
    if visc is not None and acts_along_velocity(visc):
        return s * dx + s_v * dvx, s * dy + s_v * dvy, s * dz + s_v * dvz
    return s * dx, s * dy, s * dz


@jit(inline="always")
def _ddt(ddt, walls, b, dx, dy, dz, r2, ir, F, rho_a, rho_b, V_b):
    """Boundary neighbour b's part of fluid particle a's DDT [kg/m^3/s] and whether b does not
    enter the sum (the cancellation's test)."""
    if walls is not None and ddt.sums_walls and walls.ghost[b]:
        return ddt_pair(ddt, dx, dy, dz, r2, ir, F, rho_a, rho_b, V_b), False
    return 0.0, True


@pjit
def start_sums(n, ace, drho, vdt, dd, near, npen, walls_seen, shift_sums, stopped):
    """Zero the sums of the pair loop for particles 0 .. n-1: ace, drho, vdt and, where they have
    rows (their terms on), the DDT's dd and near, the no-penetration's npen and walls_seen, the
    shift's shift_sums and stopped. One signature for every combination of terms."""
    for a in prange(n):
        for d in range(3):
            ace[a, d] = 0.0
        drho[a] = 0.0
        vdt[a] = 0.0
        if dd.size:
            dd[a] = 0.0
            near[a] = False
        if npen.size:
            for d in range(3):
                npen[a, d] = 0.0
                walls_seen[a, d] = 0
        if shift_sums.size:
            for d in range(4):
                shift_sums[a, d] = 0.0
            stopped[a] = False


@pjit
def finish_rates(n, rho, cancels, drho, dd, near, npen, walls_seen, shift_sums, stopped):
    """The pair loop's sums into rates for particles 0 .. n-1: drho = rho (the continuity sum) +
    the DDT sum dd (0 next to a boundary neighbour outside its sum where the model `cancels`);
    npen from its sums and counts (store_no_penetration), shift_sums with stopped
    (store_shift_sums). Arrays of terms that are off have no rows."""
    for b in prange(n):
        if dd.size:
            dd_b = dd[b]
            if near[b] and cancels:
                dd_b = 0.0
            drho[b] = rho[b] * drho[b] + dd_b
        else:
            drho[b] = rho[b] * drho[b]
        if npen.size:
            store_no_penetration(b, npen, (npen[b, 0], npen[b, 1], npen[b, 2], walls_seen[b, 0], walls_seen[b, 1], walls_seen[b, 2]))
        if shift_sums.size:
            store_shift_sums(b, shift_sums, (shift_sums[b, 0], shift_sums[b, 1], shift_sums[b, 2], shift_sums[b, 3], stopped[b]))


@pjit
def pair_loop(
    pos, vel, rho, irho, p, mass, kind, cells, nfluid, order, bounds, kernel, visc, ddt, tensile, walls, shift, ace, drho, vdt, npen,
    shift_sums,
):  # fmt: skip
    """The loop of `interact` over plain arrays (irho = 1/rho [m^3/kg]) and the members of Terms
    and Rates; each pass's rows run in the parallel tasks of (order, bounds) (core/passes.py
    deal_rows). Until finish_rates drho holds the continuity sum without its factor rho_a, and
    npen the corrections' sums (their counts in `walls_seen`)."""
    n_active = cells.start[cells.start.size - 2]
    h = kernel.h
    s2 = 4.0 * h * h
    eta2 = ETA2 * h * h
    periodic = is_periodic(cells)
    dd = np.empty(n_active if ddt is not None else 0)  # the DDT sums
    near = np.empty(n_active if ddt is not None else 0, np.bool_)  # a boundary neighbour the DDT does not sum
    walls_seen = np.empty((n_active if npen is not None else 0, 3), np.int64)  # no-penetration: walls per axis
    stopped = np.empty(n_active if shift is not None else 0, np.bool_)  # Fickian: a wall stops the shift
    # the arrays of the terms that are off have no rows: the loops before and after the passes
    # are compiled once for every combination of terms (start_sums, finish_rates), not with each
    # (a parallel loop of its own in here took 12-20% of a new combination's compile)
    if npen is not None:
        npen_rows = npen
    else:
        npen_rows = np.empty((0, 3))
    if shift is not None:
        shift_rows = shift_sums
    else:
        shift_rows = np.empty((0, 4))
    cancels = dd.size > 0  # False without a DDT, typed as a bool (a literal False: another signature)
    if ddt is not None:
        cancels = ddt.cancels
    start_sums(n_active, ace, drho, vdt, dd, near, npen_rows, walls_seen, shift_rows, stopped)
    npass = cells.passes.size - 1
    ntask = (bounds.size - 1) // npass
    for k in range(npass):
        for t in prange(ntask):
            nb = np.empty(cells.most, np.int64)
            r2s = np.empty(cells.most)
            for q_row in range(bounds[k * ntask + t], bounds[k * ntask + t + 1]):
                row = order[q_row]
                # the pairs of sorted particle i with its neighbours j > i, added to both: ace,
                # drho (the continuity sum), vdt, dd (the DDT sum), near (a boundary neighbour
                # outside the DDT's sum), npen and walls_seen (the no-penetration sums),
                # shift_sums and stopped (the shift's sums). Written out here, not inlined from
                # a function of its own: numba copies an inlined function's IR block by block,
                # each copy with the function's whole scope, and inlining this body took 2-3 s
                # of the loop's compile (bench/README.md)
                for i in range(cells.start[cells.rows[row, 0]], cells.start[cells.rows[row, 1]]):
                    fluid_i = kind[i] == FLUID
                    xi, yi, zi = pos[i, 0], pos[i, 1], pos[i, 2]
                    c = cells.cell[i]
                    if fluid_i or any_in_reach(cells, c, nfluid):
                        m = within(xi, yi, zi, -1, pos, cells, c, s2, nb, r2s, i + 1)
                    else:
                        m = 0  # a boundary particle sees fluid only: none in reach
                    ui, vi, wi = vel[i, 0], vel[i, 1], vel[i, 2]
                    rho_i = rho[i]
                    irho_i = irho[i]
                    p_i = p[i]
                    m_i = mass[i]
                    if walls is not None and not fluid_i and walls.off[i]:
                        m_i = 0.0  # a dry mDBC wall particle exerts nothing
                    ax = 0.0
                    ay = 0.0
                    az = 0.0
                    dr = 0.0
                    ddi = 0.0
                    vmax = 0.0
                    near_i = False
                    R_i = tensile_r(p_i, irho_i) if tensile is not None else 0.0
                    # every variable set in the parallel loop set unconditionally: numba would take one set
                    # under `if term is not None` for a reduction across the passes
                    npen_sums = NO_SUMS
                    shift_acc = NO_SHIFT_SUMS
                    dui, dvi, dwi = 0.0, 0.0, 0.0
                    if shift is not None:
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
                        uj, vj, wj = vel[j, 0], vel[j, 1], vel[j, 2]
                        dvx, dvy, dvz = ui - uj, vi - vj, wi - wj
                        vr = dvx * dx + dvy * dy + dvz * dz
                        m_j = mass[j]
                        if walls is not None and not fluid_j and walls.off[j]:
                            m_j = 0.0
                        rho_j = rho[j]
                        irho_j = irho[j]
                        ir = 1.0 / (r2 + eta2)
                        vrF = vr * F  # v_ji . r_ji = v_ij . r_ij: continuity adds on both sides
                        dr += m_j * irho_j * vrF
                        drho[j] += m_i * irho_i * vrF
                        vv = abs(vr) * ir
                        vmax = max(vmax, vv)
                        vdt[j] = max(vdt[j], vv)
                        if fluid_i:
                            ex, ey, ez = _momentum(
                                kernel, visc, tensile, walls, fluid_j, j, r, r2, ir, F, dx, dy, dz, dvx, dvy, dvz, vr, ui, vi, wi,
                                p_i, p[j], irho_i, irho_j, rho_i, rho_j, R_i,
                            )  # fmt: skip
                            ax += m_j * ex
                            ay += m_j * ey
                            az += m_j * ez
                            if fluid_j:  # equal and opposite
                                ace[j, 0] -= m_i * ex
                                ace[j, 1] -= m_i * ey
                                ace[j, 2] -= m_i * ez
                        elif fluid_j:  # i a wall: j sees it from its side
                            R_j = tensile_r(p[j], irho_j) if tensile is not None else 0.0
                            ex, ey, ez = _momentum(
                                kernel, visc, tensile, walls, False, i, r, r2, ir, F, -dx, -dy, -dz, -dvx, -dvy, -dvz, vr, uj, vj, wj,
                                p[j], p_i, irho_j, irho_i, rho_j, rho_i, R_j,
                            )  # fmt: skip
                            ace[j, 0] += m_i * ex
                            ace[j, 1] += m_i * ey
                            ace[j, 2] += m_i * ez
                        if npen is not None and fluid_i != fluid_j:  # a fluid particle and a wall particle
                            w, sign = (j, 1.0) if fluid_i else (i, -1.0)
                            if walls.nopen[w]:  # r and u from the fluid particle's side
                                sx, sy, sz, ux, uy, uz = sign * dx, sign * dy, sign * dz, sign * dvx, sign * dvy, sign * dvz
                                qx, qy, qz, kx, ky, kz = no_penetration(
                                    NO_SUMS, walls.normal, walls.ndist, walls.dp, w, sx, sy, sz, r2, ux, uy, uz
                                )
                                if fluid_i:
                                    n0, n1, n2, n3, n4, n5 = npen_sums
                                    npen_sums = (n0 + qx, n1 + qy, n2 + qz, n3 + kx, n4 + ky, n5 + kz)
                                else:
                                    npen[j, 0] += qx
                                    npen[j, 1] += qy
                                    npen[j, 2] += qz
                                    walls_seen[j, 0] += kx
                                    walls_seen[j, 1] += ky
                                    walls_seen[j, 2] += kz
                        if shift is not None:
                            if fluid_i:
                                vF = m_j * irho_j * F
                                shift_acc = add_shift_pair(
                                    shift_acc, shift, j, fluid_j, kind[j], vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj,
                                    rho_j,
                                )  # fmt: skip
                            if fluid_j:
                                duj, dvj, dwj = own_shift(shift, j)
                                vF = m_i * irho_i * F
                                g0, g1, g2, g3, stop_j = shift_pair(
                                    shift, i, fluid_i, kind[i], vF, -dx, -dy, -dz, r2, duj, dvj, dwj, uj, vj, wj, rho_j, ui, vi, wi, rho_i
                                )
                                shift_sums[j, 0] += g0
                                shift_sums[j, 1] += g1
                                shift_sums[j, 2] += g2
                                shift_sums[j, 3] += g3
                                if stop_j:
                                    stopped[j] = True
                        if ddt is not None:
                            if fluid_i and fluid_j:
                                d_ij, d_ji = ddt_pairs(ddt, dx, dy, dz, r2, ir, F, rho_i, rho_j, m_i * irho_i, m_j * irho_j)
                                ddi += d_ij
                                dd[j] += d_ji
                            elif fluid_i:
                                d_ij, nb_ij = _ddt(ddt, walls, j, dx, dy, dz, r2, ir, F, rho_i, rho_j, m_j * irho_j)
                                ddi += d_ij
                                near_i = near_i or nb_ij
                            else:
                                d_ji, nb_ji = _ddt(ddt, walls, i, -dx, -dy, -dz, r2, ir, F, rho_j, rho_i, m_i * irho_i)
                                dd[j] += d_ji
                                if nb_ji:
                                    near[j] = True
                    ace[i, 0] += ax
                    ace[i, 1] += ay
                    ace[i, 2] += az
                    drho[i] += dr
                    vdt[i] = max(vdt[i], vmax)
                    if ddt is not None:
                        dd[i] += ddi
                        if near_i:
                            near[i] = True
                    if npen is not None:
                        npen[i, 0] += npen_sums[0]
                        npen[i, 1] += npen_sums[1]
                        npen[i, 2] += npen_sums[2]
                        walls_seen[i, 0] += npen_sums[3]
                        walls_seen[i, 1] += npen_sums[4]
                        walls_seen[i, 2] += npen_sums[5]
                    if shift is not None:
                        shift_sums[i, 0] += shift_acc[0]
                        shift_sums[i, 1] += shift_acc[1]
                        shift_sums[i, 2] += shift_acc[2]
                        shift_sums[i, 3] += shift_acc[3]
                        if shift_acc[4]:
                            stopped[i] = True
    finish_rates(n_active, rho, cancels, drho, dd, near, npen_rows, walls_seen, shift_rows, stopped)
