"""core/passes.py: the rows of cells of one pass of the symmetric pair loop (physics/forces.py)
write to disjoint particles, so the loop's results cannot depend on how a pass's rows are dealt
out to threads."""

import numpy as np
import pytest

from sphcore.core.neighbours import adjacent, make_grid
from sphcore.core.passes import OTHER_WORK, deal_rows, row_passes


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


@pytest.mark.parametrize("tasks", [1, 2, 3, 16])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_each_pass_is_dealt_by_work_with_every_row_once(tasks, seed):
    """deal_rows: each pass's rows go to the tasks once each, in ascending order within a task,
    and no task carries more than the lightest one plus the pass's heaviest row (the bound of
    dealing the heaviest first to the least loaded). Rows dealt in turn instead miss it on this
    grid (the 3D box's cells), where the rows of a water column hold most of the particles."""
    grid = make_grid((0.0, 0.0, 0.0), (4.0, 3.2, 2.4), 0.4, (False, False, False), (3, 1, 1))
    rows, passes = row_passes(grid)
    rng = np.random.default_rng(seed)
    nx, ny, nz = (int(v) for v in grid.n)
    z, y, x = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    column = ((x < nx // 4) & (y < ny // 2) & (z < nz // 2)).ravel()  # cells numbered x fastest
    per_cell = np.where(column, rng.integers(10, 30, column.size), rng.integers(0, 3, column.size))
    start = np.concatenate([[0], np.cumsum(per_cell), [per_cell.sum()]])  # the last bin: inactive
    fluid = rng.random(start[-1]) < 0.6
    nfluid = np.concatenate([[0], np.cumsum(fluid)])
    order, bounds = deal_rows(rows, passes, start, nfluid, tasks)
    fluid_of_row = np.array([nfluid[start[e]] - nfluid[start[f]] for f, e in rows])
    work = fluid_of_row + OTHER_WORK * (np.array([start[e] - start[f] for f, e in rows]) - fluid_of_row)
    assert bounds.size == tasks * (passes.size - 1) + 1
    for k in range(passes.size - 1):
        assert bounds[k * tasks] == passes[k]
        dealt = [order[bounds[k * tasks + t] : bounds[k * tasks + t + 1]] for t in range(tasks)]
        assert sorted(np.concatenate(dealt).tolist()) == list(range(passes[k], passes[k + 1]))
        assert all((np.diff(d) > 0).all() for d in dealt)
        loads = [work[d].sum() for d in dealt]
        assert max(loads) - min(loads) <= work[passes[k] : passes[k + 1]].max() + 1e-9
