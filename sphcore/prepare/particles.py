"""Turn a scene's geometry into particles: positions, kinds, mk numbers, initial velocity.

Shapes are drawn in order at the scene's dp. A fillbox floods, from its seed, the lattice points
of its box that are at least 0.9 dp from every particle drawn before it and outside every
boundary polygon drawn before it (so it fills exactly the region the walls enclose: a sloping
edge leaves lattice points less than dp/2 inside its polygon free of wall particles). Points just
outside a slope may sit on its interface, which the mDBC normals check refuses; keeping them dp/10
or dp/4 away instead made the wavemaker's first wave jet over its beach (test_stability).
The result is checked before anything runs: some fluid, nothing outside the domain, no fluid on top of a wall.
"""

from dataclasses import dataclass

import numpy as np

from sphcore.config.scene import Scene, SceneError
from sphcore.core.codes import FIXED, FLUID, MOVING
from sphcore.core.jit import jit
from sphcore.core.nearest import nearest_to
from sphcore.geometry import mesh, shapes

FILL_CLEARANCE = 0.9  # a fillbox point must be this many dp from any particle drawn before
OVERLAP = 0.5  # fluid closer than this many dp to a wall particle is an error


@dataclass
class Particles:
    """Particles of a scene before the run: arrays of length N (positions padded to 3)."""

    pos: np.ndarray  # (N, 3) [m]
    vel: np.ndarray  # (N, 3) [m/s]
    kind: np.ndarray  # (N,) FLUID / FIXED / MOVING
    mk: np.ndarray  # (N,) mk of the shape
    shape: np.ndarray  # (N,) index of the geometry item that made the particle

    def __len__(self):
        return len(self.kind)


def _shape_points(s, dp, dim, scene=None):
    t, role = s["type"], s.get("role", "fluid")
    pad = lambda v: list(v) + [0.0] * (3 - len(v))  # noqa: E731
    if t == "box":
        lo, hi = pad(s["min"]), pad(s["max"])
        if s.get("hollow"):
            return shapes.box_walls(lo, hi, dp, dim, s["layers"], s["faces"])
        return shapes.box_solid(lo, hi, dp, dim)
    if t == "circle":
        return shapes.disc(s["center"], s["radius"], dp, role, s.get("layers"), s.get("inside", False))
    if t == "cylinder":
        return shapes.cylinder(s["center"], s["radius"], s["length"], s["axis"], dp, role, s.get("layers"), s.get("inside", False))
    if t == "polygon":
        return shapes.polygon(s["vertices"], dp, role, s.get("layers"), s.get("conformal", False))
    if t == "mesh":
        surf = mesh.load_surface(mesh.mesh_path(scene, s))
        return mesh.mesh_points(surf, dp, role, s.get("layers"), s.get("inside", False))
    raise AssertionError(t)


@jit
def flood(free, seeds):
    """Cells of the boolean grid `free` (nx, ny, nz) connected through faces to any of the
    free cells in `seeds` (k, 3)."""
    nx, ny, nz = free.shape
    filled = np.zeros(free.shape, np.bool_)
    queue = np.empty((free.size, 3), np.int64)
    tail = 0
    for s in range(seeds.shape[0]):
        i, j, k = seeds[s, 0], seeds[s, 1], seeds[s, 2]
        if free[i, j, k] and not filled[i, j, k]:
            filled[i, j, k] = True
            queue[tail] = (i, j, k)
            tail += 1
    head = 0
    while head < tail:
        i, j, k = queue[head]
        head += 1
        for di, dj, dk in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            a, b, c = i + di, j + dj, k + dk
            if 0 <= a < nx and 0 <= b < ny and 0 <= c < nz and free[a, b, c] and not filled[a, b, c]:
                filled[a, b, c] = True
                queue[tail] = (a, b, c)
                tail += 1
    return filled


def fill_lattice(lo, hi, dp, dim, drawn, seeds, allowed=None):
    """Lattice points of the box [lo, hi] that are at least FILL_CLEARANCE dp from every particle
    in `drawn` (and, if given, for which allowed(points) is True) and connected to a seed point
    (k, 3) through such points. Returns (points, ok): ok says per seed whether it lay on one."""
    axes = [shapes._axis_points(lo[d], hi[d], dp) for d in range(dim)]
    pts = shapes._grid(axes, dim)
    shape = [len(a) for a in axes] + [1] * (3 - dim)
    base = [a[0] - 0.5 * dp for a in axes] + [0.0] * (3 - dim)  # the face below the first point
    free = nearest_to(pts, drawn, 2 * dp) >= FILL_CLEARANCE * dp
    if allowed is not None:
        free[free] = allowed(pts[free])
    free = free.reshape(shape)
    seeds = np.atleast_2d(np.asarray(seeds, float))
    idx = np.zeros((len(seeds), 3), np.int64)
    for d in range(dim):
        idx[:, d] = np.clip(np.floor((seeds[:, d] - base[d]) / dp), 0, shape[d] - 1)
    ok = free[idx[:, 0], idx[:, 1], idx[:, 2]]
    return pts[flood(free, idx).ravel()], ok


