"""The schedule of the symmetric pair loop: rows of cells in passes whose writes do not collide.

The pair loop (physics/forces.py) evaluates each pair once, from its lower sorted index i, and
adds the pair's share to both particles, so a particle i writes to the neighbours j > i of its
candidates. Cells are numbered x fastest, so the sorted particles of a row of cells along x
(fixed y and z) are contiguous, and with cells of a support over div[d] along axis d the
neighbours j > i of a particle in row (y, z) lie in
    rows y .. y + div[1] of plane z, and rows y - div[1] .. y + div[1] of planes z + 1 .. z + div[2],
plus, across a periodic edge, the images there: the first rows of a periodic y axis also reach
its last rows (the wrapped neighbours below them have the larger index), and so do the first
planes of a periodic z axis. Two rows whose reaches are disjoint can run side by side; the rows
are coloured so that the rows of one colour (one pass) have disjoint reaches, and the passes run
one after the other. Inside a pass the rows may go to threads in any order: no two of them write
to the same particle, so the results do not depend on the thread count.

Colours per axis: a reach of a .. a + div (the slowest axis of more than one cell, not periodic)
needs rows div + 1 apart (a % (div + 1)); a reach of a - div .. a + div rows 2 div + 1 apart; on a
periodic axis whose cell count is not a multiple of that the last rows get colours of their own,
so that no two rows of a colour meet across the edge. A row's colour is its y colour plus
(y colours) x its z colour: 2 passes for a 2D tank, 6 for a 3D box (cells of one support
along y and z).

Each pass's rows are dealt to one task per thread by their work (`deal_rows`), heaviest first
to the least loaded task, as numba's schedule is static: a row's work is rough, its fluid
particles plus a fifth of its others (a boundary particle scans only with fluid in reach).
Dealt in turn instead, four tasks per thread, the rows of a pass aliased with the tasks where
the fluid fills part of a plane: the 3D box at 6.6e4 particles kept 0.76 of an even split at
2 threads and 0.24 at 16 (bench/README.md).
"""

from functools import lru_cache

import numpy as np

from sphcore.core.jit import jit

OTHER_WORK = 0.2  # a non-fluid particle's work in a row against a fluid particle's (deal_rows)


def _axis_colours(n: int, periodic: bool, div: int, one_sided: bool):
    """Colour per row index 0 .. n-1 along an axis of n cells, rows of a colour further apart
    than their reach (cyclically on a periodic axis), and the number of colours."""
    a = np.arange(n)
    if n == 1:
        return np.zeros(1, np.int64), 1
    gap = div + 1 if one_sided and not periodic else 2 * div + 1
    if not periodic:
        return a % gap, min(gap, n)
    q = gap * (n // gap)
    c = np.where(a < q, a % gap, gap + (a - q))
    return c, int(c.max()) + 1


@lru_cache(maxsize=16)
def _row_passes(n: tuple, periodic: tuple, div: tuple):
    nx, ny, nz = n
    cy, ncy = _axis_colours(ny, periodic[1], div[1], one_sided=nz == 1)
    cz, ncz = _axis_colours(nz, periodic[2], div[2], one_sided=True)
    y, z = np.meshgrid(np.arange(ny), np.arange(nz), indexing="xy")
    colour = (cy[y] + ncy * cz[z]).ravel()
    first = (nx * (y + ny * z)).ravel()
    order = np.argsort(colour, kind="stable")
    rows = np.stack([first[order], first[order] + nx], axis=1).astype(np.int64)
    passes = np.searchsorted(colour[order], np.arange(ncy * ncz + 1)).astype(np.int64)
    rows.setflags(write=False)
    passes.setflags(write=False)
    return rows, passes


def row_passes(grid):
    """The rows of cells of a grid (core/neighbours.py Grid) in passes: rows (R, 2), each row's
    first and end cell (int64), ordered by pass, and passes (P + 1,), pass k holding rows
    passes[k] .. passes[k + 1] - 1. The same arrays for the same grid shape (cached, read-only)."""
    n = tuple(int(v) for v in grid.n)
    div = tuple(int(v) for v in grid.div)
    return _row_passes(n, tuple(bool(p != 0.0) for p in grid.period), div)


@jit
def _heaviest_first(work):
    """Indices of work by decreasing work, equals in index order (an insertion sort: a pass has
    at most a few thousand rows, and numba's argsort took 1.5-2.5 s of this module's compile)."""
    idx = np.empty(work.size, np.int64)
    for k in range(work.size):
        q = k
        while q > 0 and work[idx[q - 1]] < work[k]:
            idx[q] = idx[q - 1]
            q -= 1
        idx[q] = k
    return idx


@jit
def deal_rows(rows, passes, start, nfluid, tasks):
    """Deal each pass's rows (row_passes) to `tasks` tasks of about equal work: the heaviest row
    first, each to the task with the least work so far (longest processing time first: no task
    exceeds another by more than its pass's heaviest row). A row's work: its fluid particles +
    OTHER_WORK x its others (start: the cells' first sorted particles, nfluid (N + 1,): fluid
    among the first k sorted particles). Returns (order (R,), bounds (P tasks + 1,)): task t of
    pass k runs rows order[bounds[k tasks + t] : bounds[k tasks + t + 1]], in ascending order
    (neighbouring rows after one another)."""
    npass = passes.size - 1
    order = np.empty(rows.shape[0], np.int64)
    bounds = np.empty(npass * tasks + 1, np.int64)
    task = np.empty(rows.shape[0], np.int64)
    load = np.empty(tasks)
    fill = np.empty(tasks, np.int64)
    bounds[0] = passes[0]
    for k in range(npass):
        lo, hi = passes[k], passes[k + 1]
        work = np.empty(hi - lo)
        for r in range(lo, hi):
            first, end = start[rows[r, 0]], start[rows[r, 1]]
            fluid = nfluid[end] - nfluid[first]
            work[r - lo] = fluid + OTHER_WORK * (end - first - fluid)
        load[:] = 0.0
        fill[:] = 0
        for q in _heaviest_first(work):
            t = 0
            for u in range(1, tasks):  # the least loaded, the first of equals
                if load[u] < load[t]:
                    t = u
            task[lo + q] = t
            load[t] += work[q]
            fill[t] += 1
        for t in range(tasks):
            bounds[k * tasks + t + 1] = bounds[k * tasks + t] + fill[t]
            fill[t] = bounds[k * tasks + t]
        for r in range(lo, hi):  # ascending within a task
            order[fill[task[r]]] = r
            fill[task[r]] += 1
    return order, bounds
