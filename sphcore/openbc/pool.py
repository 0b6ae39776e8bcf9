"""The particles a run with open boundaries starts with (docs/physics.md §14): each zone's buffer
drawn in, the fluid it displaces removed, and the zone's pool of particle slots.

Each zone owns `capacity` particle slots (kind fluid, mk = the zone's mk, mass rho0 dp^dim),
numbered after the scene's particles: its buffer particles first, the rest free (status FREE).
A slot whose particle leaves the run (status LEFT) is free for the zone to reuse, so the state's
particle count never changes and state.nc keeps a fixed particle dimension.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphcore.config.errors import SceneError
from sphcore.config.zones import AXES, Zone, buffer_points
from sphcore.core.codes import FLUID, FREE
from sphcore.core.nearest import nearest_to

CLEAR_FLUID = 0.7  # fluid closer than this many dp to a buffer particle is removed at set-up
CLEAR_WALL = 0.5  # a wall particle closer than this many dp to a buffer particle is an error
SLOT_MARGIN = 1.25  # an inflow zone's slots: its buffer twice plus this many times the initial fluid


def _check_walls_through(zone: Zone, scene, wall_pos):
    """A wall beside the opening that reaches the plane must run through the whole buffer: on
    each side of the opening, the wall particles within 2h of it (laterally) that lie at the
    plane (0 <= s < 2h) must continue down to the buffer's back (s <= -W + dp/2)."""
    dim, dp, h = scene.dim, scene.dp, scene.h
    s = zone.s(wall_pos)
    for d in range(dim):
        if d == zone.axis:
            continue
        others = np.ones(len(wall_pos), bool)
        for e in range(dim):
            if e not in (d, zone.axis):
                others &= (wall_pos[:, e] >= zone.lo[e] - 2 * h) & (wall_pos[:, e] <= zone.hi[e] + 2 * h)
        for side, (a, b) in (("min", (zone.lo[d] - 2 * h, zone.lo[d])), ("max", (zone.hi[d], zone.hi[d] + 2 * h))):
            beside = others & (wall_pos[:, d] >= a) & (wall_pos[:, d] <= b)
            at_plane = beside & (s >= 0.0) & (s < 2 * h)
            if at_plane.any() and not (beside & (s <= -zone.depth + 0.5 * dp)).any():
                raise SceneError(
                    scene.source,
                    f"{zone.key}.box",
                    f"the wall beside the opening's {AXES[d]}{side} edge stops before the buffer's back "
                    f"(s = -{zone.depth:g} m): extend it through the zone and 2h beyond",
                )


@dataclass
class Pool:
    """The particles a scene starts with once its zones are added: arrays (N, ...) of the
    scene's particles without the fluid the zones clear, then each zone's slots (its buffer
    particles, then free slots); `zone` (N,) int32 (-1: none), `status` (N,) int32, and per zone
    its slot range and buffer count."""

    pos: np.ndarray
    vel: np.ndarray
    kind: np.ndarray
    mk: np.ndarray
    zone: np.ndarray
    status: np.ndarray
    slots: list  # (first, end) per zone
    cleared: int  # fluid particles removed to make room for buffers
    kept: np.ndarray  # (n,) bool: which of the given particles are kept (they come first, in order)


def add_zones(scene, pos, vel, kind, mk, t=0.0) -> Pool:
    """Draw each of the scene's zones' buffer particles for a start at scene time t [s], remove
    the fluid in a zone or within 0.7 dp of a buffer particle, refuse walls within 0.5 dp of one,
    and append every zone's slots (open_boundaries.capacity each, or sized from the buffers)."""
    zones, capacity = scene.zones, scene.open_boundaries.capacity
    dp, dim = scene.dp, scene.dim
    bufs = [buffer_points(z, dp, dim, t) for z in zones]
    allb = np.concatenate(bufs) if bufs else np.zeros((0, 3))
    fluid = kind == FLUID
    drop = np.zeros(len(pos), bool)
    for z in zones:
        drop |= fluid & (z.s(pos) < 0.0) & (z.s(pos) >= -z.depth - 0.5 * dp) & z.lateral(pos, dim, 0.5 * dp)
    dist, near = nearest_to(pos, allb, dp, index=True)
    drop |= fluid & (dist < CLEAR_FLUID * dp)
    wall = ~fluid & (dist < CLEAR_WALL * dp)
    if wall.any():
        k = int(np.flatnonzero(wall)[0])
        z = zones[int(np.searchsorted(np.cumsum([len(b) for b in bufs]), near[k], side="right"))]
        where = pos[k, :dim].tolist()
        raise SceneError(scene.source, f"{z.key}.box", f"buffer particles lie within {CLEAR_WALL} dp of a wall particle at {where}")
    for z in zones:
        _check_walls_through(z, scene, pos[~fluid])
    keep = ~drop
    nfluid = int((keep & fluid).sum())
    P = [pos[keep]]
    V = [vel[keep]]
    K, M, Z, S, slots = [kind[keep]], [mk[keep]], [np.full(keep.sum(), -1, np.int32)], [np.zeros(keep.sum(), np.int32)], []
    start = int(keep.sum())
    # where an imposed velocity flows out somewhere, the flow may come in through the zones
    # whose velocity is extrapolated
    ranges = [z.u_range() for z in zones]
    outward = any(r is not None and r[0] < 0.0 for r in ranges)
    for z, b, r in zip(zones, bufs, ranges):
        inflow = r[1] > 0.0 if r is not None else outward  # an outlet spawns only when its buffer crosses back in
        # an inlet's particles replace the initial fluid: room for all of it, a quarter more (the
        # domain may fill up), and its buffer twice over
        cap = capacity if capacity is not None else 2 * len(b) + (int(SLOT_MARGIN * nfluid) if inflow else 0)
        if cap < len(b):
            what = f"{cap} slots are fewer than zone {z.name!r}'s {len(b)} buffer particles"
            raise SceneError(scene.source, "open_boundaries.capacity", what)
        park = np.zeros((cap - len(b), 3))  # free slots wait at the middle of the zone's back
        park[:] = 0.5 * (z.lo + z.hi)
        park[:, z.axis] = z.plane - z.sign * z.depth
        P.append(np.concatenate([b, park]))
        V.append(np.zeros((cap, 3)))
        K.append(np.full(cap, FLUID, np.int32))
        M.append(np.full(cap, z.mk, np.int32))
        Z.append(np.concatenate([np.full(len(b), z.index, np.int32), np.full(cap - len(b), -1, np.int32)]))
        S.append(np.concatenate([np.zeros(len(b), np.int32), np.full(cap - len(b), FREE, np.int32)]))
        slots.append((start, start + cap))
        start += cap
    cat = np.concatenate
    return Pool(cat(P), cat(V), cat(K), cat(M), cat(Z), cat(S), slots, int((drop & fluid).sum()), keep)
