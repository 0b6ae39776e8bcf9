"""Boundary normals for mDBC (English et al. 2022; docs/physics.md §10): for each boundary particle, the unit vector n to
its nearest point on the fluid/wall interface and the distance d to it [m].

The interface of every boundary shape is known analytically (shapes.py draws particles so that
it lies dp/2 beyond the outermost layer): the faces of a box, a circle or a cylinder's mantle, the
edges of a polygon, the triangles of a surface mesh. A particle's candidates are its projections onto every such primitive of every
boundary shape; a candidate counts only if the fluid side of it is free of boundary particles
(the point dp/2 beyond it along the normal is over CLEAR dp from every boundary particle: a point
of a buried face lands on a layer of the other shape, at most dp/2 from one of its particles), so
faces buried inside the union of several shapes (a step standing on a floor) are never used.
The nearest valid candidate wins; when several distinct ones tie (a particle on the diagonal of a
corner of a solid), the direction is their mean and d the distance along it to the nearest of
their planes, so the ghost x_b + 2 d n is mirrored through the corner point (as DualSPHysics' GenCase normals do).
Particles with no valid candidate within `cutoff` (2h) get n = 0, d = 0: they act as DBC.
"""

from dataclasses import dataclass

import numpy as np

from sphcore.core.codes import FLUID
from sphcore.core.nearest import nearest_to
from sphcore.geometry import mesh, shapes

CLEAR = 0.52  # [dp] dp/2 beyond a valid interface point, no boundary particle is this near
TIE = 1e-3  # [dp] candidates this close to the nearest one are tied


def _pad(v):
    return np.array(list(v) + [0.0] * (3 - len(v)), float)


def _box_faces(s, dp, dim):
    """Projections onto each interface face of a box: x clamped into the box, then put on the face."""
    lo = np.array([shapes.snap(x, dp) for x in _pad(s["min"])])
    hi = np.array([shapes.snap(x, dp) for x in _pad(s["max"])])
    faces = s.get("faces") if s.get("hollow") else [a + e for a in "xyz"[:dim] for e in ("min", "max")]

    def face(d, value):
        def project(x):
            q = np.clip(x, lo, hi)
            q[:, d] = value
            q[:, dim:] = x[:, dim:]
            return q

        return project

    return [face("xyz".index(f[0]), (lo if f[1:] == "min" else hi)["xyz".index(f[0])]) for f in faces]


def _round(s, dim):
    """Projection onto a circle (2D) or a cylinder's mantle, clamped along its length (3D)."""
    c = _pad(s["center"])
    R = float(s["radius"])
    a = "xyz".index(s.get("axis", "z")) if dim == 3 else 2

    def project(x):
        r = x - c
        along = r[:, a].copy()
        r[:, a] = 0.0
        norm = np.linalg.norm(r, axis=1)
        norm[norm == 0.0] = np.nan  # the centre has no nearest point
        q = c + r * (R / norm)[:, None]
        q[:, a] = c[a] + np.clip(along, 0.0, s.get("length", 0.0)) if dim == 3 else x[:, a]
        return q

    return [project]


def _polygon_edges(s):
    v = np.array([_pad(p) for p in s["vertices"]])

    def edge(a, b):
        e = b - a

        def project(x):
            t = np.clip((x - a) @ e / (e @ e), 0.0, 1.0)
            return a + t[:, None] * e

        return project

    return [edge(v[i], v[(i + 1) % len(v)]) for i in range(len(v))]


def interface_primitives(scene):
    """Projection functions x (n, 3) -> nearest point (n, 3) on each interface piece of every
    boundary shape of the scene."""
    out = []
    for s in scene.geometry:
        if s.get("role") != "boundary":
            continue
        if s["type"] == "box":
            out += _box_faces(s, scene.dp, scene.dim)
        elif s["type"] in ("circle", "cylinder"):
            out += _round(s, scene.dim)
        elif s["type"] == "polygon":
            out += _polygon_edges(s)
        elif s["type"] == "mesh":
            out.append(mesh.projector(mesh.load_surface(mesh.mesh_path(scene, s))))
    return out


