"""Shapes drawn as particles at spacing dp; every function returns positions (n, 3) [m].

Convention: a shape's outline is the fluid/solid *interface*. Fluid particles sit at
(i + 1/2) dp inside it and wall particles at (k + 1/2) dp outside it, so a wall and the fluid
beside it start dp apart and the interface lies dp/2 beyond the outermost wall layer (as mDBC
assumes). All particles lie on one global lattice (i + 1/2) dp: box outlines snap to the nearest
lattice face i dp (a move of at most dp/2), so boxes that share an outline stay exactly dp apart
at every dp, with no gap where a length is not a multiple of dp.
"""

import math

import numpy as np


def snap(v, dp):
    """The lattice face i dp nearest to v [m]."""
    return math.floor(v / dp + 0.5) * dp


def _axis_points(a, b, dp):
    """Lattice coordinates (i + 1/2) dp inside [a, b]."""
    i0 = math.ceil(a / dp - 0.5 - 1e-9)
    i1 = math.floor(b / dp - 0.5 + 1e-9)
    return (np.arange(i0, i1 + 1) + 0.5) * dp


def _grid(axes, dim):
    mesh = np.meshgrid(*axes, indexing="ij")
    pts = np.zeros((mesh[0].size, 3))
    for d in range(dim):
        pts[:, d] = mesh[d].ravel()
    return pts


def box_solid(lo, hi, dp, dim):
    """Lattice points filling the box [lo, hi] (outline snapped to the lattice)."""
    return _grid([_axis_points(snap(lo[d], dp), snap(hi[d], dp), dp) for d in range(dim)], dim)


def box_walls(lo, hi, dp, dim, layers, faces):
    """Walls of `layers` layers outside the box [lo, hi] on the listed faces ('xmin', ...).

    A point outside the box belongs to the walls when every face it lies beyond is walled, so
    corners between two walled faces are filled and open faces leave no rim."""
    lo = [snap(lo[d], dp) for d in range(dim)]
    hi = [snap(hi[d], dp) for d in range(dim)]
    axes = []
    for d in range(dim):
        out = (np.arange(layers) + 0.5) * dp
        axes.append(np.concatenate([lo[d] - out[::-1], _axis_points(lo[d], hi[d], dp), hi[d] + out]))
    pts = _grid(axes, dim)
    keep = np.zeros(len(pts), bool)
    allowed = np.ones(len(pts), bool)
    for d in range(dim):
        below = pts[:, d] < lo[d]
        above = pts[:, d] > hi[d]
        keep |= below | above
        if f"{'xyz'[d]}min" not in faces:
            allowed &= ~below
        if f"{'xyz'[d]}max" not in faces:
            allowed &= ~above
    return pts[keep & allowed]


def _rings(radii, dp):
    pts = []
    for r in radii:
        if r <= 0.25 * dp:
            pts.append(np.zeros((1, 2)))
            continue
        n = max(3, int(round(2 * math.pi * r / dp)))
        t = (np.arange(n) + 0.5) * 2 * math.pi / n
        pts.append(np.column_stack([r * np.cos(t), r * np.sin(t)]))
    return np.concatenate(pts)


def disc(center, radius, dp, role, layers=None, inside=False):
    """2D circle of interface radius R: fluid points inside it, an obstacle of `layers` rings
    inside it (inside=False), or walls of `layers` rings around fluid inside it (inside=True)."""
    if role == "fluid":
        lo = [c - radius - dp for c in center[:2]]
        hi = [c + radius + dp for c in center[:2]]
        pts = box_solid(lo, hi, dp, 2)
        return pts[np.hypot(pts[:, 0] - center[0], pts[:, 1] - center[1]) < radius]
    k = np.arange(layers) + 0.5
    radii = radius + k * dp if inside else radius - k * dp
    xy = _rings(radii[radii > -0.25 * dp], dp)
    out = np.zeros((len(xy), 3))
    out[:, :2] = xy + np.asarray(center[:2])
    return out


def cylinder(center, radius, length, axis, dp, role, layers=None, inside=False):
    """3D cylinder: the disc() cross-section stacked at (j + 1/2) dp along `axis` (no caps)."""
    sec = disc((0.0, 0.0), radius, dp, role, layers, inside)[:, :2]
    along = _axis_points(0.0, length, dp)
    a = "xyz".index(axis)
    others = [d for d in range(3) if d != a]
    pts = np.zeros((len(sec) * len(along), 3))
    pts[:, a] = np.repeat(along, len(sec)) + center[a]
    pts[:, others[0]] = np.tile(sec[:, 0], len(along)) + center[others[0]]
    pts[:, others[1]] = np.tile(sec[:, 1], len(along)) + center[others[1]]
    return pts


def inside_polygon(x, y, vx, vy):
    """Even-odd rule for points (x, y) against the polygon with vertices (vx, vy)."""
    inside = np.zeros(x.shape, bool)
    n = len(vx)
    for i in range(n):
        x1, y1, x2, y2 = vx[i], vy[i], vx[(i + 1) % n], vy[(i + 1) % n]
        cross = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= cross & (x < xc)
    return inside


def distance_to_edges(x, y, vx, vy):
    d = np.full(x.shape, np.inf)
    n = len(vx)
    for i in range(n):
        ax, ay, bx, by = vx[i], vy[i], vx[(i + 1) % n], vy[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        t = np.clip(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        d = np.minimum(d, np.hypot(x - ax - t * ex, y - ay - t * ey))
    return d


def polygon(vertices, dp, role, layers=None):
    """2D polygon on the global lattice (i + 1/2) dp: every point inside for fluid; for a
    boundary, the points inside between dp/2 and (layers + 1/2) dp from its edges (the interface),
    so that on sloping edges too the interface lies at least dp/2 beyond the outer layer."""
    v = np.asarray(vertices, float)
    pts = box_solid(v.min(0) - dp, v.max(0) + dp, dp, 2)
    x, y = pts[:, 0], pts[:, 1]
    keep = inside_polygon(x, y, v[:, 0], v[:, 1])
    if role == "boundary":
        dist = distance_to_edges(x, y, v[:, 0], v[:, 1])
        keep &= (dist >= 0.5 * dp * (1 - 1e-9)) & (dist < (layers + 0.5) * dp * (1 - 1e-6))
    return pts[keep]
