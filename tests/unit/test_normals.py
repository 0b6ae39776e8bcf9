"""Boundary normals (English et al. 2022; docs/physics.md §10): analytic values on walls, corners and curves, the check that
catches flipped, missing and wrong-length normals, and `sphcore normals`."""

import math

import numpy as np
import pytest

from sphcore.cli import main
from sphcore.config.scene import SceneError, load_scene, scene_from_dict
from sphcore.core.codes import FLUID
from sphcore.prepare.particles import build_particles
from sphcore.run.loop import Run
from sphcore.walls.normals import check_normals, compute_normals

from ..conftest import SCENES

DP = 0.05


def scene2d(geometry, dim=2, lo=(-0.3, -0.3), hi=(1.3, 1.3), **extra):
    return scene_from_dict(
        {
            "dim": dim,
            "dp": DP,
            "domain": {"min": list(lo), "max": list(hi)},
            "sph": {"coefh": 1.0},
            "geometry": geometry,
            "time": {"tmax": 0.01},
            **extra,
        }
    )


def normals_of(sc):
    parts = build_particles(sc)
    n, d = compute_normals(sc, parts.pos, parts.kind, 2 * sc.h)
    return parts, n, d


def at(parts, x, y, z=0.0):
    k = int(np.argmin(np.linalg.norm(parts.pos - [x, y, z], axis=1)))
    assert np.linalg.norm(parts.pos[k] - [x, y, z]) < 1e-9
    return k


TANK = [
    {"type": "box", "role": "boundary", "min": [0, 0], "max": [1, 1], "hollow": True, "faces": ["xmin", "xmax", "ymin"]},
    {"type": "box", "role": "fluid", "min": [0, 0], "max": [1, 0.5]},
]


def test_tank_walls_and_corner():
    parts, n, d = normals_of(scene2d(TANK))
    h = DP / 2
    k = at(parts, 0.5 - h, -h)  # floor, first layer: up, dp/2
    assert np.allclose(n[k], [0, 1, 0]) and math.isclose(d[k], h)
    k = at(parts, 0.5 - h, -3 * h)  # second layer: 1.5 dp
    assert np.allclose(n[k], [0, 1, 0]) and math.isclose(d[k], 3 * h)
    k = at(parts, 1 + h, 0.25 - h)  # right wall: towards -x
    assert np.allclose(n[k], [-1, 0, 0]) and math.isclose(d[k], h)
    k = at(parts, -h, -h)  # corner: to the corner point, the ghost mirrored through it
    assert np.allclose(n[k], [2**-0.5, 2**-0.5, 0]) and math.isclose(d[k], h * math.sqrt(2))
    assert np.allclose(parts.pos[k] + 2 * d[k] * n[k], [h, h, 0])
    k = at(parts, -h, -3 * h)  # off-diagonal corner particle: also through the corner
    assert np.allclose(parts.pos[k] + 2 * d[k] * n[k], [h, 3 * h, 0])
    # the third layer (2.5 dp) is within 2h = 2.83 dp (coefh 1): it has a normal too
    k = at(parts, 0.5 - h, -5 * h)
    assert math.isclose(d[k], 5 * h)
    assert (d[parts.kind == FLUID] == 0).all()


def test_solid_block_corner_and_circle():
    geo = [
        {"type": "box", "role": "boundary", "min": [0, 0], "max": [1, 1], "hollow": True},
        {"type": "box", "role": "boundary", "mk": 1, "min": [0.4, 0.4], "max": [0.6, 0.6]},
        {"type": "circle", "role": "boundary", "mk": 2, "center": [0.2, 0.8], "radius": 0.1},
        {"type": "fillbox", "seed": [0.1, 0.1], "min": [0, 0], "max": [1, 1]},
    ]
    parts, n, d = normals_of(scene2d(geo))
    h = DP / 2
    k = at(parts, 0.4 + h, 0.4 + h)  # block corner, inside: diagonal, mirrored through (0.4, 0.4)
    assert np.allclose(n[k], [-(2**-0.5), -(2**-0.5), 0]) and np.allclose(parts.pos[k] + 2 * d[k] * n[k], [0.4 - h, 0.4 - h, 0])
    k = at(parts, 0.5 - h, 0.6 - h)  # block top: up
    assert np.allclose(n[k], [0, 1, 0]) and math.isclose(d[k], h)
    ring = np.flatnonzero(parts.mk == 2)
    r = parts.pos[ring] - [0.2, 0.8, 0]
    rad = np.linalg.norm(r, axis=1)
    has = d[ring] > 0
    assert np.allclose(n[ring][has], r[has] / rad[has, None])  # radial, outwards
    assert np.allclose(d[ring][has], 0.1 - rad[has])
    chk = check_normals(scene2d(geo), parts.pos, parts.kind, n, d, scene2d(geo).h)
    assert chk.ok, chk.count()


