"""Shapes at dp: the interface convention, fillbox flood fill, circles, cylinders, polygons."""

import math

import numpy as np
import pytest

from sphcore.config.scene import SceneError, scene_from_dict
from sphcore.geometry import shapes
from sphcore.prepare.particles import build_particles

TANK = {"dim": 2, "dp": 0.1, "domain": {"min": [-0.5, -0.5], "max": [2.5, 2.5]}, "time": {"tmax": 0.1}, "sph": {"coefh": 1.0}}


def test_box_walls_sit_half_dp_outside_the_interface():
    w = shapes.box_walls([0, 0, 0], [1, 1, 0], 0.1, 2, 2, ["xmin", "xmax", "ymin"])
    assert np.isclose(w[:, 1].min(), -0.15) and np.isclose(w[:, 0].min(), -0.15)
    assert w[:, 1].max() < 1.0  # open top: no rim above the box
    # bottom: x from -0.15 to 1.15 in steps of dp (14 columns), 2 layers; sides: 10 rows x 2 layers x 2
    assert len(w) == 14 * 2 + 10 * 2 * 2


def test_fillbox_fills_exactly_what_the_walls_enclose():
    d = dict(
        TANK,
        geometry=[
            {"type": "box", "role": "boundary", "min": [0, 0], "max": [2, 2], "hollow": True, "layers": 2},
            {"type": "box", "role": "boundary", "min": [0.8, 0.0], "max": [1.2, 1.0]},  # a block on the floor
            {"type": "fillbox", "seed": [0.3, 1.5], "min": [0, 0], "max": [2, 2]},
        ],
    )
    parts = build_particles(scene_from_dict(d))
    fluid = parts.pos[parts.kind == 0]
    # the 20 x 20 lattice minus the block's 4 x 10 points: the block's particles sit dp/2 inside its
    # outline and the fluid dp/2 outside it, so both touch at exactly dp
    assert len(fluid) == 400 - 40
    bound = parts.pos[parts.kind != 0]
    d = np.sqrt(((fluid[:, None, :2] - bound[None, :, :2]) ** 2).sum(-1)).min()
    assert d == pytest.approx(0.1)
    assert fluid[:, :2].min() > 0 and fluid[:, :2].max() < 2


def test_fillbox_stays_out_of_a_sloping_polygon():
    # a sloping edge off the lattice leaves points less than dp/2 inside the polygon without wall
    # particles (and 0.9 dp or more from them): the fill must not put fluid there
    bump = [[0.5, 0.0], [1.5, 0.0], [1.0, 0.37]]
    d = dict(
        TANK,
        geometry=[
            {"type": "box", "role": "boundary", "min": [0, 0], "max": [2, 2], "hollow": True, "layers": 2},
            {"type": "polygon", "role": "boundary", "vertices": bump},
            {"type": "fillbox", "seed": [0.3, 1.5], "min": [0, 0], "max": [2, 2]},
        ],
    )
    parts = build_particles(scene_from_dict(d))
    fluid = parts.pos[parts.kind == 0]
    v = np.array(bump)
    assert not shapes.inside_polygon(fluid[:, 0], fluid[:, 1], v[:, 0], v[:, 1]).any()
    # such skin points exist here: inside, within dp/2 of an edge, 0.9 dp or more from the walls
    grid = shapes.box_solid([0, 0, 0], [2, 2, 0], 0.1, 2)
    skin = shapes.inside_polygon(grid[:, 0], grid[:, 1], v[:, 0], v[:, 1])
    skin &= shapes.distance_to_edges(grid[:, 0], grid[:, 1], v[:, 0], v[:, 1]) < 0.05
    bound = parts.pos[parts.kind != 0]
    far = np.sqrt(((grid[skin, None, :2] - bound[None, :, :2]) ** 2).sum(-1)).min(1) >= 0.09
    assert far.sum() >= 1


def test_fillbox_seed_on_a_wall_is_refused():
    d = dict(
        TANK,
        geometry=[
            {"type": "box", "role": "boundary", "min": [0, 0], "max": [2, 2], "hollow": True, "layers": 2},
            {"type": "box", "role": "boundary", "min": [0.8, 0.0], "max": [1.2, 1.0]},
            {"type": "fillbox", "seed": [1.0, 0.5], "min": [0, 0], "max": [2, 2]},
        ],
    )
    with pytest.raises(SceneError, match=r"geometry\[2\]\.seed"):
        build_particles(scene_from_dict(d))


def test_disc_rings_and_fluid_area():
    ring = shapes.disc((0.0, 0.0), 1.0, 0.05, "boundary", layers=2)
    r = np.hypot(ring[:, 0], ring[:, 1])
    assert np.allclose(sorted(set(np.round(r, 9))), [0.925, 0.975])
    fluid = shapes.disc((0.0, 0.0), 1.0, 0.05, "fluid")
    assert len(fluid) * 0.05**2 == pytest.approx(math.pi, rel=0.01)


def test_cylinder_stacks_the_section():
    c = shapes.cylinder((0.0, 0.0, 0.0), 0.2, 0.5, "z", 0.05, "boundary", layers=1)
    assert len(np.unique(np.round(c[:, 2], 9))) == 10
    assert np.allclose(np.hypot(c[:, 0], c[:, 1]), 0.175)


