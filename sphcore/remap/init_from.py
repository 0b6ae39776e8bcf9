"""Initial conditions from a previous run at a new particle spacing (docs/physics.md §11).

Given a previous state (a snapshot of its state.nc), a target scene and a new dp:
1. the target's boundaries and fluid shapes are drawn at the new dp, moving walls where their
   motion has them at the source's time (a tank that translates as one: the whole remap in its
   frame, moved with it at the end), and the region the walls enclose is flood-filled at the new
   dp from the previous fluid (so fluid that moved away from the initial shapes is found again);
2. the previous free surface eta(x) (2D) or eta(x, y) (3D) is found per column by the kernel-sum
   threshold (0.4 in 2D, 0.5 in 3D) and new fluid particles of the chosen mkfluid above
   eta - dp_new/2 are removed (the surface is redrawn);
3. pressure, velocity and any other named per-particle field of the previous state are
   Shepard-interpolated from the previous fluid with the previous h,
       F_i = sum_j F_j V_j W_ij / sum_j V_j W_ij,
   and density follows from the pressure through the new run's EOS, with the source's hswl and
   so, for a `coefsound` scene, the source's c0.
   The pressure is interpolated as its non-hydrostatic part p - rho0 |g| (top - z), top being
   the top of the fluid column (top particle + dp/2) in the previous and in the new particles,
   and the hydrostatic part is added back exactly at the new positions: Shepard's first-order
   error, largest where the pressure gradient is steepest, then leaves still water still.
   Where sum_j V_j W_ij < kc_limit: hydrostatic pressure, zero velocity (counted);
4. the result is a state.nc of one snapshot with provenance, from which `sphcore run --initial`
   restarts.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sphcore.analysis import plots
from sphcore.config.scene import Scene, SceneError
from sphcore.core.codes import FLUID
from sphcore.core.nearest import nearest_to
from sphcore.core.state import State
from sphcore.openbc.pool import add_zones
from sphcore.physics.eos import density
from sphcore.prepare.model import column_top, initial_density, make_model
from sphcore.prepare.particles import FILL_CLEARANCE, Particles, build_particles, check_particles, clear_of_polygons, fill_lattice
from sphcore.remap.source import Source, free_surface, shepard, surface_of_points, translated
from sphcore.run.files import RunFiles, file_attrs
from sphcore.run.monitors import measure
from sphcore.run.stepper import make_stepper
from sphcore.walls.motion import tank_translation, walls_at

KC_LIMIT = 0.2  # Shepard needs some kernel support; below this the hydrostatic fallback is used


def keep_rows(pos, fluid, wall, surface, dp, dim, h_prev, count=None):
    """Which fluid particles (bool (N,)) stay under the previous surface [m] (per particle, its
    column's): each column to its nearest row (the particles at or below the surface, so that
    the column's new surface, its top + dp/2, is within dp/2 of it); then, given the `count` of
    fluid particles to keep (the previous mass over the new particle mass), free columns (no
    wall particle within h_prev of the point h_prev over their top: no lid, no side wall) gain
    the particle over their top, or lose their top one, one per column, those whose rounding
    went furthest the other way first, until the count is met or every free column has moved:
    the surface is a kernel-sum reading, and where it lies between two rows of the new lattice
    along the whole surface, nearest rows alone would lose or gain up to dp/2 everywhere."""
    up = dim - 1
    keep = fluid & (pos[:, up] <= surface)
    if count is None or keep.sum() == count:
        return keep
    keys = lattice_key(np.where(np.arange(3) < up, pos, 0.0), dp)
    idx = np.flatnonzero(keep)
    order = idx[np.lexsort((pos[idx, up], keys[idx]))]  # by column, then height
    tops = order[np.r_[keys[order][1:] != keys[order][:-1], True]]  # each column's top particle
    probe = pos[tops].copy()
    probe[:, up] += h_prev
    free = nearest_to(probe, pos[wall], h_prev) >= h_prev
    tops = tops[free & np.isfinite(surface[tops])]
    short = pos[tops, up] + 0.5 * dp - surface[tops]  # each column's new surface over the previous one
    if keep.sum() > count:  # the columns that rounded up most lose their top particle
        drop = tops[np.argsort(-short)][: keep.sum() - count]
        keep[drop] = False
        return keep
    # the columns that rounded down most gain the fluid particle a row over their top
    over = fluid & ~keep
    above = {k: i for k, i in zip(lattice_key(pos[over] - np.eye(3)[up] * dp, dp), np.flatnonzero(over))}
    need = count - keep.sum()
    for t in tops[np.argsort(short)]:
        if need == 0:
            break
        i = above.get(int(lattice_key(pos[t : t + 1], dp)[0]))
        if i is not None:
            keep[i] = True
            need -= 1
    return keep


def lattice_key(pos, dp):
    """One integer per global lattice point (i + 1/2) dp of the positions (n, 3)."""
    ijk = np.floor(pos / dp).astype(np.int64) + (1 << 20)
    return (ijk[:, 0] << 42) | (ijk[:, 1] << 21) | ijk[:, 2]


def target_particles(scene: Scene, src: Source, parts: Particles, walls_time=None) -> Particles:
    """The target scene drawn at its dp (`parts`, with its moving walls placed where their motion
    has them at walls_time [s] when given, and the scene's own fluid kept clear of them), plus the
    region under the previous free surface flood-filled at the new dp from the previous
    particles, clear of the walls and out of the boundary polygons (the surface bounds the fill,
    so it cannot spill over a wall); the new points take the previous fluid's most common mk."""
    dim, dp = scene.dim, scene.dp
    if walls_time is not None:
        pos = walls_at(scene.motion, parts.pos, parts.kind, parts.mk, walls_time)
        wall = parts.kind != FLUID
        clear = wall.copy()
        clear[~wall] = nearest_to(pos[~wall], pos[wall], 2 * dp) >= FILL_CLEARANCE * dp
        parts = Particles(pos[clear], parts.vel[clear], parts.kind[clear], parts.mk[clear], parts.shape[clear])
    up = dim - 1
    bound = parts.kind != FLUID
    lo = list(scene.domain_min)
    hi = list(scene.domain_max)

    clear = clear_of_polygons(scene.geometry)

    def allowed(pts):  # the candidate rows under the surface (keep_rows), on the fluid side of every opening, out of the walls
        ok = pts[:, up] <= surface_of_points(src, pts, dp, lo[up], hi[up]) + dp
        for z in scene.zones:
            ok &= ~((z.s(pts) < 0.0) & z.lateral(pts, dim, 0.5 * dp))
        return ok if clear is None else ok & clear(pts)

    fill, _ = fill_lattice(lo, hi, dp, dim, parts.pos[bound], src.pos, allowed=allowed)
    # drop fill points that the scene's own fluid shapes already hold (same global lattice)
    fill = fill[~np.isin(lattice_key(fill, dp), lattice_key(parts.pos[~bound], dp))]
    if len(fill) == 0:
        return parts
    mk = np.bincount(src.mk).argmax()
    n = len(fill)
    return Particles(
        np.concatenate([parts.pos, fill]),
        np.concatenate([parts.vel, np.zeros((n, 3))]),
        np.concatenate([parts.kind, np.full(n, FLUID, np.int32)]),
        np.concatenate([parts.mk, np.full(n, mk, np.int32)]),
        np.concatenate([parts.shape, np.full(n, -1, np.int32)]),
    )


@dataclass
class InitialState:
    """The new particles with their fields, the model they were made for and the counts."""

    parts: Particles
    rho: np.ndarray
    hswl: float
    report: dict
    source: Source  # the previous run it was made from (for the picture)
    fields: dict = None  # the source's named fields on the new particles: name -> (values, units)


def remap(src: Source, scene: Scene, mkfluid=None, kc_limit=KC_LIMIT) -> InitialState:
    """Initial state of `scene` at its dp from the previous run `src` (module docstring)."""
    if scene.dim != src.dim:
        raise SceneError(scene.source, "dim", f"the scene is {scene.dim}D but {src.path} is {src.dim}D")
    source, parts = src, build_particles(scene)
    # moving walls stand where their motion has them at the source's time before anything is
    # filled against them: a translating tank by drawing it all in the tank's frame (the source
    # moved back by the tank's displacement b, the new particles moved by b at the end), so the
    # fluid lattice sits against the walls as in a fresh run; other motions by moving those walls
    frame = tank_translation(scene.motion, parts.kind, parts.mk, src.time) if scene.motion else None
    if frame is not None:
        src = translated(src, -frame)
    parts = target_particles(scene, src, parts, src.time if scene.motion and frame is None else None)
    dim, dp = scene.dim, scene.dp
    up = dim - 1
    fluid = parts.kind == FLUID
    created = int(fluid.sum())
    # 2. redraw the free surface
    eta = surface_of_points(src, parts.pos, dp, scene.domain_min[up], scene.domain_max[up])
    chosen = fluid if mkfluid is None else fluid & np.isin(parts.mk, np.atleast_1d(mkfluid))
    keep_mass = scene.initial.remap_surface == "keep_mass" and mkfluid is None
    count = round(src.fluid_mass / (scene.rho0 * dp**dim)) if keep_mass else None
    above = chosen & ~keep_rows(parts.pos, chosen, parts.kind != FLUID, eta, dp, dim, src.h, count)  # also removes fluid over dry columns
    keep = ~above
    parts = Particles(parts.pos[keep], parts.vel[keep], parts.kind[keep], parts.mk[keep], parts.shape[keep])
    eta, fluid = eta[keep], fluid[keep]
    if frame is not None:
        parts.pos[:] += frame
        src = source
    check_particles(scene, parts)
    # 3. Shepard pressure (its non-hydrostatic part) and velocity with the previous h; the
    # model keeps the source's hswl, so that c0 = coefsound sqrt(g hswl) and B stay the run's
    model = make_model(scene, parts.pos, parts.kind, src.hswl)
    g = float(np.linalg.norm(scene.gravity))
    src_top = column_top(src.pos, np.ones(len(src.pos), bool), src.dp, dim)
    p_dyn = src.p - scene.rho0 * g * (src_top - src.pos[:, up])
    ksum, p, vel = shepard(parts.pos[fluid], src, p_dyn)
    fallback = ~(ksum >= kc_limit)
    p[fallback] = 0.0
    vel[fallback] = 0.0
    new_top = column_top(parts.pos, fluid, dp, dim)[fluid]
    p += scene.rho0 * g * (new_top - parts.pos[fluid, up])
    parts.vel[fluid] = vel
    fields = {}
    for name, (values, units) in src.fields.items():  # Shepard as for p and v; NaN on walls and fallbacks
        cols = values.reshape(len(values), -1)
        out = np.full((len(parts), cols.shape[1]), np.nan)
        for c in range(cols.shape[1]):
            f = shepard(parts.pos[fluid], src, np.ascontiguousarray(cols[:, c]))[1]
            f[fallback] = np.nan
            out[fluid, c] = f
        fields[name] = (out.reshape((len(parts),) + values.shape[1:]), units)
    rho = initial_density(model, parts.pos, parts.kind, scene.initial.density)  # walls as a fresh run
    rho[fluid] = density(model.eos, p)
    mass_new = model.mass * fluid.sum()
    volume_new = float(np.sum(model.mass / rho[fluid]))
    report = {
        "source_file": str(Path(src.path).resolve()),
        "source_time": src.time,
        "dp_prev": src.dp,
        "dp_new": dp,
        "dp_ratio": dp / src.dp,
        "fluid_created": created,
        "removed_above_surface": int(above.sum()),
        "fluid": int(fluid.sum()),
        "boundary": int((~fluid).sum()),
        "hydrostatic_fallback": int(fallback.sum()),
        "volume_prev": src.volume,
        "volume_new": volume_new,
        "mass_prev": src.fluid_mass,
        "mass_new": float(mass_new),
    }
    return InitialState(parts, rho, model.hswl, report, src, fields)


def write_initial_state(ic: InitialState, scene: Scene, out_path, picture=True, clock=None):
    """Write the initial state as `out_path` (a state.nc of one snapshot, with monitors.nc and
    VTK beside it) and, with `picture`, a PNG comparing the previous and the new free surface.
    The state carries the source's time; moving walls stand where their motion has them then.
    clock: a core.jit.CompileClock started before the remap; its seconds up to the file's
    writing, less numba's compiling, become the file's ic_work_s (and ic_compile_s)."""
    out_path = Path(out_path)
    parts, rho, extra = ic.parts, ic.rho, ic.fields or {}
    pos, vel, kind, mk, pool = parts.pos, parts.vel, parts.kind, parts.mk, None
    if scene.zones:  # redrawn at the new dp, up to their levels at the source's time; their values come with the first step
        pool = add_zones(scene, pos, vel, kind, mk, ic.report["source_time"])
        pos, vel, kind, mk = pool.pos, pool.vel, pool.kind, pool.mk
        rho = np.concatenate([rho[pool.kept], np.full(len(pos) - pool.kept.sum(), scene.rho0)])
        pad = lambda v: np.concatenate([v[pool.kept], np.full((len(pos) - pool.kept.sum(),) + v.shape[1:], np.nan)])  # noqa: E731
        extra = {name: (pad(v), units) for name, (v, units) in extra.items()}
        ic.report["removed_at_open_boundaries"] = pool.cleared
    state = State.from_particles(pos, vel, rho, scene.rho0 * scene.dp**scene.dim, kind, mk)
    if pool is not None:
        state.status, state.aux["zone"], state.aux["serial"] = pool.status, pool.zone, state.idp.copy()
    prov = {k: v for k, v in ic.report.items() if k in ("source_file", "source_time", "dp_ratio", "dp_prev")}
    counts = {f"ic_{k}": v for k, v in ic.report.items() if k not in prov}
    t = ic.report["source_time"]  # moving walls were drawn where their motion has them then (remap)
    stepper = make_stepper(scene, state, ic.hswl, t=t, walls_time=t if scene.motion else None, check_dir=out_path.parent / "normals")
    stepper.sync()
    model = stepper.model
    fields = {
        name: (
            ("particle",) + (("component",) if v.ndim == 2 else ()),
            v,
            {"units": units or None, "long_name": f"{name}, interpolated from the source"},
        )
        for name, (v, units) in extra.items()
    }
    files = RunFiles(out_path.parent, model, state, file_attrs(model, state, prov), state_name=out_path.name, extra_static=fields)
    mon = measure(state, stepper.cells, model, stepper.dt, stepper.step)
    if stepper.open is not None:
        mon.update(stepper.open.monitors(state, stepper.t))
    files.write(stepper.t, state, mon)
    if clock is not None:
        wall, compiling = clock.seconds()
        counts |= {"ic_work_s": wall - compiling, "ic_compile_s": compiling}
    files.close(True, counts)
    if picture:
        surface_picture(ic, scene, out_path.with_suffix(".png"))


def surface_picture(ic: InitialState, scene: Scene, path):
    """PNG: previous fluid, new particles, and the two free surfaces (2D; 3D: a mid-y slice)."""
    src, dim, up = ic.source, scene.dim, scene.dim - 1
    ymid = float(np.median(src.pos[:, 1]))  # 3D: the slice through the middle of the fluid in y
    x = np.linspace(scene.domain_min[0], scene.domain_max[0], 400)
    cols = np.zeros((len(x), dim - 1))
    cols[:, 0] = x
    if dim == 3:
        cols[:, 1] = ymid
    eta = free_surface(src, cols, scene.domain_min[up], scene.domain_max[up])
    plots.initial_surfaces(ic, scene, ymid, x, eta, path)
