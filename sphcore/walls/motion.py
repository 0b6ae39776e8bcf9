"""Prescribed motion of boundary mk (scene `motion`): position, velocity and acceleration of each
moving particle at time t from its initial position x0 [m, m/s, m/s^2].

    linear      x = x0 + U t
    sinusoidal  x = x0 + A sin(w t + phase),  w = 2 pi f
    rotation    x = c + R(theta) (x0 - c),  theta = amplitude sin(w t + phase), about `axis`
                (z in 2D), right-handed; normals turn with R(theta)
    table       x = x0 + D(t), D linear between the listed times (held outside them); the
                acceleration is the central difference of the velocity over the shortest interval
"""

import math

import numpy as np

from sphcore.core.codes import FLUID, MOVING
from sphcore.core.neighbours import wrap_periodic


def _rotation_matrix(axis, theta):
    """Rodrigues' rotation about the unit vector axis by theta [rad]; also returns K (axis cross)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(theta) * K + (1 - math.cos(theta)) * K @ K, K


def _pad(v):
    return np.array(list(v) + [0.0] * (3 - len(v)), float)


def kinematics(spec, x0, t):
    """(pos, vel, acc, R) of the particles with initial positions x0 (n, 3) at time t [s];
    R (3, 3) rotates their normals (identity for translations)."""
    kind = spec["type"]
    eye = np.eye(3)
    if kind == "linear":
        u = _pad(spec["velocity"])
        return x0 + u * t, np.broadcast_to(u, x0.shape).copy(), np.zeros_like(x0), eye
    if kind == "sinusoidal":
        A = _pad(spec["amplitude"])
        w = 2 * math.pi * spec["frequency"]
        ph = w * t + spec["phase"]
        return (
            x0 + A * math.sin(ph),
            np.broadcast_to(A * w * math.cos(ph), x0.shape).copy(),
            np.broadcast_to(-A * w * w * math.sin(ph), x0.shape).copy(),
            eye,
        )
    if kind == "rotation":
        c = _pad(spec["center"])
        w = 2 * math.pi * spec["frequency"]
        ph = w * t + spec["phase"]
        a = spec["amplitude"]
        theta, om, al = a * math.sin(ph), a * w * math.cos(ph), -a * w * w * math.sin(ph)
        R, K = _rotation_matrix(spec.get("axis", (0.0, 0.0, 1.0)), theta)
        r = (x0 - c) @ R.T
        kr = r @ K.T  # axis x r
        return c + r, om * kr, al * kr + om * om * (kr @ K.T), R
    if kind == "table":
        times = np.asarray(spec["time"], float)
        D = np.array([_pad(v) for v in spec["displacement"]])

        def disp(tt):
            return np.array([np.interp(tt, times, D[:, d]) for d in range(3)])

        dt = 0.5 * float(np.min(np.diff(times)))
        v = (disp(t + 0.5 * dt) - disp(t - 0.5 * dt)) / dt
        acc = (disp(t + dt) - 2 * disp(t) + disp(t - dt)) / (dt * dt)
        return (x0 + disp(t), np.broadcast_to(v, x0.shape).copy(), np.broadcast_to(acc, x0.shape).copy(), eye)
    raise ValueError(f"unknown motion type {kind!r}")


def reference_positions(spec, pos, t):
    """Initial positions x0 (n, 3) of particles that the motion has brought to `pos` at time t:
    every motion is x = R(t) x0 + b(t), so x0 = R^T (x - b)."""
    b, _, _, R = kinematics(spec, np.zeros((1, 3)), t)
    return (pos - b[0]) @ R


def moving_rows(spec, kind, mk):
    """Indices of the particles that motion `spec` moves (moving boundary of its mk)."""
    return np.flatnonzero((kind == MOVING) & np.isin(mk, spec["mk"]))


def walls_at(specs, pos, kind, mk, t):
    """Positions (n, 3) [m] with the moving walls where their motions have them at time t [s],
    from their scene (t = 0) positions `pos`; everything else as given."""
    out = np.array(pos, float)
    for spec in specs:
        sel = moving_rows(spec, kind, mk)
        out[sel] = kinematics(spec, out[sel], t)[0]
    return out


def tank_translation(specs, kind, mk, t):
    """The displacement b (3,) [m] at time t [s] when every boundary particle moves with one
    translation (a moving tank: linear, sinusoidal or table), so that the fluid can be drawn in
    the tank's frame and moved with it; None otherwise (fixed walls, several motions, a rotation)."""
    bound = kind != FLUID
    for spec in specs:
        if spec["type"] != "rotation" and bound.any() and len(moving_rows(spec, kind, mk)) == bound.sum():
            return kinematics(spec, np.zeros((1, 3)), t)[0][0]
    return None


class Motions:
    """The scene's prescribed motions applied to a state. The first time they meet a state they
    store its moving walls' reference (t = 0) positions in aux['pos_ref'], from walls that stand
    at their scene positions, or with walls_time [s] where their motion has them at that time (a
    snapshot of an earlier run); aux['wall_acc'] holds the walls' accelerations [m/s^2]."""

    def __init__(self, specs, state, walls_time=None):
        self.specs = specs
        a = state.aux
        self.new = "pos_ref" not in a  # not yet met (a resumed state has them)
        if self.new:
            a["pos_ref"] = state.pos.copy()
            a["wall_acc"] = np.zeros((len(state.rho), 3))
            if walls_time is not None:
                for spec, sel in self.sets(state):
                    a["pos_ref"][sel] = reference_positions(spec, state.pos[sel], walls_time)

    def sets(self, state):
        """(motion spec, indices of its particles) for each motion."""
        return [(spec, moving_rows(spec, state.kind, state.mk)) for spec in self.specs]

    def carry_normals(self, state):
        """Let the walls' normals (aux['normal'], given at the reference positions) turn with them."""
        if self.new:
            state.aux["normal_ref"] = state.aux["normal"].copy()

    def move(self, state, grid, t):
        """Put the moving walls where their motion has them at time t [s] (positions, velocities,
        accelerations and, when carried, turned normals)."""
        a = state.aux
        for spec, sel in self.sets(state):
            pos, vel, acc, R = kinematics(spec, a["pos_ref"][sel], t)
            wrap_periodic(pos, grid)
            state.pos[sel], state.vel[sel], a["wall_acc"][sel] = pos, vel, acc
            if "normal_ref" in a:
                a["normal"][sel] = a["normal_ref"][sel] @ R.T


def make_motions(scene, state, walls_time=None):
    """The scene's motions over `state`, or None when nothing moves."""
    return Motions(scene.motion, state, walls_time) if scene.motion else None
