"""core/passes.py: the rows of cells of one pass of the symmetric pair loop (physics/forces.py)
write to disjoint particles, so the loop's results cannot depend on how a pass's rows are dealt
out to threads."""

import numpy as np
import pytest

from sphcore.core.neighbours import adjacent, make_grid
from sphcore.core.passes import row_passes


def reach(grid, first, end):
    """The cells a row of cells (first .. end - 1) writes to: its cells' neighbour cells (within
    div along each axis, across periodic edges) numbered at or above the writing cell, where
    the pair loop's neighbours j > i lie."""
    nx, ny, nz = (int(v) for v in grid.n)
    out = set()
    for c in range(first, end):
        cx, cy, cz = c % nx, (c // nx) % ny, c // (nx * ny)
        for oz in range(-grid.div[2], grid.div[2] + 1):
            z, _, on_z = adjacent(cz, oz, nz, grid.period[2])
            for oy in range(-grid.div[1], grid.div[1] + 1):
                y, _, on_y = adjacent(cy, oy, ny, grid.period[1])
                for ox in range(-grid.div[0], grid.div[0] + 1):
                    x, _, on_x = adjacent(cx, ox, nx, grid.period[0])
                    if on_x and on_y and on_z and x + nx * (y + ny * z) >= c:
                        out.add(x + nx * (y + ny * z))
    return out


@pytest.mark.parametrize(
    "hi,periodic,div,npasses",
    [
        ((4.0, 3.0, 0.0), (False, False, False), (1, 1, 1), 2),  # a 2D tank
        ((4.0, 3.0, 0.0), (True, True, False), (1, 1, 1), 4),  # 7 rows y, wrapped: one left over
        ((4.0, 3.5, 0.0), (False, True, False), (1, 1, 1), 5),  # 8 rows y: two left over
        ((2.0, 1.6, 1.2), (False, False, False), (3, 1, 1), 6),  # the 3D box's cells
        ((2.0, 1.6, 1.4), (True, True, True), (3, 1, 1), 12),  # 4 rows y, 3 planes z
        ((2.0, 1.6, 1.4), (False, True, True), (2, 2, 2), 48),  # rows 5 apart, 8 rows and 6 planes
        ((1.0, 2.5, 1.0), (False, True, False), (1, 3, 1), 22),  # rows 7 apart, 18 rows: 4 left over
    ],
)
def test_the_rows_of_a_pass_write_to_disjoint_cells(hi, periodic, div, npasses):
    """Every row of cells in exactly one pass, and within a pass no two rows' reaches share a
    cell, on grids with and without periodic axes and with cells thinner than the support; as
    few passes as the colouring rule gives (2 for a 2D tank, 6 for the 3D box)."""
    grid = make_grid((0.0, 0.0, 0.0), hi, 0.4, periodic, div)
    rows, passes = row_passes(grid)
    nx = int(grid.n[0])
    assert sorted(rows[:, 0]) == list(range(0, int(np.prod(grid.n)), nx)) and (rows[:, 1] - rows[:, 0] == nx).all()
    for k in range(passes.size - 1):
        seen = set()
        for first, end in rows[passes[k] : passes[k + 1]]:
            r = reach(grid, first, end)
            assert not (r & seen), f"pass {k}: row from cell {first} writes where another row of the pass does"
            seen |= r
    assert passes.size - 1 == npasses
