"""The checks of a scene that its JSON-schema cannot express (vector lengths against `dim`, boxes
with min < max, a dp that fits the domain, conditions and motions that name existing mk, ...),
run on the default-filled mapping before anything is built; each error names the key."""

import math
from pathlib import Path

from sphcore.config.errors import SceneError
from sphcore.config.resolution import smoothing_length
from sphcore.config.zones import monitor_names

AXES = "xyz"


def gauge_names(gauge: dict, dim: int) -> list[str]:
    """The monitors.nc variables of one gauge: NAME, or NAME_x, NAME_y(, NAME_z) for a velocity
    or force, and for a force with a reference_pressure also NAME_relative_x, ..."""
    name, axes = gauge["name"], AXES[:dim]
    if gauge["type"] == "velocity":
        return [f"{name}_{a}" for a in axes]
    if gauge["type"] == "force":
        relative = [f"{name}_relative_{a}" for a in axes] if gauge.get("reference_pressure") is not None else []
        return [f"{name}_{a}" for a in axes] + relative
    return [name]


def gauge_units(kind: str, dim: int) -> str:
    """The units of a gauge of type `kind` (the scene schema's gauges[].type) in dim dimensions."""
    return {"velocity": "m/s", "force": "N/m" if dim == 2 else "N", "pressure": "Pa", "elevation": "m", "front": "m"}[kind]


