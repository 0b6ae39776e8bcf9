"""What a particle shift changes besides the positions (docs/physics.md §13): one neighbour pass
after the shift of the step is known, adding its corrections to the corrector's rates.
`physics.shifting.correction` picks taylor or volume; the Fickian model's ALE terms (`ale: true`)
are summed here too, since its shift is known only after the corrector's pair loop.
`hold_volume` keeps the fluid's volume sum m/rho when the shift would let it drift."""

import math

import numpy as np
from numba import prange

from sphcore.core.codes import FLUID
from sphcore.core.jit import jit, pjit
from sphcore.core.kernels import kernel_f
from sphcore.core.neighbours import BLOCK, is_periodic, offset, within

TAYLOR, VOLUME, FULL_ALE = 1, 2, 3  # correct_shift's modes (FULL_ALE: the Fickian model's ALE terms)
CORRECTION = {"none": 0, "taylor": TAYLOR, "volume": VOLUME}  # physics.shifting.correction


@jit(inline="always")
def ale_pair(ar, br, ui, vi, wi, rho_i, uj, vj, wj, rho_j):
    """One fluid neighbour's ALE terms (ace x, y, z and drho, per unit 1/dt) from ar = V_j F
    (du_i . r_ij) and br = V_j F (du_j . r_ij): v_j br + v_i (2 ar - br), rho_j br + rho_i (2 ar - br)."""
    ci = 2.0 * ar - br
    return uj * br + ui * ci, vj * br + vi * ci, wj * br + wi * ci, rho_j * br + rho_i * ci


@pjit
def correct_shift(kernel, pos, vel, rho, mass, kind, tvel, off, cells, dr, ace, drho, inv_dt, mode):
    """What the shift dr (N, 3) [m] of the sorted active fluid changes in the rates (ace, drho), as
    change x inv_dt [1/s], so that the corrector carries it with the step, in one neighbour pass
    after the shift is known; mode (CORRECTION, or FULL_ALE):
    - taylor: Lind et al. (2012)'s correction of what a shifted particle carries to its new
      place, phi_a' = phi_a + dr_a . grad phi_a with grad phi_a = sum_b V_b (phi_b - phi_a)
      grad_a W_ab, for v and rho, over every neighbour (walls with the velocity the viscous terms
      see, tvel (N, 3) [m/s]);
    - FULL_ALE: the ALE terms of Sun et al. (2019) with du = dr/dt, as the pair loop's `Ale` term
      sums them for the advanced model (wall neighbours with du = 0; a dry mDBC wall, off, not);
    - volume: their continuity term alone, over the fluid neighbours."""
    n_active = cells.start[cells.start.size - 2]
    s2 = 4.0 * kernel.h * kernel.h
    taylor, momentum = mode == TAYLOR, mode == FULL_ALE
    periodic = is_periodic(cells)
    for block in prange((n_active + BLOCK - 1) // BLOCK):
        nb = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n_active, (block + 1) * BLOCK)):
            sx, sy, sz = dr[i, 0], dr[i, 1], dr[i, 2]
            if kind[i] != FLUID or taylor and sx == 0.0 and sy == 0.0 and sz == 0.0:
                continue
            m = within(pos[i, 0], pos[i, 1], pos[i, 2], i, pos, cells, cells.cell[i], s2, nb, r2s)
            du, dv, dw, dr_ = 0.0, 0.0, 0.0, 0.0
            for q in range(m):
                j = nb[q]
                dx, dy, dz = offset(periodic, cells, pos[i, 0], pos[i, 1], pos[i, 2], pos, j)
                vF = mass[j] / rho[j] * kernel_f(kernel, math.sqrt(r2s[q]))
                ar = vF * (sx * dx + sy * dy + sz * dz)  # V_j F (dr_i . r_ij)
                if taylor:
                    vj = vel if kind[j] == FLUID else tvel
                    du += ar * (vj[j, 0] - vel[i, 0])
                    dv += ar * (vj[j, 1] - vel[i, 1])
                    dw += ar * (vj[j, 2] - vel[i, 2])
                    dr_ += ar * (rho[j] - rho[i])
                elif kind[j] == FLUID or momentum and not off[j]:
                    # a wall is not shifted (du_j = 0); its share of the kernel counts in the ALE terms
                    br = vF * (dr[j, 0] * dx + dr[j, 1] * dy + dr[j, 2] * dz) if kind[j] == FLUID else 0.0
                    a0, a1, a2, a3 = ale_pair(ar, br, vel[i, 0], vel[i, 1], vel[i, 2], rho[i], vel[j, 0], vel[j, 1], vel[j, 2], rho[j])
                    dr_ += a3
                    if momentum:
                        du += a0
                        dv += a1
                        dw += a2
            ace[i, 0] += inv_dt * du
            ace[i, 1] += inv_dt * dv
            ace[i, 2] += inv_dt * dw
            drho[i] += inv_dt * dr_


@jit
def hold_volume(n_active, kind, rho, mass, drho):
    """Remove the net volume rate of the density rates drho [kg/m^3/s] of the sorted active fluid:
    drho_a -= k rho_a with k = sum_b m_b drho_b / rho_b^2 / sum_b m_b / rho_b [1/s], so that the
    fluid volume sum m/rho does not change with the step (`physics.shifting.hold_volume`)."""
    net, vol = 0.0, 0.0
    for i in range(n_active):
        if kind[i] == FLUID:
            net += mass[i] * drho[i] / (rho[i] * rho[i])
            vol += mass[i] / rho[i]
    k = net / vol
    for i in range(n_active):
        if kind[i] == FLUID:
            drho[i] -= k * rho[i]
