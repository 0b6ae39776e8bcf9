"""Cell-linked list: particles sorted by cell (counting sort), with the neighbour cells of each
cell precomputed as contiguous particle ranges plus the shift of their periodic image.

Cells have side >= 2h / div[d] along axis d (the kernel support over the grid's `div`), so all
neighbours of a particle lie in its own cell and the div[d] cells beside it along each axis.
Cells are numbered x fastest, so the 2 div[0] + 1 cells of a row along x are one contiguous
range of sorted particles (split in two only across a periodic x edge). Cells thinner along x
cost nothing in ranges and visit fewer candidates outside the support: a row spans
(2 + 1/div[0]) supports instead of 3.
Inactive particles are sorted into an extra bin after the last cell and are never visited.
"""

import math
from collections import namedtuple

import numpy as np
from numba import prange

from sphcore.core.jit import jit, pjit, shared
from sphcore.core.passes import row_passes

# lo: lower corner [m]; cs: cell side per axis [m]; n: cells per axis; period: image shift per
# axis [m] (0 for non-periodic axes). Arrays of 3 (numba's parallel loops do not take nested
# tuples); 2D uses n[2] = 1. div: cells per kernel support along each axis (int64, 3).
Grid = namedtuple("Grid", ["lo", "cs", "n", "period", "div"])
# start[c]..start[c+1]: sorted particles of cell c (c = ncell is the inactive bin);
# cell[i]: cell of sorted particle i; rng[c, k] = (first, end) of neighbour range k of cell c
# (int32), image[c, k]: the periods (-1, 0, 1 per axis, int8) that bring those particles to their
# image next to cell c (image_shift); nrng[c]: ranges used (only those with particles);
# most: the largest number of candidates (particles in all ranges) of any cell; period: the
# grid's image shift per axis [m] (0: not periodic), for `offset`; rows, passes: the rows of
# cells in the passes of the symmetric pair loop (core/passes.py row_passes).
Cells = namedtuple("Cells", ["start", "cell", "rng", "image", "nrng", "most", "period", "rows", "passes"])
BLOCK = 64  # sorted particles per task of a parallel loop with scratch of its own (a gather's buffers); ghost nodes deal them out


def make_grid(lo, hi, support, periodic=(False, False, False), div=(1, 1, 1)):
    """Grid over the box [lo, hi] (3-vectors, m) for kernel support `support` = 2h [m], with
    cells of side support / div[d] or a little more along axis d.

    A periodic axis needs at least 3 supports so that no cell is its own neighbour twice."""
    lo = [float(v) for v in lo]
    hi = [float(v) for v in hi]
    n, cs, period = [], [], []
    for d in range(3):
        length = hi[d] - lo[d]
        if length <= 0.0:
            n.append(1)
            cs.append(max(support, 1.0))
            period.append(0.0)
            continue
        nd = max(1, int(math.floor(length * div[d] / support)))
        if periodic[d] and int(math.floor(length / support)) < 3:
            raise ValueError(
                f"periodic axis {'xyz'[d]} spans {length:g} m, under 3 kernel supports "
                f"(3 x {support:g} m): make the domain longer or dp smaller"
            )
        n.append(nd)
        cs.append(length / nd)
        period.append(length if periodic[d] else 0.0)
    return Grid(np.array(lo), np.array(cs), np.array(n, dtype=np.int64), np.array(period), np.array(div, dtype=np.int64))


@shared
def cell_coords(grid, x, y, z):
    """Integer cell coordinates of a point, clamped into the grid."""
    cx = min(max(int((x - grid.lo[0]) / grid.cs[0]), 0), grid.n[0] - 1)
    cy = min(max(int((y - grid.lo[1]) / grid.cs[1]), 0), grid.n[1] - 1)
    cz = min(max(int((z - grid.lo[2]) / grid.cs[2]), 0), grid.n[2] - 1)
    return cx, cy, cz


@shared
def point_cell(grid, x, y, z):
    """Cell number of an arbitrary point (clamped into the grid), x fastest."""
    cx, cy, cz = cell_coords(grid, x, y, z)
    return cx + grid.n[0] * (cy + grid.n[1] * cz)


