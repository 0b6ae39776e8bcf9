"""Load and validate a scene (YAML) into plain data; every error names the file and the key.

Validation happens in two passes before any particle is made: the JSON-schema
(`sphcore/schemas/scene.schema.yaml`, package data), then the checks a schema cannot express
(vector lengths against `dim`, boxes with min < max, a dp that fits the domain, ...).
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import jsonschema
import yaml

AXES = "xyz"


class SceneError(ValueError):
    """A scene that cannot run; the message names the file, the key path and what is wrong."""

    def __init__(self, source, key: str, what: str):
        self.source, self.key, self.what = str(source), key, what
        super().__init__(f"{source}: {key}: {what}" if key else f"{source}: {what}")


def _schema():
    text = resources.files("sphcore").joinpath("schemas/scene.schema.yaml").read_text()
    return yaml.safe_load(text)


SCHEMA = _schema()


def key_path(parts) -> str:
    """'geometry[1].min' from ('geometry', 1, 'min')."""
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _resolve(node, root):
    while isinstance(node, dict) and "$ref" in node and len(node) <= 2:
        ref = node["$ref"]
        target = root
        for part in ref.lstrip("#/").split("/"):
            target = target[part]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def fill_defaults(instance, schema, root=None):
    """Insert the schema's `default` values into a (valid) instance, recursively, in place."""
    root = schema if root is None else root
    schema = _resolve(schema, root)
    if isinstance(instance, dict):
        props = dict(schema.get("properties", {}))
        for sub in schema.get("allOf", []):
            cond = sub.get("if")
            if cond is None or jsonschema.Draft202012Validator(cond).is_valid(instance):
                for k, v in sub.get("then", {}).get("properties", {}).items():
                    if isinstance(v, dict):
                        props[k] = v
        for k, sub in props.items():
            sub = _resolve(sub, root)
            if not isinstance(sub, dict):
                continue
            if k not in instance and "default" in sub:
                instance[k] = copy.deepcopy(sub["default"])
            if k in instance:
                fill_defaults(instance[k], sub, root)
    elif isinstance(instance, list) and isinstance(schema.get("items"), dict):
        for item in instance:
            fill_defaults(item, schema["items"], root)
    return instance


def apply_override(data: dict, assignment: str, source="--set"):
    """Apply 'a.b[0].c=value' (value parsed as YAML) to a raw scene dict, in place."""
    if "=" not in assignment:
        raise SceneError(source, assignment, "expected KEY=VALUE, e.g. time.tmax=2")
    key, text = assignment.split("=", 1)
    value = yaml.safe_load(text)
    parts = []
    for token in key.strip().split("."):
        name, *idx = token.replace("]", "").split("[")
        if name:
            parts.append(name)
        parts.extend(int(i) for i in idx)
    if not parts:
        raise SceneError(source, assignment, "empty key")
    node = data
    for p in parts[:-1]:
        try:
            node = node[p] if isinstance(p, int) else node.setdefault(p, {})
        except (IndexError, KeyError, TypeError, AttributeError):
            raise SceneError(source, key, f"no such key in the scene ({key_path(parts)})") from None
    try:
        node[parts[-1]] = value
    except (IndexError, TypeError):
        raise SceneError(source, key, f"no such key in the scene ({key_path(parts)})") from None


@dataclass
class Scene:
    """A validated scene with defaults filled in; vectors are padded to 3 components."""

    source: str
    name: str
    dim: int
    dp: float
    domain_min: tuple
    domain_max: tuple
    periodic: tuple  # 3 bools
    rho0: float
    gamma: float
    coefsound: float
    c0_given: float | None
    hswl_given: float | None
    gravity: tuple
    kernel: str
    coefh: float
    tensile: bool
    viscosity: dict
    density_diffusion: dict
    body_force: tuple
    geometry: list
    boundary: dict
    motion: list
    initial: dict
    time: dict
    exclusion: dict
    gauges: list
    checkpoint: dict
    output: dict
    raw: dict = field(repr=False)
    steady: dict | None = None

    @property
    def h(self) -> float:
        """Smoothing length [m]: coefh sqrt(dim) dp."""
        return self.coefh * math.sqrt(self.dim) * self.dp

    @property
    def output_interval(self) -> float:
        return self.time["output_interval"] or self.time["tmax"] / 50.0

    def yaml(self) -> str:
        """The resolved scene (defaults filled, overrides applied) as YAML text."""
        return yaml.safe_dump(self.raw, sort_keys=False)


