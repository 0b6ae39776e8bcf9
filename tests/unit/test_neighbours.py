"""Cell-linked list against brute force, with periodic images, in 2D and 3D."""

import numpy as np
import pytest

from sphcore.core.nearest import nearest, nearest_to
from sphcore.core.neighbours import count_neighbours, image_shift, make_grid, offset, sort_by_cell, within


def brute_force(pos, support, period):
    d = pos[:, None, :] - pos[None, :, :]
    for a in range(3):
        if period[a]:
            d[..., a] -= period[a] * np.round(d[..., a] / period[a])
    r = np.sqrt((d**2).sum(-1))
    return (r < support).sum(1) - 1


@pytest.mark.parametrize(
    "dim,periodic,div",
    [
        (2, (False, False, False), (1, 1, 1)),
        (2, (True, False, False), (1, 1, 1)),
        (2, (True, True, False), (1, 1, 1)),
        (3, (False, False, False), (1, 1, 1)),
        (3, (True, False, True), (1, 1, 1)),
        # cells thinner than the support: the 3D model's (3, 1, 1), and wraps over several cells
        (3, (False, False, False), (3, 1, 1)),
        (3, (True, False, True), (3, 1, 1)),
        (2, (True, True, False), (3, 2, 1)),
    ],
)
def test_counts_match_brute_force(dim, periodic, div):
    rng = np.random.default_rng(1)
    n = 700 if dim == 2 else 1500
    hi = np.array([1.0, 0.7, 0.5 if dim == 3 else 0.0])
    pos = np.zeros((n, 3))
    pos[:, :dim] = rng.random((n, dim)) * hi[:dim]
    support = 0.12
    grid = make_grid((0, 0, 0), hi, support, periodic, div)
    assert (grid.cs[:dim] * np.array(div[:dim]) >= support).all() and (grid.cs[:dim] * np.array(div[:dim]) < 1.2 * support).all()
    order, cells = sort_by_cell(pos, np.ones(n, bool), grid)
    p = pos[order]
    got = count_neighbours(p, cells, support)
    want = brute_force(p, support, np.array(grid.period))
    assert (got == want).all()
    assert got.mean() > 5  # the test has neighbours to find