def compute_normals(scene, pos, kind, cutoff):
    """Unit normals (N, 3) and distances (N,) [m] of the boundary particles among `pos` (zero for
    fluid particles and for boundary particles farther than `cutoff` [m] from the interface)."""
    dp, dim = scene.dp, scene.dim
    n = len(pos)
    normal = np.zeros((n, 3))
    dist = np.zeros(n)
    bound = np.flatnonzero(kind != FLUID)
    prims = interface_primitives(scene)
    if len(bound) == 0 or not prims:
        return normal, dist
    xb = pos[bound]
    k = len(prims)
    proj = np.stack([p(xb) for p in prims], axis=1)  # (m, k, 3)
    vec = proj - xb[:, None, :]
    d = np.linalg.norm(vec, axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = vec / d[:, :, None]
    probe = (proj + 0.5 * dp * u).reshape(-1, 3)
    ok = np.isfinite(probe).all(1)
    clear = np.zeros(len(probe), bool)
    clear[ok] = nearest_to(probe[ok], xb, 2 * dp) >= CLEAR * dp
    valid = clear.reshape(-1, k) & (d > 1e-9 * dp) & (d <= cutoff)
    dv = np.where(valid, d, np.inf)
    dmin = dv.min(1)
    has = np.isfinite(dmin)
    tied = valid & (dv <= dmin[:, None] + TIE * dp)
    # tied candidates at one point (the corner reached by clamping) or distinct (a diagonal)
    umean = (u * tied[:, :, None]).sum(1)
    umean_len = np.linalg.norm(umean, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        un = umean / umean_len[:, None]
        along = np.where(tied, dv / (u * un[:, None, :]).sum(2), np.inf).min(1)
    # distinct tied candidates far apart (both faces of a plate) give a long mean: take the first
    far = has & (along > 1.5 * cutoff)
    if far.any():
        first = np.argmax(tied[far], axis=1)
        un[far] = u[far, first]
        along[far] = dv[far, first]
    nrm = np.where(has[:, None], un, 0.0)
    length = np.where(has, along, 0.0)
    bad = has & ~(np.isfinite(length) & (length > 0) & (umean_len > 1e-12))
    nrm[bad], length[bad] = 0.0, 0.0
    nrm[:, dim:] = 0.0
    normal[bound], dist[bound] = nrm, length
    return normal, dist


@dataclass
class NormalCheck:
    """What is wrong with a set of normals, per problem: the boundary particle indices."""

    missing: np.ndarray  # within 2h of the fluid, no normal
    outward: np.ndarray  # the normal points away from the nearest fluid particle
    ghost_inside: np.ndarray  # first layer: the ghost x_b + 2 d n lies in a boundary or outside the domain
    wrong_length: np.ndarray  # x_b + d n is not on the interface (dp/2 beyond the outer layer)

    PROBLEMS = {
        "missing": "within 2h of the fluid without a normal",
        "outward": "normal pointing away from the fluid",
        "ghost_inside": "first-layer ghost node inside a boundary or outside the domain",
        "wrong_length": "normal length that does not reach the interface (dp/2 beyond the outer layer)",
    }

    def flags(self, n):
        """Per particle: 0 fine, else 1 + the index of its first problem in PROBLEMS."""
        f = np.zeros(n, np.int8)
        for k, name in reversed(list(enumerate(self.PROBLEMS))):
            f[getattr(self, name)] = k + 1
        return f

    def count(self):
        return {k: len(getattr(self, k)) for k in self.PROBLEMS}

    @property
    def ok(self):
        return not any(self.count().values())


def check_normals(scene, pos, kind, normal, dist, h, needs=None):
    """Check the normals of the boundary particles `needs` (bool (N,); default all boundary) at
    t = 0 against the fluid in `pos` (docs/physics.md §10)."""
    dp, dim = scene.dp, scene.dim
    fluid = kind == FLUID
    bound = ~fluid if needs is None else needs & ~fluid
    lo = np.array(scene.domain_min)
    hi = np.array(scene.domain_max)
    xb_all = pos[~fluid]
    near_fluid = np.zeros(len(pos), bool)
    dist_f, k_f = nearest_to(pos[~fluid], pos[fluid], 2 * h, index=True)
    near_fluid[~fluid] = dist_f < 2 * h * (1 - 1e-9)
    to_fluid = np.zeros((len(pos), 3))
    to_fluid[~fluid] = np.where(k_f[:, None] >= 0, pos[fluid][np.maximum(k_f, 0)] - pos[~fluid], 0.0)
    has = dist > 0
    missing = np.flatnonzero(bound & near_fluid & ~has)
    idx = np.flatnonzero(bound & has)
    nrm, d, xb = normal[idx], dist[idx], pos[idx]
    # outward: the nearest fluid particle must lie on the normal's side
    outward = idx[near_fluid[idx] & ((to_fluid[idx] * nrm).sum(1) <= 0.0)]
    # the ghost of a first-layer particle (2d < 1.75 dp, corners included) must land in the fluid;
    # deeper ghosts may reach into a nearby body, where the interpolation falls back to Shepard
    ghost = xb + 2.0 * d[:, None] * nrm
    first = 2.0 * d < 1.75 * dp
    per = np.array(scene.periodic)
    outside = ((ghost[:, :dim] < lo[:dim]) | (ghost[:, :dim] > hi[:dim])) & ~per[:dim]
    in_bound = nearest_to(ghost, xb_all, 2 * dp) < 0.5 * dp
    ghost_inside = idx[first & (outside.any(1) | in_bound)]
    # the end of the normal x_b + d n must be on the interface: not inside the layers (dp/2 or
    # more from every boundary particle, and clear of them dp/2 further out) and not reaching
    # into the fluid (on sloping lattice walls the layers lie 0.5-1.5 dp from the interface)
    lim = xb + d[:, None] * nrm
    to_layer = nearest_to(lim, xb_all, 2 * dp)
    beyond = nearest_to(lim + 0.5 * dp * nrm, xb_all, 2 * dp)
    into_fluid = nearest_to(lim, pos[fluid], 2 * dp) < 0.1 * dp
    wrong = (to_layer < 0.45 * dp) | (beyond <= CLEAR * dp) | into_fluid
    return NormalCheck(missing, outward, ghost_inside, idx[wrong])
