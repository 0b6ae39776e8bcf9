"""What a particle shift changes besides the positions (docs/physics.md §13): one neighbour pass
after the shift of the step is known, adding its corrections to the corrector's rates.
`physics.shifting.correction` picks taylor or volume; the Fickian model's ALE terms (`ale: true`)
are summed here too, since its shift is known only after the corrector's pair loop.
`hold_volume` keeps the fluid's volume sum m/rho when the shift would let it drift."""

import math

import numpy as np
from numba import prange

from sphcore.core.codes import FLUID
from sphcore.core.jit import jit, pjit, shared
from sphcore.core.kernels import kernel_f
from sphcore.core.neighbours import BLOCK, is_periodic, offset, within

TAYLOR, VOLUME, FULL_ALE = 1, 2, 3  # correct_shift's modes (FULL_ALE: the Fickian model's ALE terms)
CORRECTION = {"none": 0, "taylor": TAYLOR, "volume": VOLUME}  # physics.shifting.correction


@shared(inline=True)
def ale_pair(ar, br, ui, vi, wi, rho_i, uj, vj, wj, rho_j):
    """One fluid neighbour's ALE terms (ace x, y, z and drho, per unit 1/dt) from ar = V_j F
    (du_i . r_ij) and br = V_j F (du_j . r_ij): v_j br + v_i (2 ar - br), rho_j br + rho_i (2 ar - br)."""
    ci = 2.0 * ar - br
    return uj * br + ui * ci, vj * br + vi * ci, wj * br + wi * ci, rho_j * br + rho_i * ci


NO_CORRECTION = (0.0, 0.0, 0.0, 0.0)  # what a particle's correction sums start from


@shared(inline=True)
def skips_correction(mode, i, kind, dr):
    """True where particle i gets no correction: not fluid, or not shifted (taylor)."""
    return kind[i] != FLUID or mode == TAYLOR and dr[i, 0] == 0.0 and dr[i, 1] == 0.0 and dr[i, 2] == 0.0


@shared(inline=True)
def correction_pair(sums, mode, i, j, kind, vel, rho, tvel, off, dr, vF, dx, dy, dz):
    """The running sums (du, dv, dw, drho) of particle i's correction (correct_shift's modes) with
    neighbour j's part added; vF = V_j F_ij (grad W = F r), (dx, dy, dz) = r_ij [m]."""
    du, dv, dw, dr_ = sums
    ar = vF * (dr[i, 0] * dx + dr[i, 1] * dy + dr[i, 2] * dz)  # V_j F (dr_i . r_ij)
    if mode == TAYLOR:
        vj = vel if kind[j] == FLUID else tvel
        du += ar * (vj[j, 0] - vel[i, 0])
        dv += ar * (vj[j, 1] - vel[i, 1])
        dw += ar * (vj[j, 2] - vel[i, 2])
        dr_ += ar * (rho[j] - rho[i])
    elif kind[j] == FLUID or mode == FULL_ALE and not off[j]:
        # a wall is not shifted (du_j = 0); its share of the kernel counts in the ALE terms
        br = vF * (dr[j, 0] * dx + dr[j, 1] * dy + dr[j, 2] * dz) if kind[j] == FLUID else 0.0
        a0, a1, a2, a3 = ale_pair(ar, br, vel[i, 0], vel[i, 1], vel[i, 2], rho[i], vel[j, 0], vel[j, 1], vel[j, 2], rho[j])
        dr_ += a3
        if mode == FULL_ALE:
            du += a0
            dv += a1
            dw += a2
    return du, dv, dw, dr_


@shared(inline=True)
def store_correction(i, ace, drho, inv_dt, sums):
    """Particle i's correction sums into its rates, times inv_dt [1/s]."""
    ace[i, 0] += inv_dt * sums[0]
    ace[i, 1] += inv_dt * sums[1]
    ace[i, 2] += inv_dt * sums[2]
    drho[i] += inv_dt * sums[3]


@pjit
def correct_shift(kernel, pos, vel, rho, mass, kind, tvel, off, cells, dr, ace, drho, inv_dt, mode):
    """What the shift dr (N, 3) [m] of the sorted active fluid changes in the rates (ace, drho), as
    change x inv_dt [1/s], so that the corrector carries it with the step, in one neighbour pass
    after the shift is known (per pair: correction_pair; on the GPU: gpu/shifting.py); mode
    (CORRECTION, or FULL_ALE):
    - taylor: Lind et al. (2012)'s correction of what a shifted particle carries to its new
      place, phi_a' = phi_a + dr_a . grad phi_a with grad phi_a = sum_b V_b (phi_b - phi_a)
      grad_a W_ab, for v and rho, over every neighbour (walls with the velocity the viscous terms
      see, tvel (N, 3) [m/s]);
    - FULL_ALE: the ALE terms of Sun et al. (2019) with du = dr/dt, as the pair loop's `Ale` term
      sums them for the advanced model (wall neighbours with du = 0; a dry mDBC wall, off, not);
    - volume: their continuity term alone, over the fluid neighbours."""
    n_active = cells.start[cells.start.size - 2]
    s2 = 4.0 * kernel.h * kernel.h
    periodic = is_periodic(cells)
    for block in prange((n_active + BLOCK - 1) // BLOCK):
        nb = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n_active, (block + 1) * BLOCK)):
            if skips_correction(mode, i, kind, dr):
                continue
            m = within(pos[i, 0], pos[i, 1], pos[i, 2], i, pos, cells, cells.cell[i], s2, nb, r2s)
            sums = NO_CORRECTION
            for q in range(m):
                j = nb[q]
                dx, dy, dz = offset(periodic, cells, pos[i, 0], pos[i, 1], pos[i, 2], pos, j)
                vF = mass[j] / rho[j] * kernel_f(kernel, math.sqrt(r2s[q]))
                sums = correction_pair(sums, mode, i, j, kind, vel, rho, tvel, off, dr, vF, dx, dy, dz)
            store_correction(i, ace, drho, inv_dt, sums)


@shared(inline=True)
def volume_rates(i, kind, rho, mass, drho):
    """Particle i's (m drho / rho^2 [m^3/s], m / rho [m^3]): its volume rate and volume (zeros
    unless fluid), what hold_volume sums."""
    if kind[i] != FLUID:
        return 0.0, 0.0
    return mass[i] * drho[i] / (rho[i] * rho[i]), mass[i] / rho[i]


@shared(inline=True)
def hold_particle(i, kind, rho, drho, k):
    """drho_i -= k rho_i for fluid particle i (k [1/s]: the net volume rate over the volume)."""
    if kind[i] == FLUID:
        drho[i] -= k * rho[i]


@jit
def hold_volume(n_active, kind, rho, mass, drho):
    """Remove the net volume rate of the density rates drho [kg/m^3/s] of the sorted active fluid:
    drho_a -= k rho_a with k = sum_b m_b drho_b / rho_b^2 / sum_b m_b / rho_b [1/s], so that the
    fluid volume sum m/rho does not change with the step (`physics.shifting.hold_volume`; the
    sums in particle order; on the GPU by blocks: gpu/shifting.py)."""
    net, vol = 0.0, 0.0
    for i in range(n_active):
        a, b = volume_rates(i, kind, rho, mass, drho)
        net += a
        vol += b
    k = net / vol
    for i in range(n_active):
        hold_particle(i, kind, rho, drho, k)