def test_stepped_bed_uses_no_buried_face():
    # a step standing on the floor: its bottom face lies on the floor and must never be used
    geo = [
        TANK[0],
        {"type": "box", "role": "boundary", "mk": 1, "min": [0.5, 0], "max": [1, 0.2]},
        {"type": "fillbox", "seed": [0.1, 0.1], "min": [0, 0], "max": [1, 0.5]},
    ]
    sc = scene2d(geo)
    parts, n, d = normals_of(sc)
    step = parts.mk == 1
    assert (n[step, 1] > -1e-12).all()  # nothing points down into the floor
    h = DP / 2
    k = at(parts, 0.5 + h, h)  # step, bottom-left: towards -x only
    assert np.allclose(n[k], [-1, 0, 0])
    k = at(parts, 0.5 + h, -h)  # floor under the step's foot: to the concave corner (0.5, 0)
    assert np.allclose(parts.pos[k] + d[k] * n[k], [0.5, 0, 0])
    assert check_normals(sc, parts.pos, parts.kind, n, d, sc.h).ok


def test_3d_box_corner():
    geo = [
        {
            "type": "box",
            "role": "boundary",
            "min": [0, 0, 0],
            "max": [0.4, 0.4, 0.6],
            "hollow": True,
            "faces": ["xmin", "xmax", "ymin", "ymax", "zmin"],
        },
        {"type": "box", "role": "fluid", "min": [0, 0, 0], "max": [0.4, 0.4, 0.3]},
    ]
    sc = scene2d(geo, dim=3, lo=(-0.3, -0.3, -0.3), hi=(0.7, 0.7, 0.9))
    parts, n, d = normals_of(sc)
    h = DP / 2
    k = at(parts, -h, -h, -h)
    assert np.allclose(n[k], np.full(3, 3**-0.5)) and math.isclose(d[k], h * math.sqrt(3))
    k = at(parts, 0.2 - h, 0.2 - h, -h)
    assert np.allclose(n[k], [0, 0, 1]) and math.isclose(d[k], h)
    assert check_normals(sc, parts.pos, parts.kind, n, d, sc.h).ok


def test_check_catches_flipped_missing_and_wrong_length():
    sc = scene2d(TANK)
    parts, n, d = normals_of(sc)
    h = DP / 2
    flip, gone, longer = at(parts, 0.3 - h, -h), at(parts, 0.5 - h, -h), at(parts, 0.7 - h, -3 * h)
    n[flip] *= -1
    d[gone], n[gone] = 0.0, 0.0
    d[longer] = 0.5 * DP  # a second-layer particle given a first-layer length
    chk = check_normals(sc, parts.pos, parts.kind, n, d, sc.h)
    assert gone in chk.missing and len(chk.missing) == 1
    assert flip in chk.outward and len(chk.outward) == 1
    # a flipped normal ends inside the wall too; both ghosts land in the wall
    assert set(chk.wrong_length) == {flip, longer}
    assert set(chk.ghost_inside) == {flip, longer}
    d2 = d.copy()
    d2[at(parts, 0.9 - h, -h)] = DP  # doubled (the ghost's length given as d)
    assert at(parts, 0.9 - h, -h) in check_normals(sc, parts.pos, parts.kind, n, d2, sc.h).wrong_length


