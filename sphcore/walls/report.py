"""`sphcore normals`: the boundary set-up made visible and checked (docs/physics.md §10).

Writes, for ParaView, NAME_bound.vtk (per boundary particle: mk, condition, normal, normal
distance, ghost position, problem code) and NAME_fluid.vtk, a PNG rendered off-screen with
pyvista (particles coloured by condition, normals as arrows, problem particles in red and
enlarged), and returns a text report with the counts per mk and condition and per problem.
"""

from pathlib import Path

import numpy as np

from sphcore.core.codes import FLUID
from sphcore.core.nearest import nearest_to
from sphcore.io.vtk import write_particles
from sphcore.walls import conditions
from sphcore.walls.normals import NormalCheck, check_normals, compute_normals


def write_normals_files(directory, scene, pos, kind, mk, normal, dist, mode, chk: NormalCheck, picture=True, zone=None):
    """Write NAME_bound.vtk, NAME_fluid.vtk (and NAME_normals.png) into directory, and with open
    boundaries (zone: per particle, -1 for none) NAME_zones.vtk of the buffer particles with
    their zone and its inward normal; returns the paths."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    dim = scene.dim
    zone = np.full(len(pos), -1) if zone is None else zone
    b = kind != FLUID
    problem = chk.flags(len(pos))
    ghost = pos + 2.0 * dist[:, None] * normal
    bound_vtk = d / f"{scene.name}_bound.vtk"
    fluid_vtk = d / f"{scene.name}_fluid.vtk"
    write_particles(
        bound_vtk,
        pos[b, :dim],
        mk=mk[b],
        condition=mode[b],
        normal=normal[b, :dim],
        normal_dist=dist[b],
        normal_vec=(dist[:, None] * normal)[b, :dim],
        ghost=ghost[b, :dim],
        problem=problem[b],
    )
    fl = ~b & (zone < 0)
    write_particles(fluid_vtk, pos[fl, :dim], mk=mk[fl])
    files = [bound_vtk, fluid_vtk]
    if scene.zones and (zone >= 0).any():
        buf = zone >= 0
        inward = np.array([z.normal() for z in scene.zones])[zone[buf]]
        zones_vtk = d / f"{scene.name}_zones.vtk"
        write_particles(zones_vtk, pos[buf, :dim], zone=zone[buf], mk=mk[buf], direction=inward[:, :dim])
        files.append(zones_vtk)
    if picture:
        png = d / f"{scene.name}_normals.png"
        normals_picture(png, scene, pos, kind, mk, normal, dist, mode, problem, zone)
        files.append(png)
    return files


COLOURS = {0: "#636363", 1: "#31a354", 2: "#3182bd", 3: "#e6550d", 11: "#756bb1"}  # per condition (mode)
BUFFER_COLOUR = "#e7298a"  # open-boundary buffers: apart from every condition's colour
ZOOM_DP = 30  # the 2D zoom spans this many dp across


def normals_picture(path, scene, pos, kind, mk, normal, dist, mode, problem, zone=None):
    """Off-screen pyvista picture of the set-up. 2D: seen along z, framed to the particles, and
    below it a zoom ZOOM_DP dp wide where the normals show at their true length (on the first
    problem, else on the mDBC wall nearest the middle). 3D: only the first wall layer (the
    particles whose normal ends within dp on the interface: the ones a user must check, not the
    outer layers that hide everything else), each condition in its colour, the fluid
    translucent so obstacles in it show, the camera on the tank's open side; with several mDBC
    mk, one more view per mk, zoomed on it."""
    import pyvista as pv
    import vtk

    vtk.vtkObject.GlobalWarningDisplayOff()  # no X server: VTK falls back off-screen, and says so
    zone = np.full(len(pos), -1) if zone is None else zone
    fl = (kind == FLUID) & (zone < 0)
    show = kind != FLUID
    if scene.dim == 2:
        return _picture_2d(path, pv, scene, pos, fl, show, normal, dist, mode, problem, zone)
    show &= (dist > 0) & (dist < scene.dp)
    views = [None]
    mdbc_mk = sorted(set(mk[show & (mode > 0)].tolist()))
    if len(mdbc_mk) > 1:
        views += mdbc_mk
    pl = pv.Plotter(off_screen=True, window_size=(1400 * len(views) if len(views) < 3 else 2400, 1000), shape=(1, len(views)))
    for k, focus in enumerate(views):
        pl.subplot(0, k)
        pl.set_background("white")
        sel_view, fl_view = show, fl
        if focus is not None:  # the mk and the fluid around it
            sel_view = show & (mk == focus)
            lo, hi = pos[sel_view].min(0) - 4 * scene.h, pos[sel_view].max(0) + 4 * scene.h
            fl_view = fl & np.all((pos >= lo) & (pos <= hi), axis=1)
        _draw(pl, pv, scene, pos, fl_view, sel_view, normal, dist, mode, problem)
        if focus is None and (zone >= 0).any():
            _draw_zones(pl, pv, scene, pos, zone)
        pl.add_legend(bcolor="white", size=(0.18, 0.18))
        title = (
            f"{scene.name}: boundary conditions and normals (dp = {scene.dp:g} m)"
            if focus is None
            else f"mk {focus}: {conditions.MODE_NAMES[int(mode[mk == focus].max())]}"
        )
        pl.add_text(title, font_size=10, color="black")
        _camera_from_open_side(pl, pos, fl, show)
    pl.screenshot(str(path))
    pl.close()


def _picture_2d(path, pv, scene, pos, fl, show, normal, dist, mode, problem, zone):
    """The 2D picture: the whole set-up framed to its particles, and a zoom where the normals
    can be read."""
    lo, hi = pos[:, :2].min(0), pos[:, :2].max(0)
    ext = np.maximum(hi - lo, scene.dp)
    width = 2400
    top = int(np.clip(width * ext[1] / ext[0], 350, 1400))  # the whole view keeps the set-up's aspect
    pl = pv.Plotter(off_screen=True, window_size=(width, top + 900), shape=(2, 1), row_weights=[top, 900])
    mdbc = show & (mode > 0)
    bad = show & (problem > 0)
    # the zoom: on the first problem, else where the normals are most oblique (a corner, a slope:
    # where a wrong normal would hide), the nearest such place to the middle
    wet = show & (nearest_to(pos, pos[fl], 2.0 * scene.h) < 2.0 * scene.h)  # walls the fluid sees
    candidates = np.flatnonzero(bad if bad.any() else (mdbc & wet if (mdbc & wet).any() else show))
    oblique = np.round(np.abs(normal[candidates, :2]).min(1), 1)
    middle = np.linalg.norm(pos[candidates, :2] - 0.5 * (lo + hi), axis=1)
    centre = pos[candidates[np.lexsort((middle, -oblique))[0]], :2]
    half = 0.5 * ZOOM_DP * scene.dp
    box_lo, box_hi = centre - np.array([half, 0.45 * half]), centre + np.array([half, 0.45 * half])
    near = np.all((pos[:, :2] >= box_lo - 2 * scene.dp) & (pos[:, :2] <= box_hi + 2 * scene.dp), axis=1)
    arrows_visible = ext.max() / scene.dp < 150  # at the whole view's scale a normal (dp/2 long) is a speck beyond that
    for row, (sel, title) in enumerate(
        (
            (np.ones(len(pos), bool), f"{scene.name}: boundary conditions and normals (dp = {scene.dp:g} m)"),
            (near, f"zoom, {ZOOM_DP} dp across at ({centre[0]:.4g}, {centre[1]:.4g}) m: normals at their length, to the interface"),
        )
    ):
        pl.subplot(row, 0)
        pl.set_background("white")
        _draw(pl, pv, scene, pos, fl & sel, show & sel, normal, dist, mode, problem, arrows=row == 1 or arrows_visible)
        if (zone[sel] >= 0).any():
            _draw_zones(pl, pv, scene, pos, np.where(sel, zone, -1))
        if row == 1:  # the zoom has room for it
            pl.add_legend(bcolor="white", size=(0.16, 0.2), loc="upper right")
        else:
            outline = pv.Box(bounds=(box_lo[0], box_hi[0], box_lo[1], box_hi[1], 0.0, 0.0)).extract_feature_edges()
            pl.add_mesh(outline, color="black", line_width=2)
        pl.add_text(title, font_size=10, color="black")
        pl.view_xy()
        if row == 1:
            pl.camera.focal_point = (*centre, 0.0)
            pl.camera.position = (*centre, 10.0 * half)
            pl.camera.parallel_projection = True
            pl.camera.parallel_scale = 0.45 * half
        else:
            pl.camera.tight(padding=0.03, adjust_render_window=False)
    pl.screenshot(str(path))
    pl.close()


def _draw(pl, pv, scene, pos, fl, show, normal, dist, mode, problem, arrows=True):
    """Fluid (translucent in 3D), wall particles by condition, problems in red, normals as arrows."""
    if fl.any():
        pl.add_mesh(
            pv.PolyData(pos[fl]),
            color="#9ecae1",
            point_size=4 if scene.dim == 2 else 3,
            render_points_as_spheres=True,
            opacity=1.0 if scene.dim == 2 else 0.35,
            label="fluid",
        )
    for m, c in COLOURS.items():
        sel = show & (mode == m) & (problem == 0)
        if sel.any():
            pl.add_mesh(
                pv.PolyData(pos[sel]), color=c, point_size=6, render_points_as_spheres=True, lighting=False, label=conditions.MODE_NAMES[m]
            )
    bad = show & (problem > 0)
    if bad.any():
        pl.add_mesh(pv.PolyData(pos[bad]), color="red", point_size=14, render_points_as_spheres=True, label="problem")
    has = show & (dist > 0)
    if arrows and has.any():
        vec = pv.PolyData(pos[has])
        vec["vec"] = normal[has] * dist[has, None]
        glyphs = vec.glyph(orient="vec", scale="vec", factor=1.0, geom=pv.Arrow(shaft_radius=0.04, tip_radius=0.1))
        pl.add_mesh(glyphs, color="black")


def _draw_zones(pl, pv, scene, pos, zone):
    """Buffer particles of open boundaries, and per zone an arrow from the middle of its opening
    along its inward normal, W long."""
    pl.add_mesh(pv.PolyData(pos[zone >= 0]), color=BUFFER_COLOUR, point_size=6, render_points_as_spheres=True, label="open-boundary buffer")
    for z in scene.zones:
        centre = 0.5 * (z.lo + z.hi)
        centre[z.axis] = z.plane
        arrow = pv.Arrow(start=centre, direction=z.normal(), scale=max(z.depth, 4 * scene.dp), shaft_radius=0.03, tip_radius=0.08)
        pl.add_mesh(arrow, color="#a63603")


def zones_report(scene, zone) -> list:
    """One line per open-boundary zone: its plane, direction, layers, buffer particles and modes."""
    lines = []
    for z in scene.zones:
        lines.append(
            f"  zone {z.name} (mk {z.mk}): opening at {'xyz'[z.axis]} = {z.plane:g} m, inward {'+' if z.sign > 0 else '-'}{'xyz'[z.axis]}, "
            f"{z.layers} layers (W = {z.depth:g} m), {int((zone == z.index).sum())} buffer particles; velocity "
            f"{z.velocity['mode']}, density {z.density['mode']}, surface {z.surface['mode']}, entering fluid: {z.entering}"
        )
    return lines


def _camera_from_open_side(pl, pos, fl, walls):
    """Look from the side of the fluid's box that has the fewest walls beyond it (the open top of
    a tank), a little oblique so that depth shows, framing what the subplot draws."""
    lo, hi = pos[fl].min(0), pos[fl].max(0)
    beyond = [((pos[walls, d] < lo[d]).sum(), d, -1.0) for d in range(3)] + [((pos[walls, d] > hi[d]).sum(), d, 1.0) for d in range(3)]
    _, axis, sign = min(beyond, key=lambda b: (b[0], -b[1]))  # ties: z, then y, then x
    view = np.full(3, -0.5)
    view[axis] = sign
    up = np.zeros(3)
    up[1 if axis == 2 else 2] = 1.0
    pl.camera_position = [tuple(view), (0.0, 0.0, 0.0), tuple(up)]
    pl.reset_camera()


def analyse(scene, parts, h):
    """Modes, normals and their check for a scene's particles (sphcore.prepare.particles.Particles)."""
    mode = conditions.boundary_arrays(scene, parts.mk, parts.kind)[0]
    normal, dist = compute_normals(scene, parts.pos, parts.kind, 2.0 * h)
    chk = check_normals(scene, parts.pos, parts.kind, normal, dist, h, None)
    return mode, normal, dist, chk


