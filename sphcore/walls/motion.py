"""Prescribed motion of boundary mk (scene `motion`): position, velocity and acceleration of each
moving particle at time t from its initial position x0 [m, m/s, m/s^2].

    linear      x = x0 + U t
    sinusoidal  x = x0 + A sin(w t + phase),  w = 2 pi f
    rotation    x = c + R(theta) (x0 - c),  theta = amplitude sin(w t + phase), about `axis`
                (z in 2D), right-handed; normals turn with R(theta)
    table       x = x0 + D(t), D linear between the listed times (held outside them); the
                acceleration is the central difference of the velocity over the shortest interval

Each motion at a time is a frame of FRAME floats (`frame_at`, on the host); `move_wall_particle`
puts one particle where its frame has it, in the CPU's loop (`move_walls`) and in the GPU's
kernel (gpu/motion.py) alike.
"""

import math

import numpy as np
from numba import prange

from sphcore.core.codes import FLUID, MOVING
from sphcore.core.jit import jit, pjit, shared
from sphcore.core.neighbours import wrap_point

# A motion at one time t as 24 floats, `frame_at`: [0] 0 for a translation, 1 for a rotation.
# Translation x = x0 + b, v = u, a = acc: [1:4] b [m], [4:7] u [m/s], [7:10] acc [m/s^2].
# Rotation r = R (x0 - c), x = c + r, v = om K r, a = al K r + om^2 K K r: [1:10] R (row by
# row), [10:13] c [m], [13:22] K (the cross product with the unit axis, row by row), [22] om
# [rad/s], [23] al [rad/s^2].
FRAME = 24


