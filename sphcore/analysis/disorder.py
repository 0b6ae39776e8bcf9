"""How evenly the particles are spread: the measures the shifting tests and reports use.

For each sorted active fluid particle a, over every particle b (walls included) within 2h:
    s_a   = min_b |r_ab| / dp         the nearest-neighbour distance in dp (1 on the initial lattice)
    phi_a = sum_b V_b W_ab + V_a W(0)  the kernel sum (the Shepard sum), ~1 inside the fluid
A void shows as a kernel sum well below the bulk value, clustering as a spread of s_a.
"""

import numpy as np
from numba import prange

from sphcore.core.codes import ACTIVE, FLUID
from sphcore.core.jit import pjit
from sphcore.core.kernels import kernel_w
from sphcore.core.neighbours import BLOCK, sort_by_cell, within


@pjit
def _measure(kernel, pos, vol, cells, near, phi):
    n = cells.start[cells.start.size - 2]
    h = kernel.h
    s2 = 4.0 * h * h
    w0 = kernel_w(kernel, 0.0)
    for block in prange((n + BLOCK - 1) // BLOCK):
        nb = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n, (block + 1) * BLOCK)):
            m = within(pos[i, 0], pos[i, 1], pos[i, 2], i, pos, cells, cells.cell[i], s2, nb, r2s)
            best = s2
            total = vol[i] * w0
            for q in range(m):
                best = min(best, r2s[q])
                total += vol[nb[q]] * kernel_w(kernel, np.sqrt(r2s[q]))
            near[i] = np.sqrt(best)
            phi[i] = total


def spread(model, pos, rho, mass, kind, status=None):
    """(s, phi, where): per active fluid particle the nearest-neighbour distance in dp, the kernel
    sum, and the particles' positions (M, 3) [m], for arrays of one snapshot (pos (N, 2 or 3))."""
    pos = np.pad(np.asarray(pos, float), ((0, 0), (0, 3 - pos.shape[1])))
    active = np.ones(len(rho), bool) if status is None else status == ACTIVE
    order, cells = sort_by_cell(pos, active, model.grid)
    p, vol, k = pos[order], (mass / rho)[order], kind[order]
    n = int(cells.start[-2])
    near, phi = np.zeros(len(p)), np.zeros(len(p))
    _measure(model.kernel, p, vol, cells, near, phi)
    fluid = k[:n] == FLUID
    return near[:n][fluid] / model.dp, phi[:n][fluid], p[:n][fluid]


EVERYWHERE = ((-np.inf, np.inf), (-np.inf, np.inf))


def median_kernel_sums(model, pos, rho, mass, kind, status=None, boxes=(EVERYWHERE,)):
    """The median kernel sum phi of the active fluid particles inside each box ((x0, x1), (y0, y1))
    [m] of one snapshot, as a list. Against a region of the inflow's lattice it shows a fluid that
    has thinned: particles spread further apart than their volumes m/rho say, with no void to see."""
    _, phi, where = spread(model, pos, rho, mass, kind, status)
    medians = []
    for (x0, x1), (y0, y1) in boxes:
        inside = (where[:, 0] > x0) & (where[:, 0] < x1) & (where[:, 1] > y0) & (where[:, 1] < y1)
        medians.append(float(np.median(phi[inside])))
    return medians