THIN = [
    {"type": "box", "role": "boundary", "min": [0, 0], "max": [1, 1], "hollow": True},
    {"type": "box", "role": "boundary", "mk": 3, "min": [0.5, 0.0], "max": [0.55, 0.6]},  # one layer
    {"type": "box", "role": "fluid", "min": [0, 0], "max": [0.5, 0.5]},
    {"type": "box", "role": "fluid", "min": [0.55, 0], "max": [1, 0.5]},
]


def test_run_refuses_bad_mdbc_normals(tmp_path):
    # a one-layer plate with fluid on both sides has no interface direction: no normal
    sc = scene2d(THIN, boundary={"default": {"method": "mdbc", "slip": 2}})
    with pytest.raises(SceneError) as e:
        Run(sc, tmp_path / "r")
    msg = str(e.value)
    assert "within 2h of the fluid without a normal" in msg and "(mk [3])" in msg
    assert (tmp_path / "r" / "normals" / f"{sc.name}_bound.vtk").is_file() and "_bound.vtk" in msg
    assert not (tmp_path / "r" / "state.nc").exists()
    Run(scene2d(THIN), tmp_path / "dbc")  # the same plate with DBC runs


def test_normals_command(tmp_path, capsys):
    code = main(
        [
            "normals",
            str(SCENES / "hydrostatic_tank_2d.yaml"),
            "--dp",
            "0.05",
            "--out",
            str(tmp_path),
            "--set",
            "boundary.default.method=mdbc",
            "--set",
            "boundary.default.slip=2",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0, out
    assert "mk 0: 282 particles, mdbc slip 2, 276 with a normal" in out
    for f in ("hydrostatic_tank_2d_bound.vtk", "hydrostatic_tank_2d_fluid.vtk", "hydrostatic_tank_2d_normals.png"):
        assert (tmp_path / f).stat().st_size > 0
    import pyvista as pv

    b = pv.read(tmp_path / "hydrostatic_tank_2d_bound.vtk")
    assert {"normal", "normal_dist", "ghost", "condition", "problem", "mk"} <= set(b.point_data.keys())
    assert (b["condition"] == 2).all() and (b["problem"] == 0).all()


def test_normals_command_fails_on_a_bad_setup(tmp_path, capsys):
    import yaml

    scene = tmp_path / "thin.yaml"
    scene.write_text(
        yaml.safe_dump(
            {
                "dim": 2,
                "dp": DP,
                "domain": {"min": [-0.3, -0.3], "max": [1.3, 1.3]},
                "sph": {"coefh": 1.0},
                "geometry": THIN,
                "time": {"tmax": 0.01},
                "boundary": {"plate": {"mk": [3], "method": "mdbc", "slip": 3}},
            }
        )
    )
    assert main(["normals", str(scene), "--no-picture"]) == 1
    out = capsys.readouterr().out
    assert "within 2h of the fluid without a normal" in out and "ERROR" in out


def test_boundary_conditions_per_mk_are_checked():
    base = load_scene(SCENES / "hydrostatic_tank_2d.yaml").raw
    for bad, key in (
        ({"walls": {"mk": [7], "method": "mdbc"}}, "boundary.walls.mk[0]"),
        ({"default": {"method": "dbc", "slip": 2}}, "boundary.default"),
        ({"default": {"method": "mdbc", "slip": 1, "no_penetration": True}}, "boundary.default.no_penetration"),
        ({"a": {"mk": [0], "method": "mdbc"}, "b": {"mk": [0], "method": "dbc"}}, "boundary.b.mk[0]"),
        ({"default": {"method": "mdbc", "slip": 4}}, "boundary.default.slip"),
    ):
        with pytest.raises(SceneError) as e:
            scene_from_dict({**base, "boundary": bad}, source="s.yaml")
        assert e.value.key == key, (bad, e.value)


def mesh_scene(tmp_path, geometry):
    import yaml

    path = tmp_path / "mesh_scene.yaml"
    path.write_text(
        yaml.safe_dump(
            {
                "dim": 3,
                "dp": DP,
                "domain": {"min": [-0.3, -0.3, -0.3], "max": [0.7, 0.7, 0.7]},
                "sph": {"coefh": 0.866025},
                "geometry": geometry,
                "time": {"tmax": 0.01},
            }
        )
    )
    return load_scene(path)


def test_mesh_container_matches_the_analytic_box(tmp_path):
    import pyvista as pv

    pv.Box(bounds=(0, 0.4, 0, 0.4, 0, 0.4)).triangulate().save(tmp_path / "tank.stl")
    fluid = {"type": "box", "role": "fluid", "min": [0, 0, 0], "max": [0.4, 0.4, 0.2]}
    sc_mesh = mesh_scene(tmp_path, [{"type": "mesh", "role": "boundary", "file": "tank.stl", "inside": True}, fluid])
    sc_box = mesh_scene(tmp_path, [{"type": "box", "role": "boundary", "min": [0, 0, 0], "max": [0.4, 0.4, 0.4], "hollow": True}, fluid])
    pm, nm, dm = normals_of(sc_mesh)
    pb, nb, db = normals_of(sc_box)
    # the same fluid, and wall particles where the box has them (minus the box's square outer
    # corners beyond (layers + 1/2) dp of the surface), with the same normals
    key = lambda p: [tuple(np.round(x / DP * 2).astype(int)) for x in p.pos]  # noqa: E731
    where = {k: i for i, k in enumerate(key(pb))}
    idx = np.array([where[k] for k in key(pm)])
    assert (pb.kind[idx] == pm.kind).all() and (pm.kind == FLUID).sum() == (pb.kind == FLUID).sum()
    assert np.allclose(nm, nb[idx], atol=1e-9) and np.allclose(dm, db[idx], atol=1e-9)
    assert (db[np.setdiff1d(np.arange(len(pb.kind)), idx)] == 0).all()  # the corners left out are deep
    assert check_normals(sc_mesh, pm.pos, pm.kind, nm, dm, sc_mesh.h).ok


def test_mesh_sphere_obstacle_normals_are_radial(tmp_path):
    import pyvista as pv

    R, c = 0.15, np.array([0.2, 0.2, 0.2])
    pv.Sphere(radius=R, center=c, theta_resolution=90, phi_resolution=90).save(tmp_path / "ball.obj")
    sc = mesh_scene(
        tmp_path,
        [
            {"type": "box", "role": "boundary", "min": [0, 0, 0], "max": [0.4, 0.4, 0.4], "hollow": True},
            {"type": "mesh", "role": "boundary", "mk": 1, "file": "ball.obj"},
            {"type": "fillbox", "seed": [0.02, 0.02, 0.02], "min": [0, 0, 0], "max": [0.4, 0.4, 0.4]},
        ],
    )
    parts, n, d = normals_of(sc)
    ball = (parts.mk == 1) & (d > 0)
    r = parts.pos[ball] - c
    rad = np.linalg.norm(r, axis=1)
    cosang = (n[ball] * r / rad[:, None]).sum(1)
    print(
        f"sphere mesh: {ball.sum()} normals, worst angle to the radius {np.degrees(np.arccos(cosang.min())):.2f} deg, "
        f"largest distance error {np.abs(d[ball] - (R - rad)).max() / DP:.4f} dp"
    )
    assert ball.sum() > 40  # the lattice points inside r < R - dp/2 (R = 3 dp)
    assert cosang.min() > math.cos(math.radians(3))  # the surface is faceted (90 x 90)
    assert np.abs(d[ball] - (R - rad)).max() < 0.02 * DP
    assert check_normals(sc, parts.pos, parts.kind, n, d, sc.h).ok


def test_mesh_errors_name_the_key(tmp_path):
    import pyvista as pv

    pv.Plane().triangulate().save(tmp_path / "open.stl")  # not closed
    for f, what in (("missing.stl", "no such mesh file"), ("open.stl", "not a closed surface")):
        with pytest.raises(SceneError) as e:
            mesh_scene(
                tmp_path,
                [
                    {"type": "mesh", "role": "boundary", "file": f},
                    {"type": "box", "role": "fluid", "min": [0, 0, 0], "max": [0.1, 0.1, 0.1]},
                ],
            )
        assert e.value.key == "geometry[0].file" and what in str(e.value)


def test_round_walls_from_inside_and_3d_cylinder():
    # a circular tank (walls outside the circle, fluid in it): normals point to the centre
    geo = [
        {"type": "circle", "role": "boundary", "center": [0.5, 0.5], "radius": 0.4, "inside": True},
        {"type": "circle", "role": "fluid", "center": [0.5, 0.5], "radius": 0.4},
    ]
    sc = scene2d(geo)
    parts, n, d = normals_of(sc)
    b = (parts.kind != FLUID) & (d > 0)
    r = parts.pos[b] - [0.5, 0.5, 0]
    rad = np.linalg.norm(r, axis=1)
    assert np.allclose(n[b], -r / rad[:, None]) and np.allclose(d[b], rad - 0.4)
    assert check_normals(sc, parts.pos, parts.kind, n, d, sc.h).ok
    # a 3D cylinder obstacle (axis z, no caps) standing in a box: radial normals on its mantle
    geo3 = [
        {"type": "box", "role": "boundary", "min": [0, 0, 0], "max": [0.4, 0.4, 0.4], "hollow": True},
        {"type": "cylinder", "role": "boundary", "mk": 1, "center": [0.2, 0.2, 0.0], "radius": 0.08, "length": 0.4, "axis": "z"},
        {"type": "fillbox", "seed": [0.02, 0.02, 0.02], "min": [0, 0, 0], "max": [0.4, 0.4, 0.4]},
    ]
    sc3 = scene2d(geo3, dim=3, lo=(-0.3, -0.3, -0.3), hi=(0.7, 0.7, 0.7))
    parts, n, d = normals_of(sc3)
    mantle = (parts.mk == 1) & (d > 0) & (parts.pos[:, 2] > 0.1) & (parts.pos[:, 2] < 0.3)
    r = parts.pos[mantle] - [0.2, 0.2, 0]
    r[:, 2] = 0
    rad = np.linalg.norm(r, axis=1)
    assert mantle.sum() > 20
    assert np.allclose(n[mantle], r / rad[:, None]) and np.allclose(d[mantle], 0.08 - rad)


def test_3d_picture_shows_each_mdbc_obstacle(tmp_path):
    # a 3D dam break with DBC tank walls and two mDBC obstacles (slip 2 and slip 3) in the
    # fluid's path: the picture must show both obstacles' colours through the tank walls and the
    # fluid, and gives each mDBC mk a view of its own
    import matplotlib.image as mpimg

    from sphcore.walls.report import COLOURS

    obstacles = (
        "geometry=[{type: box, role: boundary, mk: 0, min: [0.0, 0.0, 0.0], max: [1.6, 0.67, 0.6], "
        "hollow: true, faces: [xmin, xmax, ymin, ymax, zmin]}, "
        "{type: box, role: fluid, mk: 0, min: [0.0, 0.0, 0.0], max: [0.4, 0.67, 0.3]}, "
        "{type: box, role: boundary, mk: 1, min: [0.8, 0.1, 0.0], max: [0.95, 0.25, 0.2]}, "
        "{type: box, role: boundary, mk: 2, min: [1.1, 0.4, 0.0], max: [1.25, 0.55, 0.2]}]"
    )
    bc = "boundary={default: {method: dbc}, a: {mk: [1], method: mdbc, slip: 2}, b: {mk: [2], method: mdbc, slip: 3}}"
    code = main(["normals", str(SCENES / "dambreak_3d.yaml"), "--dp", "0.04", "--out", str(tmp_path), "--set", obstacles, "--set", bc])
    assert code == 0
    img = mpimg.imread(tmp_path / "dambreak_3d_normals.png")[..., :3]
    assert img.shape[1] > 2 * img.shape[0]  # three views side by side: all, mk 1, mk 2
    for mode in (0, 2, 3):
        rgb = np.array([int(COLOURS[mode][k : k + 2], 16) / 255 for k in (1, 3, 5)])
        share = float((np.abs(img - rgb).max(-1) < 0.06).mean())
        print(f"picture: {share:.4f} of the pixels in the colour of {mode}")
        assert share > 2e-4, mode
