"""Prescribed motion: positions, velocities and accelerations agree with each other (finite
differences of the positions) for every motion type, and normals turn with a rotating body."""

import math

import numpy as np
import pytest

from sphcore.walls.motion import kinematics

X0 = np.array([[1.0, 0.5, 0.0], [0.2, -0.3, 0.4]])
SPECS = [
    {"type": "linear", "velocity": [0.3, -0.1]},
    {"type": "sinusoidal", "amplitude": [0.02, 0.01], "frequency": 0.8, "phase": 0.3},
    {"type": "rotation", "center": [0.5, 0.5], "amplitude": 0.2, "frequency": 0.5, "phase": 0.0},
    {"type": "rotation", "center": [0.0, 0.0, 0.0], "axis": [0.0, 1.0, 1.0], "amplitude": 0.3, "frequency": 1.0, "phase": 0.5},
    {"type": "table", "time": [0.0, 1.0, 2.0, 3.0], "displacement": [[0, 0], [0.1, 0], [0.3, 0.1], [0.3, 0.1]]},
]


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s["type"])
def test_velocity_and_acceleration_are_derivatives(spec):
    t, e = (1.5 if spec["type"] == "table" else 0.37), 1e-5  # the table: mid-segment
    x_m, _, _, _ = kinematics(spec, X0, t - e)
    x0, v, a, _ = kinematics(spec, X0, t)
    x_p, _, _, _ = kinematics(spec, X0, t + e)
    assert np.allclose(v, (x_p - x_m) / (2 * e), rtol=1e-6, atol=1e-9)
    if spec["type"] != "table":
        assert np.allclose(a, (x_p - 2 * x0 + x_m) / e**2, rtol=1e-3, atol=1e-4)
    else:  # piecewise linear: a = 0 half an interval away from the corners (smoothed there)
        assert np.allclose(a, 0.0) and np.allclose(v[:, :2], [0.2, 0.1])


def test_rotation_turns_normals_and_keeps_distances():
    spec = SPECS[2]
    pos, vel, acc, R = kinematics(spec, X0, 0.5)  # theta = 0.2 sin(pi/2) = 0.2 rad
    assert np.allclose(R[:2, :2], [[math.cos(0.2), -math.sin(0.2)], [math.sin(0.2), math.cos(0.2)]])
    c = np.array([0.5, 0.5, 0.0])
    assert np.allclose(np.linalg.norm(pos - c, axis=1), np.linalg.norm(X0 - c, axis=1))
    assert np.allclose(vel, 0.0, atol=1e-12)  # at the turning point the angular velocity is 0


def test_moving_walls_carry_their_normals(tmp_path):
    from sphcore.config.scene import load_scene
    from sphcore.core.codes import MOVING
    from sphcore.run.loop import Run

    from ..conftest import SCENES

    sc = load_scene(
        SCENES / "sloshing_2d.yaml",
        ["output.vtk=false", "motion=[{mk: [0], type: rotation, center: [0.5, 0.0], amplitude: 0.1, frequency: 0.5}]"],
        dp=0.05,
    )
    run = Run(sc, tmp_path / "r")
    a, st = run.state.aux, run.state
    assert (st.kind[st.kind != 0] == MOVING).all()
    run.stepper.move_walls(0.5)  # theta = 0.1 sin(pi/2) = 0.1 rad, angular velocity 0
    R = np.array([[math.cos(0.1), -math.sin(0.1), 0], [math.sin(0.1), math.cos(0.1), 0], [0, 0, 1]])
    wall = st.kind != 0
    assert np.allclose(a["normal"][wall], a["normal_ref"][wall] @ R.T)
    assert np.allclose(st.pos[wall] - [0.5, 0, 0], (a["pos_ref"][wall] - [0.5, 0, 0]) @ R.T)
    assert np.allclose(st.vel[wall], 0.0, atol=1e-12)
    # the centripetal-free turning point: the acceleration is the angular one, -0.1 w^2 k x r
    w = 2 * math.pi * 0.5
    r = st.pos[wall] - [0.5, 0, 0]
    assert np.allclose(a["wall_acc"][wall][:, :2], -0.1 * w * w * np.stack([-r[:, 1], r[:, 0]], 1))