def clear_of_polygons(geometry):
    """A test over points (M, 3): outside every boundary polygon of `geometry` (scene shapes);
    None without such a polygon."""
    solids = [np.asarray(g["vertices"], float) for g in geometry if g["type"] == "polygon" and g["role"] == "boundary"]
    if not solids:
        return None

    def clear(p):
        ok = np.ones(len(p), bool)
        for v in solids:
            ok &= ~shapes.inside_polygon(p[:, 0], p[:, 1], v[:, 0], v[:, 1])
        return ok

    return clear


def _fillbox(s, dp, dim, drawn, src, key, allowed):
    pad = lambda v: list(v) + [0.0] * (3 - len(v))  # noqa: E731
    pts, ok = fill_lattice(pad(s["min"]), pad(s["max"]), dp, dim, drawn, [pad(s["seed"])], allowed)
    if not ok[0]:
        raise SceneError(src, f"{key}.seed", f"the seed {s['seed']} lies on or next to a wall at dp = {dp:g}")
    return pts


def build_particles(scene: Scene) -> Particles:
    """Draw every shape of the scene at its dp and check the result."""
    dp, dim, src = scene.dp, scene.dim, scene.source
    pos, vel, kind, mk, idx = [], [], [], [], []
    for i, s in enumerate(scene.geometry):
        key = f"geometry[{i}]"
        drawn = np.concatenate(pos) if pos else np.zeros((0, 3))
        if s["type"] == "fillbox":
            p = _fillbox(s, dp, dim, drawn, src, key, clear_of_polygons(scene.geometry[:i]))
        else:
            p = _shape_points(s, dp, dim, scene)
        if len(p) == 0:
            raise SceneError(src, key, f"the shape makes no particle at dp = {dp:g}")
        fluid = s.get("role", "fluid") == "fluid"
        v = np.zeros((len(p), 3))
        if fluid and "velocity" in s:
            v[:, :dim] = s["velocity"]
        pos.append(p)
        vel.append(v)
        moves = any(s["mk"] in mo["mk"] for mo in scene.motion)
        kind.append(np.full(len(p), FLUID if fluid else (MOVING if moves else FIXED), np.int32))
        mk.append(np.full(len(p), s["mk"], np.int32))
        idx.append(np.full(len(p), i, np.int32))
    parts = Particles(np.concatenate(pos), np.concatenate(vel), np.concatenate(kind), np.concatenate(mk), np.concatenate(idx))
    check_particles(scene, parts)
    return parts


def check_particles(scene: Scene, parts: Particles):
    """Errors for a particle set that cannot run: no fluid, outside the domain, overlaps."""
    src, dp = scene.source, scene.dp
    fluid = parts.kind == FLUID
    if not fluid.any():
        raise SceneError(src, "geometry", f"no fluid particles at dp = {dp:g}")
    lo = np.array(scene.domain_min)
    hi = np.array(scene.domain_max)
    dim = scene.dim
    outside = ((parts.pos[:, :dim] < lo[:dim]) | (parts.pos[:, :dim] > hi[:dim])).any(1)
    if outside.any():
        i = int(parts.shape[np.argmax(outside)])
        raise SceneError(
            src, f"geometry[{i}]", f"{int(outside.sum())} particle(s) lie outside the domain {lo[:dim].tolist()} .. {hi[:dim].tolist()}"
        )
    bound = ~fluid
    if bound.any():
        d = nearest_to(parts.pos[fluid], parts.pos[bound], 2 * dp)
        bad = d < OVERLAP * dp
        if bad.any():
            i = int(parts.shape[fluid][np.argmax(bad)])
            raise SceneError(
                src,
                f"geometry[{i}]",
                f"{int(bad.sum())} fluid particle(s) overlap boundary "
                f"particles (closer than {OVERLAP} dp): the fluid shape reaches into a wall",
            )