def check(d: dict, src):
    """Checks the schema cannot express; all before anything is built."""
    dim = d["dim"]

    def vec(v, key, n=dim):
        if v is not None and len(v) != n:
            raise SceneError(src, key, f"expected {n} numbers (dim = {dim}), got {len(v)}: {v}")

    dom = d["domain"]
    vec(dom["min"], "domain.min")
    vec(dom["max"], "domain.max")
    ext = [b - a for a, b in zip(dom["min"], dom["max"])]
    if min(ext) <= 0:
        raise SceneError(src, "domain", f"max must exceed min on every axis (min {dom['min']}, max {dom['max']})")
    for ax in dom["periodic"]:
        if AXES.index(ax) >= dim:
            raise SceneError(src, "domain.periodic", f"axis {ax!r} does not exist in {dim}D")
    dp = d["dp"]
    h = smoothing_length(d["sph"]["coefh"], dim, dp)
    if dp > min(ext) / 4:
        raise SceneError(
            src, "dp", f"dp = {dp:g} m is too large for a domain of extent {min(ext):g} m (at least 4 particles across are needed)"
        )
    if min(ext) / dp > 1e5:
        raise SceneError(src, "dp", f"dp = {dp:g} m would put over 1e5 particles along an axis")
    fl = d["fluid"]
    if "gravity" in fl:
        vec(fl["gravity"], "fluid.gravity")
    g = fl.get("gravity", [0.0] * (dim - 1) + [-9.81])
    if fl["c0"] is None and math.hypot(*g) == 0.0:
        raise SceneError(src, "fluid.c0", "without gravity the speed of sound cannot come from coefsound sqrt(g hswl): give fluid.c0")
    if d["sph"]["tensile_correction"] and d["sph"]["kernel"] != "cubic":
        raise SceneError(src, "sph.tensile_correction", "the tensile correction is for the cubic kernel only")
    if "body_force" in d["physics"]:
        vec(d["physics"]["body_force"], "physics.body_force")
    for i, s in enumerate(d["geometry"]):
        key = f"geometry[{i}]"
        for k in ("min", "max", "center", "seed", "velocity"):
            if k in s:
                vec(s[k], f"{key}.{k}")
        if "min" in s and any(b <= a for a, b in zip(s["min"], s["max"])):
            raise SceneError(src, key, f"max must exceed min on every axis (min {s['min']}, max {s['max']})")
        t = s["type"]
        if t == "box" and s["role"] == "fluid" and s.get("hollow"):
            raise SceneError(src, f"{key}.hollow", "only boundary boxes can be hollow")
        if t == "box" and "faces" in s:
            if not s.get("hollow"):
                raise SceneError(src, f"{key}.faces", "faces are for hollow boxes (set hollow: true)")
            for f in s["faces"]:
                if AXES.index(f[0]) >= dim:
                    raise SceneError(src, f"{key}.faces", f"face {f!r} does not exist in {dim}D")
                if f[0] in dom["periodic"]:
                    raise SceneError(src, f"{key}.faces", f"a wall on face {f!r} crosses the periodic axis {f[0]!r}")
        if t == "box" and s.get("hollow") and "faces" not in s:
            s["faces"] = [a + e for a in AXES[:dim] for e in ("min", "max")]
            for f in s["faces"]:
                if f[0] in dom["periodic"]:
                    raise SceneError(
                        src,
                        f"{key}.faces",
                        f"a hollow box walls every face, so it crosses the periodic axis {f[0]!r}: list the faces to wall",
                    )
        if t == "fillbox" and not all(a <= x <= b for a, x, b in zip(s["min"], s["seed"], s["max"])):
            raise SceneError(src, f"{key}.seed", f"the seed {s['seed']} is outside the fillbox")
        if t == "circle" and dim != 2:
            raise SceneError(src, f"{key}.type", "circle is 2D; use cylinder in 3D")
        if t == "cylinder":
            if dim != 3:
                raise SceneError(src, f"{key}.type", "cylinder is 3D; use circle in 2D")
            if "length" not in s:
                raise SceneError(src, f"{key}.length", "a cylinder needs its length")
        if t == "mesh":
            if dim != 3:
                raise SceneError(src, f"{key}.type", "mesh shapes are 3D; use polygon in 2D")
            path = Path(s["file"]) if Path(s["file"]).is_absolute() else Path(str(src)).parent / s["file"]
            if not path.is_file():
                raise SceneError(src, f"{key}.file", f"no such mesh file {path}")
            from sphcore.geometry.mesh import load_surface

            try:
                load_surface(path)
            except Exception as e:  # unreadable or open surfaces: say which and why
                raise SceneError(src, f"{key}.file", str(e)) from None
        if t == "polygon":
            if dim != 2:
                raise SceneError(src, f"{key}.type", "polygons are 2D")
            for j, v in enumerate(s["vertices"]):
                vec(v, f"{key}.vertices[{j}]")
        if s.get("role") == "fluid" and s.get("layers") is not None:
            raise SceneError(src, f"{key}.layers", "layers are for boundary shapes")
        if s.get("layers") is None and s.get("role") == "boundary":
            s["layers"] = int(math.ceil(2 * h / dp - 1e-9))
        if s.get("conformal") and s.get("role") != "boundary":
            raise SceneError(src, f"{key}.conformal", "conformal is for boundary polygons (a fluid polygon fills the lattice)")
        if s.get("inside") and s.get("role") != "boundary":
            raise SceneError(src, f"{key}.inside", "inside is for boundary circles, cylinders and meshes")
    names = set()
    for i, gsp in enumerate(d["gauges"]):
        key = f"gauges[{i}]"
        if gsp["name"] in names:
            raise SceneError(src, f"{key}.name", f"gauge name {gsp['name']!r} is used twice")
        names.add(gsp["name"])
        if gsp["type"] in ("pressure", "velocity", "elevation") and "point" not in gsp:
            raise SceneError(src, f"{key}.point", f"a {gsp['type']} gauge needs its point")
        if gsp["type"] == "elevation":
            vec(gsp["point"], f"{key}.point", dim - 1)
        elif "point" in gsp:
            vec(gsp["point"], f"{key}.point")
        if gsp["type"] == "force":
            bound_mk = {s["mk"] for s in d["geometry"] if s.get("role") == "boundary"}
            if "mk" not in gsp:
                raise SceneError(src, f"{key}.mk", "a force gauge needs the mk of its body")
            for j, m in enumerate(gsp["mk"]):
                if m not in bound_mk:
                    raise SceneError(src, f"{key}.mk[{j}]", f"no boundary shape has mk {m} (boundary mk: {sorted(bound_mk) or 'none'})")
        elif "mk" in gsp:
            raise SceneError(src, f"{key}.mk", "mk is for force gauges")
        if gsp["type"] != "force" and gsp.get("reference_pressure") is not None:
            raise SceneError(src, f"{key}.reference_pressure", "reference_pressure is for force gauges")
        if AXES.index(gsp["axis"]) >= dim:
            raise SceneError(src, f"{key}.axis", f"axis {gsp['axis']!r} does not exist in {dim}D")
    if "steady" in d:
        known = {"kinetic_energy", "max_speed", "mean_density", "fluid_count"}
        for gsp in d["gauges"]:
            known |= set(gauge_names(gsp, dim))
        if d.get("open_boundaries"):
            known |= set(monitor_names([(z["name"], z["surface"]["mode"]) for z in d["open_boundaries"]["zones"]], dim))
        for j, q in enumerate(d["steady"]["quantities"]):
            if q not in known:
                raise SceneError(
                    src, f"steady.quantities[{j}]", f"{q!r} is not a monitor of this scene; choose from {', '.join(sorted(known))}"
                )
    _check_boundary(d, src)
    _check_shifting(d["physics"]["shifting"], dim, src, bool(d.get("open_boundaries")))
    flow = d["initial"]["flow"]
    if flow is not None and dim != 2:
        raise SceneError(src, "initial.flow.type", f"the {flow['type']} flow is 2D (dim = {dim})")
    t = d["time"]
    if t["output_interval"] is not None and t["output_interval"] > t["tmax"]:
        raise SceneError(src, "time.output_interval", f"{t['output_interval']} exceeds tmax = {t['tmax']}")
    ex = d["exclusion"]
    rho0 = fl["rho0"]
    lo = ex["rho_min"] if ex["rho_min"] is not None else 0.7 * rho0
    hi = ex["rho_max"] if ex["rho_max"] is not None else 1.3 * rho0
    if not lo < rho0 < hi:
        raise SceneError(src, "exclusion", f"need rho_min < rho0 < rho_max, got {lo} < {rho0} < {hi}")


