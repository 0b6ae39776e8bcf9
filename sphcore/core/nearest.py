"""The nearest particle to each of a set of points, through the cell-linked list
(core/neighbours.py): what the wall normals' checks, the fills and remaps and the open
boundaries' free slots ask."""

import numpy as np
from numba import prange

from sphcore.core.jit import pjit
from sphcore.core.neighbours import image_shift, make_grid, point_cell, sort_by_cell


@pjit
def nearest(points, pos, cells, grid, rmax):
    """Distance [m] from each point (M, 3) to the nearest sorted active particle, capped at rmax
    (which must not exceed the grid's cell side), and that particle's sorted index (-1: none)."""
    out = np.empty(points.shape[0])
    idx = np.full(points.shape[0], -1, np.int64)
    for a in prange(points.shape[0]):
        c = point_cell(grid, points[a, 0], points[a, 1], points[a, 2])
        best = rmax * rmax
        for k in range(cells.nrng[c]):
            sx, sy, sz = image_shift(cells, c, k)
            for j in range(cells.rng[c, k, 0], cells.rng[c, k, 1]):
                dx = points[a, 0] - pos[j, 0] - sx
                dy = points[a, 1] - pos[j, 1] - sy
                dz = points[a, 2] - pos[j, 2] - sz
                r2 = dx * dx + dy * dy + dz * dz
                if r2 < best:
                    best = r2
                    idx[a] = j
        out[a] = np.sqrt(best)
    return out, idx


def nearest_to(points, others, reach, index=False):
    """Distance [m] from each point (M, 3) to the nearest of `others` (n, 3), capped at `reach`
    (and, with index=True, which of `others` it is, -1 for none in reach).

    The grid spans the bounding box of `others` grown by `reach` on the axes where they spread
    (a point outside it has none in reach); an axis on which they all sit at one coordinate,
    such as z in 2D, keeps a single cell, so 2D queries cost a 2D grid."""
    if len(others) == 0 or len(points) == 0:
        d, k = np.full(len(points), np.inf), np.full(len(points), -1)
        return (d, k) if index else d
    lo, hi = others.min(0), others.max(0)
    pad = np.where(hi > lo, reach, 0.0)
    grid = make_grid(lo - pad, hi + pad, reach)
    order, cells = sort_by_cell(others, np.ones(len(others), bool), grid)
    d, k = nearest(np.ascontiguousarray(points), others[order], cells, grid, reach)
    k = np.where(k >= 0, order[np.maximum(k, 0)], -1)
    return (d, k) if index else d