@pytest.mark.parametrize(
    "periodic,div",
    [
        ((False, False, False), (1, 1, 1)),
        ((True, False, True), (3, 1, 1)),
        ((True, True, True), (2, 2, 2)),
        ((False, True, False), (2, 3, 1)),
    ],
)
def test_a_cells_ranges_hold_the_cells_within_div_along_each_axis_once(periodic, div):
    """The ranges of each cell hold exactly the particles of the cells within div[d] along each
    axis d (across periodic edges with the shift of their image, none twice), none of them empty,
    and cells.most is the most of any cell: checked cell by cell against the cell coordinates of
    every particle."""
    rng = np.random.default_rng(5)
    n = 900
    hi = np.array([1.0, 0.7, 0.5])
    pos = rng.random((n, 3)) * hi
    grid = make_grid((0, 0, 0), hi, 0.12, periodic, div)
    order, cells = sort_by_cell(pos, np.ones(n, bool), grid)
    nx, ny, nz = grid.n
    coords = np.stack([cells.cell % nx, (cells.cell // nx) % ny, cells.cell // (nx * ny)], 1)
    for c in range(0, nx * ny * nz, 5):
        own = np.array([c % nx, (c // nx) % ny, c // (nx * ny)])
        got, shifts = [], {}
        for k in range(cells.nrng[c]):
            first, end = cells.rng[c, k]
            got.extend(range(first, end))
            shifts.update({j: image_shift(cells, c, k) for j in range(first, end)})
        want = []
        for j in range(n):
            o = coords[j] - own
            for d in range(3):
                if grid.period[d] and abs(o[d]) > div[d]:
                    o[d] -= np.sign(o[d]) * grid.n[d]  # the image beside the cell
            if (np.abs(o) <= div).all():
                want.append(j)
                image = coords[j] - o - own  # whole periods of cells the image lies away
                assert np.allclose(shifts.get(j, [np.nan] * 3), -image * grid.cs * (grid.period > 0), atol=1e-12)
        assert sorted(got) == want and len(got) == len(set(got)) and len(got) <= cells.most
    counts = [sum(e - f for f, e in cells.rng[c, : cells.nrng[c]]) for c in range(nx * ny * nz)]
    assert cells.most == max(counts)  # what each gather's buffers are sized by: no less, no more
    # no empty range is kept (a loop over a cell's ranges visits only ranges with particles)
    assert all((cells.rng[c, : cells.nrng[c], 1] > cells.rng[c, : cells.nrng[c], 0]).all() for c in range(nx * ny * nz))


def test_within_gives_each_neighbour_with_its_image_offset():
    """within() returns exactly the brute-force neighbours of a particle (periodic on x) with
    their r^2, and offset() per neighbour d = x_a - (image of x_b), to 1e-15 m: the rows the pair
    loop sums over."""
    rng = np.random.default_rng(4)
    n = 600
    pos = np.zeros((n, 3))
    pos[:, :2] = rng.random((n, 2)) * [1.0, 0.7]
    support = 0.12
    grid = make_grid((0, 0, 0), (1.0, 0.7, 0), support, (True, False, False))
    order, cells = sort_by_cell(pos, np.ones(n, bool), grid)
    p = pos[order]
    idx, r2s = np.empty(cells.most, np.int64), np.empty(cells.most)
    for i in range(0, n, 7):
        m = within(p[i, 0], p[i, 1], p[i, 2], i, p, cells, cells.cell[i], support**2, idx, r2s)
        rel = np.array([[*offset(True, cells, p[i, 0], p[i, 1], p[i, 2], p, j), r2s[q]] for q, j in enumerate(idx[:m])]).reshape(m, 4)
        d = p[i] - p
        d[:, 0] -= np.round(d[:, 0])  # period 1 m on x
        r2 = (d**2).sum(1)
        want = np.flatnonzero((r2 < support**2) & (np.arange(n) != i))
        assert sorted(idx[:m]) == list(want)
        assert np.allclose(rel[:m, :3], d[idx[:m]], rtol=0, atol=1e-15)
        assert np.allclose(rel[:m, 3], r2[idx[:m]], rtol=0, atol=1e-15)


def test_inactive_particles_are_never_neighbours():
    rng = np.random.default_rng(2)
    pos = np.zeros((400, 3))
    pos[:, :2] = rng.random((400, 2))
    active = rng.random(400) > 0.3
    grid = make_grid((0, 0, 0), (1, 1, 0), 0.1)
    order, cells = sort_by_cell(pos, active, grid)
    assert cells.start[-2] == active.sum()
    p = pos[order]
    got = count_neighbours(p, cells, 0.1)[: active.sum()]
    want = brute_force(p[: active.sum()], 0.1, [0, 0, 0])
    assert (got == want).all()


def test_nearest_distance():
    pos = np.array([[0.5, 0.5, 0.0], [0.2, 0.2, 0.0]])
    grid = make_grid((0, 0, 0), (1, 1, 0), 0.2)
    order, cells = sort_by_cell(pos, np.ones(2, bool), grid)
    pts = np.array([[0.5, 0.6, 0.0], [0.9, 0.9, 0.0]])
    d = nearest(pts, pos[order], cells, grid, 0.2)[0]
    assert d[0] == pytest.approx(0.1) and d[1] == pytest.approx(0.2)


@pytest.mark.parametrize("dim", [2, 3])
def test_nearest_to_matches_brute_force(dim):
    """Distances and indices of nearest_to equal brute force, for query points inside, beside
    and far outside the cloud; in 2D z is flat (one cell), in 3D the cloud is a flat plate
    queried from above and below."""
    rng = np.random.default_rng(3)
    others = np.zeros((500, 3))
    others[:, :2] = rng.random((500, 2))
    pts = np.zeros((800, 3))
    pts[:, :2] = rng.random((800, 2)) * 1.6 - 0.3
    if dim == 3:
        pts[:, 2] = rng.random(800) * 0.2 - 0.1
    reach = 0.05
    d, k = nearest_to(pts, others, reach, index=True)
    r = np.sqrt(((pts[:, None, :] - others[None, :, :]) ** 2).sum(-1))
    near = r.min(1) < reach
    assert np.allclose(d[near], r.min(1)[near], rtol=0, atol=1e-15)
    assert (k[near] == r.argmin(1)[near]).all()
    assert (d[~near] == reach).all() and (k[~near] == -1).all()
    assert 100 < near.sum() < 700  # both kinds of point are tested


def test_short_periodic_axis_is_refused():
    with pytest.raises(ValueError, match="under 3 kernel supports"):
        make_grid((0, 0, 0), (0.25, 1, 0), 0.1, (True, False, False))
