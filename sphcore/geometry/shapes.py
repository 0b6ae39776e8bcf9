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


def polygon(vertices, dp, role, layers=None, conformal=False):
    """2D polygon on the global lattice (i + 1/2) dp: every point inside for fluid; for a
    boundary, the points inside between dp/2 and (layers + 1/2) dp from its edges (the interface),
    so that on sloping edges too the interface lies at least dp/2 beyond the outer layer.
    conformal=True draws a boundary's layers along the outline instead (polygon_layers)."""
    v = np.asarray(vertices, float)
    if role == "boundary" and conformal:
        return polygon_layers(v, dp, layers)
    pts = box_solid(v.min(0) - dp, v.max(0) + dp, dp, 2)
    x, y = pts[:, 0], pts[:, 1]
    keep = inside_polygon(x, y, v[:, 0], v[:, 1])
    if role == "boundary":
        dist = distance_to_edges(x, y, v[:, 0], v[:, 1])
        keep &= (dist >= 0.5 * dp * (1 - 1e-9)) & (dist < (layers + 0.5) * dp * (1 - 1e-6))
    return pts[keep]


def _level_curve(v, delta, step):
    """Points in order along the curve inside the polygon v (n, 2) at distance delta [m] from its
    edges, sampled about `step` apart: each edge shifted inward by delta, cut where another edge
    comes nearer (convex corners), joined by arcs of radius delta round reflex corners."""
    n = len(v)
    area2 = np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    turn = 1.0 if area2 > 0 else -1.0  # counter-clockwise: the inside lies left of every edge
    e = np.roll(v, -1, axis=0) - v
    t = e / np.linalg.norm(e, axis=1)[:, None]
    inward = turn * np.column_stack([-t[:, 1], t[:, 0]])
    pieces = []
    for i in range(n):
        j = (i + 1) % n
        m = max(2, math.ceil(np.linalg.norm(e[i]) / step))
        u = np.arange(m)[:, None] / m
        pieces.append(v[i] + u * e[i] + delta * inward[i])
        cross = t[i, 0] * t[j, 1] - t[i, 1] * t[j, 0]
        if turn * cross < 0:  # reflex corner at v[j]: the curve bends round it
            a0, a1 = math.atan2(inward[i, 1], inward[i, 0]), math.atan2(inward[j, 1], inward[j, 0])
            da = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
            m = max(2, math.ceil(abs(da) * delta / step))
            a = a0 + da * np.arange(m) / m
            pieces.append(v[j] + delta * np.column_stack([np.cos(a), np.sin(a)]))
    c = np.concatenate(pieces)
    keep = distance_to_edges(c[:, 0], c[:, 1], v[:, 0], v[:, 1]) >= delta * (1 - 1e-9)
    return c[keep & inside_polygon(c[:, 0], c[:, 1], v[:, 0], v[:, 1])]


def _resample_closed(c, dp):
    """round(L / dp) points evenly along the closed polyline c (m, 2) of length L."""
    seg = np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    count = max(1, round(s[-1] / dp))
    q = (np.arange(count) + 0.5) * s[-1] / count
    closed = np.vstack([c, c[:1]])
    return np.column_stack([np.interp(q, s, closed[:, 0]), np.interp(q, s, closed[:, 1])])


def polygon_layers(v, dp, layers):
    """Boundary particles of the 2D polygon v (n, 2) drawn along its outline: layer k on the curve
    (k + 1/2) dp inside the edges, spaced as near dp as its length allows, so a sloping interface
    lies dp/2 beyond the outer layer everywhere (no lattice staircase under it). Where the
    polygon is thinner than its layers, a point nearer than 3/4 dp to one already drawn (outer
    layers first) is left out."""
    v = v[np.any(np.roll(v, -1, axis=0) != v, axis=1)]  # a repeated corner has no edge to follow
    near = 0.75 * dp
    cells, kept = {}, []
    for k in range(layers):
        c = _level_curve(v, (k + 0.5) * dp, dp / 32)
        if len(c) < 2:
            break
        for p in _resample_closed(c, dp):
            i, j = math.floor(p[0] / near), math.floor(p[1] / near)
            around = (q for a in (i - 1, i, i + 1) for b in (j - 1, j, j + 1) for q in cells.get((a, b), ()))
            if all(math.hypot(p[0] - q[0], p[1] - q[1]) >= near for q in around):
                cells.setdefault((i, j), []).append(p)
                kept.append(p)
    out = np.zeros((len(kept), 3))
    out[:, :2] = np.reshape(kept, (-1, 2))
    return out