def _rotation_matrix(axis, theta):
    """Rodrigues' rotation about the unit vector axis by theta [rad]; also returns K (axis cross)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(theta) * K + (1 - math.cos(theta)) * K @ K, K


def _pad(v):
    return np.array(list(v) + [0.0] * (3 - len(v)), float)


def frame_at(spec, t) -> np.ndarray:
    """The motion `spec` at time t [s] as a frame (FRAME floats, layout above)."""
    kind = spec["type"]
    f = np.zeros(FRAME)
    if kind == "rotation":
        w = 2 * math.pi * spec["frequency"]
        ph = w * t + spec["phase"]
        a = spec["amplitude"]
        R, K = _rotation_matrix(spec.get("axis", (0.0, 0.0, 1.0)), a * math.sin(ph))
        f[0] = 1.0
        f[1:10], f[10:13], f[13:22] = R.ravel(), _pad(spec["center"]), K.ravel()
        f[22], f[23] = a * w * math.cos(ph), -a * w * w * math.sin(ph)
        return f
    if kind == "linear":
        u = _pad(spec["velocity"])
        b, acc = u * t, np.zeros(3)
    elif kind == "sinusoidal":
        A = _pad(spec["amplitude"])
        w = 2 * math.pi * spec["frequency"]
        ph = w * t + spec["phase"]
        b, u, acc = A * math.sin(ph), A * w * math.cos(ph), -A * w * w * math.sin(ph)
    elif kind == "table":
        times = np.asarray(spec["time"], float)
        D = np.array([_pad(v) for v in spec["displacement"]])

        def disp(tt):
            return np.array([np.interp(tt, times, D[:, d]) for d in range(3)])

        dt = 0.5 * float(np.min(np.diff(times)))
        b = disp(t)
        u = (disp(t + 0.5 * dt) - disp(t - 0.5 * dt)) / dt
        acc = (disp(t + dt) - 2 * b + disp(t - dt)) / (dt * dt)
    else:
        raise ValueError(f"unknown motion type {kind!r}")
    f[1:4], f[4:7], f[7:10] = b, u, acc
    return f


@shared
def move_particle(f, i, x0, pos, vel, acc):
    """Particle i of reference position x0[i] [m] under frame f: its position, velocity and
    acceleration into pos, vel, acc [m, m/s, m/s^2] (not wrapped)."""
    if f[0] == 0.0:
        for d in range(3):
            pos[i, d] = x0[i, d] + f[1 + d]
            vel[i, d] = f[4 + d]
            acc[i, d] = f[7 + d]
        return
    r0, r1, r2 = _turn(f, 1, x0[i, 0] - f[10], x0[i, 1] - f[11], x0[i, 2] - f[12])
    k0, k1, k2 = _turn(f, 13, r0, r1, r2)
    q0, q1, q2 = _turn(f, 13, k0, k1, k2)
    om, al = f[22], f[23]
    pos[i, 0], pos[i, 1], pos[i, 2] = f[10] + r0, f[11] + r1, f[12] + r2
    vel[i, 0], vel[i, 1], vel[i, 2] = om * k0, om * k1, om * k2
    acc[i, 0], acc[i, 1], acc[i, 2] = al * k0 + om * om * q0, al * k1 + om * om * q1, al * k2 + om * om * q2


@shared
def _turn(f, at, x, y, z):
    """M (x, y, z) for the 3 x 3 matrix M stored row by row in f[at : at + 9]."""
    return (
        f[at] * x + f[at + 1] * y + f[at + 2] * z,
        f[at + 3] * x + f[at + 4] * y + f[at + 5] * z,
        f[at + 6] * x + f[at + 7] * y + f[at + 8] * z,
    )


@shared
def move_wall_particle(i, frames, by_mk, grid, kind, mk, pos_ref, pos, vel, wall_acc, normal_ref, normal):
    """Sorted particle i, when a motion moves it (a moving boundary whose mk has a motion in
    by_mk: its row of frames, -1 none), put where frames has it: position (wrapped into the
    box), velocity, acceleration and, with normal_ref (None: not carried), its turned normal."""
    if kind[i] != MOVING or by_mk[mk[i]] < 0:
        return
    f = frames[by_mk[mk[i]]]
    move_particle(f, i, pos_ref, pos, vel, wall_acc)
    pos[i, 0], pos[i, 1], pos[i, 2] = wrap_point(grid, pos[i, 0], pos[i, 1], pos[i, 2])
    if normal_ref is not None:
        if f[0] == 0.0:
            normal[i, 0], normal[i, 1], normal[i, 2] = normal_ref[i, 0], normal_ref[i, 1], normal_ref[i, 2]
        else:
            normal[i, 0], normal[i, 1], normal[i, 2] = _turn(f, 1, normal_ref[i, 0], normal_ref[i, 1], normal_ref[i, 2])


_move_wall_particle = jit(inline="always")(move_wall_particle)


@pjit
def move_walls(frames, by_mk, grid, kind, mk, pos_ref, pos, vel, wall_acc, normal_ref, normal):
    """move_wall_particle for every particle."""
    for i in prange(kind.size):
        _move_wall_particle(i, frames, by_mk, grid, kind, mk, pos_ref, pos, vel, wall_acc, normal_ref, normal)


@jit
def _apply(f, x0, pos, vel, acc):
    for i in range(x0.shape[0]):
        move_particle(f, i, x0, pos, vel, acc)


def kinematics(spec, x0, t):
    """(pos, vel, acc, R) of the particles with initial positions x0 (n, 3) at time t [s];
    R (3, 3) rotates their normals (identity for translations)."""
    f = frame_at(spec, t)
    x0 = np.ascontiguousarray(x0, float)
    pos, vel, acc = np.empty_like(x0), np.empty_like(x0), np.empty_like(x0)
    _apply(f, x0, pos, vel, acc)
    return pos, vel, acc, f[1:10].reshape(3, 3).copy() if f[0] else np.eye(3)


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

    def frames(self, t):
        """(motions, FRAME) [SI]: each motion at time t [s]."""
        return np.stack([frame_at(spec, t) for spec in self.specs])

    def by_mk(self, state):
        """(max mk + 1,) int64: the motion (row of `frames`) that moves each mk, -1 none (the
        last motion that names an mk moves it)."""
        out = np.full(int(state.mk.max(initial=0)) + 1, -1, np.int64)
        for k, spec in enumerate(self.specs):
            out[[m for m in spec["mk"] if m < out.size]] = k
        return out

    def move(self, state, grid, t):
        """Put the moving walls where their motion has them at time t [s] (positions, velocities,
        accelerations and, when carried, turned normals)."""
        a = state.aux
        args = (self.frames(t), self.by_mk(state), grid, state.kind, state.mk, a["pos_ref"], state.pos, state.vel, a["wall_acc"])
        move_walls(*args, a.get("normal_ref"), a.get("normal"))


def make_motions(scene, state, walls_time=None):
    """The scene's motions over `state`, or None when nothing moves."""
    return Motions(scene.motion, state, walls_time) if scene.motion else None