def test_polygon_layers_and_fill():
    # the lattice (i + 1/2) dp, dp = 0.05, inside x + y < 2: i + j <= 38, 39 * 40 / 2 = 780 points
    tri = [[0, 0], [2, 0], [0, 2]]
    full = shapes.polygon(tri, 0.05, "fluid")
    assert len(full) == 780
    # two layers: the points >= dp/2 from every edge (all 780) less those >= 2.5 dp from every
    # edge (i, j >= 2 and (2 - (i + j + 1) dp) / sqrt 2 >= 2.5 dp: i + j <= 35, 32 * 33 / 2 = 528)
    shell = shapes.polygon(tri, 0.05, "boundary", layers=2)
    assert len(shell) == 780 - 528
    x, y = shell[:, 0], shell[:, 1]
    dist = np.minimum(np.minimum(x, y), (2 - x - y) / np.sqrt(2))
    assert dist.min() >= 0.025 - 1e-12 and dist.max() < 0.125


def test_conformal_polygon_layers_follow_the_outline():
    # the same triangle drawn along its outline: layer k lies (k + 1/2) dp inside every edge, and
    # its length is the inward offset's, a similar triangle scaled by (r - delta) / r about the
    # incentre (inradius r = 2 - sqrt 2): round(length / dp) points, less at most one per corner
    # where two would sit nearer than 3/4 dp
    tri, dp = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]), 0.05
    pts = shapes.polygon(tri, dp, "boundary", layers=2, conformal=True)
    d = shapes.distance_to_edges(pts[:, 0], pts[:, 1], tri[:, 0], tri[:, 1]) / dp
    r, perimeter = 2 - math.sqrt(2), 4 + 2 * math.sqrt(2)
    for k in (0, 1):
        on = np.abs(d - (k + 0.5)) < 1e-9
        expected = round(perimeter * (r - (k + 0.5) * dp) / r / dp)  # 131 and 119
        assert expected - 3 <= on.sum() <= expected, (k, on.sum(), expected)
    assert (np.abs(d - 0.5) < 1e-9).sum() + (np.abs(d - 1.5) < 1e-9).sum() == len(pts)
    gap = np.sqrt(((pts[:, None, :2] - pts[None, :, :2]) ** 2).sum(-1)) + np.eye(len(pts))
    assert gap.min() >= 0.75 * dp
    twice = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 0.0], [0.0, 2.0]])  # a corner given twice
    assert np.array_equal(shapes.polygon(twice, dp, "boundary", layers=2, conformal=True), pts)


def test_conformal_layers_leave_no_staircase_under_a_slope():
    # a bed with a triangular bump: on the lattice the outer layer sinks up to 2.5 dp below the
    # slopes (the staircase); drawn along the outline it lies dp/2 below them everywhere (within
    # the arcs' sampling round the reflex feet of the bump, dp / 4000), and mDBC gives every
    # outer particle d = dp/2
    bed = [[0, 0], [0.5, 0], [1.0, 0.37], [1.5, 0], [2, 0], [2, -0.3], [0, -0.3]]
    v = np.array(bed, float)
    lattice = shapes.polygon(v, 0.05, "boundary", layers=2)
    assert shapes.distance_to_edges(lattice[:, 0], lattice[:, 1], v[:, 0], v[:, 1]).max() > 2.4 * 0.05
    d = dict(
        TANK,
        geometry=[
            {"type": "box", "role": "boundary", "min": [0, 0], "max": [2, 2], "hollow": True, "faces": ["xmin", "xmax"], "layers": 2},
            {"type": "polygon", "role": "boundary", "vertices": bed, "conformal": True, "layers": 2},
            {"type": "fillbox", "seed": [0.3, 1.5], "min": [0, 0], "max": [2, 2]},
        ],
    )
    scene = scene_from_dict(d)
    parts = build_particles(scene)
    bed_pts = parts.pos[parts.shape == 1]
    dist = shapes.distance_to_edges(bed_pts[:, 0], bed_pts[:, 1], v[:, 0], v[:, 1]) / 0.1
    layer = np.round(dist - 0.5)
    assert set(layer) == {0.0, 1.0} and np.allclose(dist, layer + 0.5, atol=1 / 4000)
    fluid = parts.pos[parts.kind == 0]
    assert not shapes.inside_polygon(fluid[:, 0], fluid[:, 1], v[:, 0], v[:, 1]).any()
    from sphcore.walls.normals import compute_normals

    _, nd = compute_normals(scene, parts.pos, parts.kind, 2 * 0.1)
    outer = np.flatnonzero(parts.shape == 1)[layer == 0]
    assert np.allclose(nd[outer], 0.05, atol=0.1 / 4000)


def test_conformal_is_for_boundary_polygons():
    d = dict(TANK, geometry=[{"type": "polygon", "role": "fluid", "vertices": [[0, 0], [1, 0], [0, 1]], "conformal": True}])
    with pytest.raises(SceneError, match=r"geometry\[0\]\.conformal"):
        scene_from_dict(d)