def report(scene, parts, normal, dist, chk: NormalCheck, needs_mask, zone=None) -> str:
    """Counts per mk and condition, and per problem (fatal only for mDBC particles); with open
    boundaries (zone per particle), a line per zone."""
    lines = [
        f"scene {scene.name}: {int((parts.kind == FLUID).sum())} fluid and {int((parts.kind != FLUID).sum())} "
        f"boundary particles at dp = {scene.dp:g} m"
    ]
    b = parts.kind != FLUID
    for m in np.unique(parts.mk[b]):
        sel = b & (parts.mk == m)
        cond = conditions.condition_name(conditions.condition_of(scene, int(m)))
        lines.append(
            f"  mk {int(m)}: {int(sel.sum())} particles, {cond}, "
            f"{int((dist[sel] > 0).sum())} with a normal (d from {dist[sel][dist[sel] > 0].min(initial=np.inf) / scene.dp:.3g} "
            f"to {dist[sel].max() / scene.dp:.3g} dp)"
        )
    for name, what in NormalCheck.PROBLEMS.items():
        idx = getattr(chk, name)
        fatal = idx[needs_mask[idx]] if len(idx) else idx
        tag = "ERROR" if len(fatal) else ("warning (DBC walls only)" if len(idx) else "ok")
        mks = sorted(set(parts.mk[idx].tolist()))
        lines.append(f"  {what}: {len(idx)}" + (f" (mk {mks})" if len(idx) else "") + f" -- {tag}")
    if zone is not None:
        lines += zones_report(scene, zone)
    return "\n".join(lines)