def _check_boundary(d: dict, src):
    """Check the boundary conditions and motions against the geometry."""
    dim = d["dim"]

    def vec(v, key):
        if len(v) != dim:
            raise SceneError(src, key, f"expected {dim} numbers (dim = {dim}), got {len(v)}: {v}")

    bound_mk = {s["mk"] for s in d["geometry"] if s.get("role") == "boundary"}
    named = {}
    for name, c in d["boundary"].items():  # each condition's defaults are filled by the schema
        key = f"boundary.{name}"
        if name == "default":
            if "mk" in c:
                raise SceneError(src, f"{key}.mk", "the default condition is for every mk not named: give it no mk")
        else:
            for j, m in enumerate(c["mk"]):
                if m not in bound_mk:
                    raise SceneError(src, f"{key}.mk[{j}]", f"no boundary shape has mk {m} (boundary mk: {sorted(bound_mk) or 'none'})")
                if m in named:
                    raise SceneError(src, f"{key}.mk[{j}]", f"mk {m} already has a condition in boundary.{named[m]}")
                named[m] = name
        if c["method"] == "dbc" and (c["slip"] != 1 or c["no_penetration"]):
            raise SceneError(src, key, "slip and no_penetration are mdbc settings; this condition is dbc")
        if c["no_penetration"] and c["slip"] == 1:
            raise SceneError(src, f"{key}.no_penetration", "no-penetration needs slip 2, 3 or 11")
    moving = {}
    for i, mo in enumerate(d["motion"]):
        key = f"motion[{i}]"
        for j, m in enumerate(mo["mk"]):
            if m not in bound_mk:
                raise SceneError(src, f"{key}.mk[{j}]", f"no boundary shape has mk {m}")
            if m in moving:
                raise SceneError(src, f"{key}.mk[{j}]", f"mk {m} already moves by motion[{moving[m]}]")
            moving[m] = i
        for k in ("velocity", "amplitude", "center") if mo["type"] != "rotation" else ("center",):
            if k in mo:
                vec(mo[k], f"{key}.{k}")
        if mo["type"] == "rotation" and dim == 3 and "axis" not in mo:
            raise SceneError(src, f"{key}.axis", "a 3D rotation needs its axis")
        if mo["type"] == "rotation" and dim == 2 and "axis" in mo:
            raise SceneError(src, f"{key}.axis", "2D rotations are about z: give no axis")
        if mo["type"] == "table":
            if len(mo["time"]) != len(mo["displacement"]):
                raise SceneError(src, f"{key}.displacement", f"{len(mo['displacement'])} displacements for {len(mo['time'])} times")
            if any(b <= a for a, b in zip(mo["time"], mo["time"][1:])):
                raise SceneError(src, f"{key}.time", "times must increase")
            for j, v in enumerate(mo["displacement"]):
                vec(v, f"{key}.displacement[{j}]")


def _check_shifting(sh: dict, dim: int, src, open_boundaries: bool):
    """Options of `physics.shifting` that belong to one model only, a threshold below dim, and a
    held volume only where the fluid volume cannot change (no open boundaries)."""
    for key in ("ale", "hold_volume"):
        if sh[key] and sh["model"] == "none":
            raise SceneError(src, f"physics.shifting.{key}", f"{key}: true needs a shifting model (model is 'none')")
    if sh["hold_volume"] and open_boundaries:
        raise SceneError(
            src,
            "physics.shifting.hold_volume",
            "the fluid volume changes through the open boundaries: hold it only in closed or periodic domains",
        )
    if sh["ale"] and sh["correction"] != "none":
        raise SceneError(
            src,
            "physics.shifting.correction",
            f"{sh['correction']} with ale: true would count the shift twice (the ALE terms carry its convection and volume)",
        )
    tfs = sh["free_surface_threshold"]
    if tfs is not None and tfs >= dim:
        raise SceneError(
            src,
            "physics.shifting.free_surface_threshold",
            f"{tfs} is not below {dim}, the divergence of the position inside the fluid in {dim}D",
        )