_point_cell = jit(inline="always")(point_cell)  # the sort's handle: inlined into its loop


@pjit
def _cell_index(pos, active, grid):
    nc = grid.n[0] * grid.n[1] * grid.n[2]
    out = np.empty(pos.shape[0], np.int64)
    for i in prange(pos.shape[0]):
        if active[i]:
            out[i] = _point_cell(grid, pos[i, 0], pos[i, 1], pos[i, 2])
        else:
            out[i] = nc
    return out


@jit
def _counting_sort(cidx, nbins):
    count = np.zeros(nbins + 1, np.int64)
    for i in range(cidx.size):
        count[cidx[i] + 1] += 1
    for c in range(nbins):
        count[c + 1] += count[c]
    start = count.copy()
    order = np.empty(cidx.size, np.int64)
    for i in range(cidx.size):  # stable: keeps the previous order inside a cell
        c = cidx[i]
        order[count[c]] = i
        count[c] += 1
    return order, start


@shared
def adjacent(c, o, n, period):
    """Cell c + o along an axis of n cells: (index, image in periods, exists). Off the grid it
    exists only on a periodic axis, wrapped, with its image (-1 or 1); a one-cell axis has no
    neighbours."""
    if n == 1 and o != 0:
        return 0, 0, False
    a = c + o
    if 0 <= a < n:
        return a, 0, True
    if period == 0.0:
        return 0, 0, False
    return a % n, (1 if a >= n else -1), True


@shared
def row_range(seg, start, row, cx, dv, nx, period_x):
    """Segment seg of the x cells cx - dv .. cx + dv of the row of cells that starts at cell
    `row`, as sorted particles (first, end), their image along x in periods, and whether it
    exists: seg 0 holds the row's own cells (merged), seg 1 its last cells seen one period to
    the left and seg 2 its first cells seen one period to the right (only across a periodic x
    edge). The ranges of a cell, in the order that the CPU's table and the GPU's gather share."""
    if seg == 0:
        return start[row + max(cx - dv, 0)], start[row + min(cx + dv, nx - 1) + 1], 0, True
    if period_x != 0.0:
        if seg == 1 and cx - dv < 0:
            return start[row + nx + cx - dv], start[row + nx], -1, True
        if seg == 2 and cx + dv > nx - 1:
            return start[row], start[row + cx + dv - nx + 1], 1, True
    return 0, 0, 0, False


def n_ranges(div) -> int:
    """How many ranges cell_range numbers for a grid's div: 3 row segments per row of cells."""
    return 3 * (2 * int(div[1]) + 1) * (2 * int(div[2]) + 1)