def pad3(v, fill=0.0):
    return tuple(float(x) for x in v) + (fill,) * (3 - len(v))


def load_scene(path, overrides=(), dp=None) -> Scene:
    """Read, override, validate and resolve a scene file; raises SceneError on any problem."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(path, "", "no such scene file")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise SceneError(path, "", f"not valid YAML: {e}") from None
    if not isinstance(data, dict):
        raise SceneError(path, "", "a scene is a mapping of keys (dim, dp, domain, ...)")
    for a in overrides:
        apply_override(data, a, source=f"{path} (--set {a})")
    if dp is not None:
        data["dp"] = float(dp)
    return scene_from_dict(data, source=path)


def scene_from_dict(data: dict, source="<scene>") -> Scene:
    """Validate and resolve a raw scene mapping (as read from YAML)."""
    data = copy.deepcopy(data)
    validator = jsonschema.Draft202012Validator(SCHEMA)
    errors = sorted(validator.iter_errors(data), key=lambda e: (len(e.absolute_path), str(e.absolute_path)))
    if errors:
        e = _most_specific(errors[0])
        raise SceneError(source, key_path(e.absolute_path) or "(top level)", _describe(e))
    fill_defaults(data, SCHEMA)
    _check(data, source)
    return _build(data, source)


def _most_specific(error):
    best = error
    for sub in error.context or ():
        cand = _most_specific(sub)
        if len(cand.absolute_path) > len(best.absolute_path):
            best = cand
    return best


def _describe(e) -> str:
    if e.validator == "additionalProperties":
        extra = sorted(set(e.instance) - set(e.schema.get("properties", {})))
        allowed = ", ".join(sorted(e.schema.get("properties", {})))
        return f"unknown key(s) {', '.join(map(repr, extra))}; allowed here: {allowed}"
    if e.validator == "enum":
        return f"{e.instance!r} is not one of {e.validator_value}"
    if e.validator == "required":
        return e.message.replace("is a required property", "is required here")
    if e.validator == "type":
        return f"expected {e.validator_value}, got {e.instance!r}"
    return e.message


def _check(d: dict, src):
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
    h = d["sph"]["coefh"] * math.sqrt(dim) * dp
    if dp > min(ext) / 4:
        raise SceneError(src, "dp", f"dp = {dp:g} m is too large for a domain of extent {min(ext):g} m "
                         "(at least 4 particles across are needed)")
    if min(ext) / dp > 1e5:
        raise SceneError(src, "dp", f"dp = {dp:g} m would put over 1e5 particles along an axis")
    fl = d["fluid"]
    if "gravity" in fl:
        vec(fl["gravity"], "fluid.gravity")
    g = fl.get("gravity", [0.0] * (dim - 1) + [-9.81])
    if fl["c0"] is None and math.hypot(*g) == 0.0:
        raise SceneError(src, "fluid.c0", "without gravity the speed of sound cannot come from "
                         "coefsound sqrt(g hswl): give fluid.c0")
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
                    raise SceneError(src, f"{key}.faces", f"a hollow box walls every face, so it crosses the "
                                     f"periodic axis {f[0]!r}: list the faces to wall")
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
            from .geometry.mesh import load_surface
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
        if AXES.index(gsp["axis"]) >= dim:
            raise SceneError(src, f"{key}.axis", f"axis {gsp['axis']!r} does not exist in {dim}D")
    if "steady" in d:
        known = {"kinetic_energy", "max_speed", "mean_density", "fluid_count"}
        for gsp in d["gauges"]:
            known |= ({f"{gsp['name']}_{a}" for a in AXES[:dim]} if gsp["type"] == "velocity" else {gsp["name"]})
        for j, q in enumerate(d["steady"]["quantities"]):
            if q not in known:
                raise SceneError(src, f"steady.quantities[{j}]", f"{q!r} is not a monitor of this scene; "
                                 f"choose from {', '.join(sorted(known))}")
    _check_boundary(d, src)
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
    """Fill each boundary condition's defaults and check the conditions against the geometry."""
    dim = d["dim"]

    def vec(v, key):
        if len(v) != dim:
            raise SceneError(src, key, f"expected {dim} numbers (dim = {dim}), got {len(v)}: {v}")

    bound_mk = {s.get("mk", 0) for s in d["geometry"] if s.get("role") == "boundary"}
    cond_defaults = {k: v["default"] for k, v in SCHEMA["$defs"]["condition"]["properties"].items() if "default" in v}
    named = {}
    for name, c in d["boundary"].items():
        key = f"boundary.{name}"
        for k, v in cond_defaults.items():
            c.setdefault(k, copy.deepcopy(v))
        if name == "default":
            if "mk" in c:
                raise SceneError(src, f"{key}.mk", "the default condition is for every mk not named: give it no mk")
        else:
            for j, m in enumerate(c["mk"]):
                if m not in bound_mk:
                    raise SceneError(src, f"{key}.mk[{j}]", f"no boundary shape has mk {m} (boundary mk: "
                                     f"{sorted(bound_mk) or 'none'})")
                if m in named:
                    raise SceneError(src, f"{key}.mk[{j}]", f"mk {m} already has a condition in boundary.{named[m]}")
                named[m] = name
        if c["method"] == "dbc" and (c["slip"] != 1 or c["no_penetration"]):
            raise SceneError(src, key, "slip and no_penetration are mdbc settings; this condition is dbc")
        if c["no_penetration"] and c["slip"] == 1:
            raise SceneError(src, f"{key}.no_penetration", "no-penetration needs slip 2, 3 or 11")
    d["boundary"].setdefault("default", dict(cond_defaults))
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
                raise SceneError(src, f"{key}.displacement", f"{len(mo['displacement'])} displacements for "
                                 f"{len(mo['time'])} times")
            if any(b <= a for a, b in zip(mo["time"], mo["time"][1:])):
                raise SceneError(src, f"{key}.time", "times must increase")
            for j, v in enumerate(mo["displacement"]):
                vec(v, f"{key}.displacement[{j}]")


