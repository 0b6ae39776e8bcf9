"""The schedule of the symmetric pair loop: rows of cells in passes whose writes do not collide.

The pair loop (physics/forces.py) evaluates each pair once, from its lower sorted index i, and
adds the pair's share to both particles, so a particle i writes to the neighbours j > i of its
candidates. Cells are numbered x fastest, so the sorted particles of a row of cells along x
(fixed y and z) are contiguous, and the neighbours j > i of a particle in row (y, z) lie in
    rows y and y + 1 of plane z, and rows y - 1 .. y + 1 of plane z + 1,
plus, across a periodic edge, the images there: row 0 of a periodic y axis also reaches row
n - 1 of its planes (the wrapped neighbour below it has the larger index) and plane 0 of a
periodic z axis reaches plane n - 1. Two rows whose reaches are disjoint can run side by side;
the rows are coloured so that the rows of one colour (one pass) have disjoint reaches, and the
passes run one after the other. Inside a pass the rows may go to threads in any order: no two
of them write to the same particle, so the results do not depend on the thread count.

Colours per axis: a reach of a, a + 1 (the slowest axis of more than one cell, not periodic)
needs rows two apart (a % 2); a reach of a - 1 .. a + 1 three apart (a % 3); on a periodic
axis whose cell count is not a multiple of 3 the last one or two rows get colours of their own,
so that no two rows of a colour meet across the edge. A row's colour is its y colour plus
(y colours) x its z colour: 2 passes for a 2D tank, 6 for a 3D box.
"""

from functools import lru_cache

import numpy as np


def _axis_colours(n: int, periodic: bool, gap: int):
    """Colour per row index 0 .. n-1 along an axis of n cells, rows of a colour at least `gap`
    apart (cyclically on a periodic axis), and the number of colours."""
    a = np.arange(n)
    if n == 1:
        return np.zeros(1, np.int64), 1
    if not periodic:
        return a % gap, min(gap, n)
    gap = 3  # the wrapped row reaches back: a - 1 .. a + 1
    q = gap * (n // gap)
    c = np.where(a < q, a % gap, gap + (a - q))
    return c, int(c.max()) + 1


@lru_cache(maxsize=16)
def _row_passes(n: tuple, periodic: tuple):
    nx, ny, nz = n
    cy, ncy = _axis_colours(ny, periodic[1], 2 if nz == 1 else 3)
    cz, ncz = _axis_colours(nz, periodic[2], 2)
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
    return _row_passes(n, tuple(bool(p != 0.0) for p in grid.period))