@shared
def cell_range(q, cx, cy, cz, start, n, div, period):
    """Range q (0 .. n_ranges(div) - 1) of the neighbour ranges of cell (cx, cy, cz), in the
    order of the CPU's table (_neighbour_ranges): rows of cells z slowest, then y, then the
    row's segments (row_range). Returns sorted particles (first, end), their image per axis in
    periods (ix, iy, iz), and whether the range exists. What a GPU thread walks for a particle or
    a point in that cell (the CPU looks its table up instead)."""
    wy = 2 * div[1] + 1
    seg = q % 3
    z, iz, on_z = adjacent(cz, q // (3 * wy) - div[2], n[2], period[2])
    y, iy, on_y = adjacent(cy, (q // 3) % wy - div[1], n[1], period[1])
    if not (on_z and on_y):
        return 0, 0, 0, 0, 0, False
    first, end, ix, on = row_range(seg, start, n[0] * (y + n[1] * z), cx, div[0], n[0], period[0])
    return first, end, ix, iy, iz, on


@jit(inline="always")
def _put(rng, image, c, k, first, end, ix, iy, iz):
    """Store range k of cell c with its image (in periods per axis); returns k + 1."""
    rng[c, k, 0] = first
    rng[c, k, 1] = end
    image[c, k, 0] = ix
    image[c, k, 1] = iy
    image[c, k, 2] = iz
    return k + 1


@jit(inline="always")
def image_shift(cells, c, k):
    """The shift [m] per axis, (sx, sy, sz), that added to the positions of range k of cell c
    gives their image next to cell c (0 off periodic axes)."""
    return (
        cells.image[c, k, 0] * cells.period[0],
        cells.image[c, k, 1] * cells.period[1],
        cells.image[c, k, 2] * cells.period[2],
    )


@shared
def image_offset(x, y, z, pos, j, sx, sy, sz):
    """(d, |d|^2) [m, m^2], d = the point (x, y, z) - particle j's image shifted by (sx, sy, sz)."""
    dx = x - pos[j, 0] - sx
    dy = y - pos[j, 1] - sy
    dz = z - pos[j, 2] - sz
    return dx, dy, dz, dx * dx + dy * dy + dz * dz


# the table's handles on the helpers it calls per cell, inlined into its loop
_adjacent = jit(inline="always")(adjacent)
_row_range = jit(inline="always")(row_range)


@pjit
def _neighbour_ranges(start, grid):
    nx, ny, nz = grid.n[0], grid.n[1], grid.n[2]
    nc = nx * ny * nz
    dv, dy, dz = grid.div[0], grid.div[1], grid.div[2]
    # at most one merged range per row of x-cells, plus one periodic wrap
    kmax = (2 * dy + 1 if ny > 1 else 1) * (2 * dz + 1 if nz > 1 else 1) * (2 if grid.period[0] != 0.0 else 1)
    # int32 and int8: the table is about one cell per particle in 3D, and at 40 B a range it
    # was half the solver's memory (bench/README.md)
    rng = np.empty((nc, kmax, 2), np.int32)
    image = np.empty((nc, kmax, 3), np.int8)
    nrng = np.empty(nc, np.int64)
    ncand = np.empty(nc, np.int64)  # candidates of each cell (the particles in its ranges)
    segs = 3 if grid.period[0] != 0.0 else 1  # the row's own cells, and across a periodic x edge
    for r in prange(ny * nz):  # by rows of cells: no divisions per cell
        cy = r % ny
        cz = r // ny
        # the rows of cells next to this one (z slowest, then y) and their images, found once
        # for the row's cells, not per cell
        near = np.empty((kmax, 3), np.int64)
        nnear = 0
        for oz in range(-dz, dz + 1):
            z, iz, ok_z = _adjacent(cz, oz, nz, grid.period[2])
            for oy in range(-dy, dy + 1):
                y, iy, ok_y = _adjacent(cy, oy, ny, grid.period[1])
                if ok_z and ok_y:
                    near[nnear, 0], near[nnear, 1], near[nnear, 2] = nx * (y + ny * z), iy, iz
                    nnear += 1
        for cx in range(nx):
            c = cx + nx * r
            k = 0
            m = 0
            for q in range(nnear):
                for seg in range(segs):
                    first, end, ix, ok = _row_range(seg, start, near[q, 0], cx, dv, nx, grid.period[0])
                    if ok and end > first:  # an empty range is left out: nothing to visit
                        k = _put(rng, image, c, k, first, end, ix, near[q, 1], near[q, 2])
                        m += end - first
            nrng[c] = k
            ncand[c] = m
    return rng, image, nrng, ncand


def sort_by_cell(pos, active, grid):
    """Permutation that sorts particles by cell (inactive last), and the cell ranges.

    pos: (N, 3) positions [m]; active: (N,) bool. Returns (order, Cells) where Cells refer to
    the particles *after* applying `order`."""
    if pos.shape[0] >= 2**31:
        raise ValueError(f"{pos.shape[0]} particles: the cell ranges hold indices under 2**31")
    cidx = _cell_index(pos, active, grid)
    nc = grid.n[0] * grid.n[1] * grid.n[2]
    order, start = _counting_sort(cidx, nc + 1)
    rng, image, nrng, ncand = _neighbour_ranges(start, grid)
    rows, passes = row_passes(grid)
    cells = Cells(
        start=start,
        cell=cidx[order],
        rng=rng,
        image=image,
        nrng=nrng,
        most=int(ncand.max()),
        period=grid.period,
        rows=rows,
        passes=passes,
    )
    return order, cells


@jit(inline="always")
def within(x, y, z, skip, pos, cells, c, s2, idx, r2s, after=0):
    """Collect the particles closer than sqrt(s2) [m] to the point (x, y, z) among the candidates
    of cell c numbered `after` or higher, except particle `skip` (-1: none): their indices into
    idx and their r^2 [m^2]
    (to their image within reach) into r2s. Returns how many; idx and r2s need cells.most
    entries; `offset` gives each one's d = point - particle image.

    Without a branch: every candidate is written and the count moves on only for the ones
    inside, since about two in three candidates are outside and that test mispredicts. Two
    stores a candidate, not five: the scan is half of the pair loop in 3D, and recomputing d
    for the neighbours found costs less than storing it for every candidate."""
    m = 0
    for k in range(cells.nrng[c]):
        sx, sy, sz = image_shift(cells, c, k)
        for j in range(max(np.int64(cells.rng[c, k, 0]), after), np.int64(cells.rng[c, k, 1])):
            dx = x - pos[j, 0] - sx
            dy = y - pos[j, 1] - sy
            dz = z - pos[j, 2] - sz
            r2 = dx * dx + dy * dy + dz * dz
            idx[m] = j
            r2s[m] = r2
            m += (r2 < s2) & (j != skip)
    return m


@jit(inline="always")
def is_periodic(cells):
    """True when some axis of the cells' grid is periodic: what `offset` takes, decided once
    before a loop (tested in the loop, it made the pair loop 15% slower)."""
    return cells.period[0] != 0.0 or cells.period[1] != 0.0 or cells.period[2] != 0.0


@jit(inline="always")
def offset(periodic, cells, x, y, z, pos, j):
    """d = (x, y, z) - the image of particle j within the kernel support [m], as dx, dy, dz:
    the nearest image along periodic axes (images lie at least 3 supports apart, so it is the
    one `within` found, to the same bits). periodic: is_periodic(cells)."""
    dx = x - pos[j, 0]
    dy = y - pos[j, 1]
    dz = z - pos[j, 2]
    if periodic:
        if cells.period[0] != 0.0:
            dx -= cells.period[0] * np.round(dx / cells.period[0])
        if cells.period[1] != 0.0:
            dy -= cells.period[1] * np.round(dy / cells.period[1])
        if cells.period[2] != 0.0:
            dz -= cells.period[2] * np.round(dz / cells.period[2])
    return dx, dy, dz


@jit(inline="always")
def any_in_reach(cells, c, prefix):
    """True when some neighbour range of cell c holds a marked particle, from prefix counts
    over the sorted particles (prefix[k]: marked among 0 .. k-1), without visiting them."""
    for k in range(cells.nrng[c]):
        if prefix[cells.rng[c, k, 1]] > prefix[cells.rng[c, k, 0]]:
            return True
    return False


@pjit
def count_neighbours(pos, cells, support):
    """Number of neighbours within `support` of each sorted active particle (itself excluded)."""
    n = cells.start[cells.start.size - 2]
    out = np.zeros(pos.shape[0], np.int64)
    s2 = support * support
    for block in prange((n + BLOCK - 1) // BLOCK):
        idx = np.empty(cells.most, np.int64)
        r2s = np.empty(cells.most)
        for i in range(block * BLOCK, min(n, (block + 1) * BLOCK)):
            out[i] = within(pos[i, 0], pos[i, 1], pos[i, 2], i, pos, cells, cells.cell[i], s2, idx, r2s)
    return out


@shared
def wrap_point(grid, x, y, z):
    """The point (x, y, z) [m] brought into the box along periodic axes."""
    if grid.period[0] != 0.0:
        x = grid.lo[0] + (x - grid.lo[0]) % grid.period[0]
    if grid.period[1] != 0.0:
        y = grid.lo[1] + (y - grid.lo[1]) % grid.period[1]
    if grid.period[2] != 0.0:
        z = grid.lo[2] + (z - grid.lo[2]) % grid.period[2]
    return x, y, z


@pjit
def gather_rows(order, src, dst):
    """dst[k] = src[order[k]] for a 1D or 2D array (rows), in parallel."""
    if src.ndim == 1:
        for k in prange(order.size):
            dst[k] = src[order[k]]
    else:  # element by element: a row assigned as an array costs 3x as much (a view per row)
        for k in prange(order.size):
            o = order[k]
            for d in range(src.shape[1]):
                dst[k, d] = src[o, d]