def _build(d: dict, src) -> Scene:
    dim = d["dim"]
    fl = d["fluid"]
    g = fl.get("gravity", [0.0] * (dim - 1) + [-9.81])
    dom = d["domain"]
    return Scene(
        source=str(src),
        name=d.get("name") or Path(str(src)).stem,
        dim=dim,
        dp=float(d["dp"]),
        domain_min=pad3(dom["min"]),
        domain_max=pad3(dom["max"]),
        periodic=tuple(a in dom["periodic"] for a in AXES),
        rho0=float(fl["rho0"]),
        gamma=float(fl["gamma"]),
        coefsound=float(fl["coefsound"]),
        c0_given=fl["c0"],
        hswl_given=fl["hswl"],
        gravity=pad3(g),
        kernel=d["sph"]["kernel"],
        coefh=float(d["sph"]["coefh"]),
        tensile=bool(d["sph"]["tensile_correction"]),
        viscosity=d["physics"]["viscosity"],
        density_diffusion=d["physics"]["density_diffusion"],
        body_force=pad3(d["physics"].get("body_force", [0.0] * dim)),
        geometry=d["geometry"],
        boundary=d["boundary"],
        motion=d["motion"],
        initial=d["initial"],
        time=d["time"],
        exclusion={"rho_min": d["exclusion"]["rho_min"] or 0.7 * fl["rho0"],
                   "rho_max": d["exclusion"]["rho_max"] or 1.3 * fl["rho0"]},
        gauges=d["gauges"],
        checkpoint=d["checkpoint"],
        output=d["output"],
        raw=d,
        steady=d.get("steady"),
    )
