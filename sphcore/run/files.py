"""The files of a run (README, 'What a run writes'): state.nc, monitors.nc and the VTK series.

`RunFiles` opens them (or reopens them at the records a checkpoint names), appends one snapshot
and its monitors at a time, and closes them complete (renamed from .part) or not. Used by the
run and, for a one-snapshot initial condition, by `sphcore init-from` directly.
"""

import math
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from sphcore import __version__
from sphcore.config.scene import SceneError
from sphcore.core.codes import KIND_FLAGS, STATUS_FLAGS, holds_particle
from sphcore.core.state import State
from sphcore.io.netcdf import Appender, flags, read_snapshot
from sphcore.io.vtk import Series
from sphcore.run.monitors import monitor_series
from sphcore.walls.conditions import describe

VECTOR = ("time", "particle", "component")
FLOAT_TYPE = {"float64": "f8", "float32": "f4"}  # output.precision of pos, vel, rho and p


def state_series(precision: str, zones: bool) -> dict:
    """{name: (dims, netCDF type, attributes)} of state.nc's snapshots, the floats in
    `precision`; with open boundaries also each particle's zone (-1: none) and the serial of
    the slot's occupant."""
    f = FLOAT_TYPE[precision]
    series = {
        "pos": (VECTOR, f, {"long_name": "particle position", "units": "m"}),
        "vel": (VECTOR, f, {"long_name": "particle velocity", "units": "m/s"}),
        "rho": (("time", "particle"), f, {"long_name": "particle density", "units": "kg/m^3"}),
        "p": (("time", "particle"), f, {"long_name": "particle pressure", "units": "Pa"}),
        "status": (("time", "particle"), "i1", {"long_name": "particle status", **flags(STATUS_FLAGS, np.int8)}),
    }
    if zones:
        series["zone"] = (("time", "particle"), "i1", {"long_name": "open-boundary zone of the particle (-1: none)", "units": "1"})
        series["serial"] = (("time", "particle"), "i8", {"long_name": "serial number of the slot's occupant", "units": "1"})
    return series


def component_coordinate(dim: int) -> tuple:
    """The labelled vector axis of state.nc: component = 0, 1(, 2) meaning x, y(, z)."""
    return ("component",), np.arange(dim, dtype=np.int8), {"long_name": "vector component", **flags(dict(enumerate("xyz"[:dim])), np.int8)}


def file_attrs(model, state, provenance: dict) -> dict:
    """The global attributes of a run's files: the resolved scene, the model's constants and terms,
    the boundary conditions per mk, the version, and provenance_* entries."""
    m = model
    return {
        "title": f"sphcore run of scene {m.scene.name}",
        "Conventions": "CF-1.10",
        "history": f"{datetime.now(UTC).isoformat(timespec='seconds')}: sphcore {__version__}, scene {m.scene.source}",
        "source": f"sphcore {__version__} (weakly-compressible SPH)",
        "scene_name": m.scene.name,
        "scene": m.scene.yaml(),
        "dim": m.dim,
        "dp": m.dp,
        "h": m.h,
        "c0": m.c0,
        "B": m.eos.B,
        "rho0": m.eos.rho0,
        "gamma": m.eos.gamma,
        "hswl": m.hswl,
        "kernel": m.scene.kernel,
        "boundary_modes": describe(m.scene, state.mk, state.kind),
        "integrator": m.scene.time.integrator,
        "sphcore_version": __version__,
        **{f"term_{k}": v for k, v in m.term_names().items()},
        **{f"provenance_{k}": v for k, v in provenance.items()},
    }


class RunFiles:
    """state.nc (or `state_name`), monitors.nc and, when the scene asks, vtk/ in directory `out`.
    records: (state records, monitor records) to continue from (a resumed run), else new files.
    extra_static: more per-particle fields {name: (dims, array by id, units)} (an initial state's)."""

    def __init__(self, out, model, state, attrs, state_name="state.nc", records=None, extra_static=None):
        st, dim, n = state, model.dim, len(state)
        out = Path(out)
        mass_units = "kg" if dim == 3 else "kg/m"
        static = {
            "component": component_coordinate(dim),
            "kind": (("particle",), st.by_id(st.kind), {"long_name": "particle kind", **flags(KIND_FLAGS, np.int32)}),
            "mk": (("particle",), st.by_id(st.mk), {"long_name": "mk of the particle's shape", "units": "1"}),
            "idp": (("particle",), np.arange(n, dtype=np.int64), {"long_name": "particle identity", "units": "1"}),
            "mass": (("particle",), st.by_id(st.mass), {"long_name": "particle mass", "units": mass_units}),
            "normal": (
                ("particle", "component"),
                st.by_id(st.aux["normal"])[:, :dim] if model.mdbc else np.zeros((n, dim)),
                {"long_name": "mDBC wall normal (zero away from mDBC walls)", "units": "1"},
            ),
            "normal_dist": (
                ("particle",),
                st.by_id(st.aux["normal_dist"]) if model.mdbc else np.zeros(n),
                {"long_name": "mDBC wall particle's distance to the interface", "units": "m"},
            ),
            **(extra_static or {}),
        }
        self.dim = dim
        self.zones = bool(model.scene.zones)
        self.state_nc = Appender(
            out / state_name,
            {"particle": n, "component": dim},
            static,
            state_series(model.scene.output.precision, self.zones),
            attrs,
            resume_records=records and records[0],
            compress=model.scene.output.compress,
        )
        self.monitors_nc = Appender(out / "monitors.nc", {}, {}, monitor_series(model), attrs, resume_records=records and records[1])
        self.vtk = None
        if model.scene.output.vtk:
            entries = []
            if records:
                times = self.state_nc.ds["time"][: records[0]]
                entries = [(t, f"particles_{k:04d}.vtp") for k, t in enumerate(times)]
            self.vtk = Series(out / "vtk", "particles", entries)

    @property
    def records(self):
        """(state records, monitor records) written so far: what a checkpoint continues from."""
        return self.state_nc.n, self.monitors_nc.n

    def write(self, t, state, monitors: dict):
        """Append the state (in id order) and its monitors at time t [s]."""
        st, dim = state, self.dim
        pos, vel = st.by_id(st.pos)[:, :dim], st.by_id(st.vel)[:, :dim]
        rho, p, status = st.by_id(st.rho), st.by_id(st.p), st.by_id(st.status)
        more, shown = {}, slice(None)
        if self.zones:
            more = {"zone": st.by_id(st.aux["zone"]).astype(np.int8), "serial": st.by_id(st.aux["serial"])}
            shown = holds_particle(status)  # ParaView shows the particles in the run
        self.state_nc.append(t, pos=pos, vel=vel, rho=rho, p=p, status=status.astype(np.int8), **more)
        self.monitors_nc.append(t, **monitors)
        if self.vtk is not None:
            fields = dict(vel=vel, rho=rho, p=p, kind=st.by_id(st.kind), mk=st.by_id(st.mk), idp=np.arange(len(rho)), status=status, **more)
            self.vtk.add(t, pos[shown], **{k: v[shown] for k, v in fields.items()})

    def close(self, complete: bool, attrs=None):
        """Close both files with these final attributes; complete ones lose their .part suffix."""
        for f in (self.state_nc, self.monitors_nc):
            f.close(complete, attrs)


def read_initial(scene, path):
    """(state, provenance, hswl [m], time [s]) of the last snapshot of a state file, as the
    initial state of `scene` (same dim and dp); the provenance notes the file and its time."""
    arrays, attrs, t = read_snapshot(path)
    if int(attrs["dim"]) != scene.dim:
        raise SceneError(scene.source, "dim", f"the scene is {scene.dim}D but {path} is {attrs['dim']}D")
    if not math.isclose(float(attrs["dp"]), scene.dp, rel_tol=1e-9):
        what = f"{path} was made at dp = {attrs['dp']:g}, the scene runs at dp = {scene.dp:g}: give --dp {attrs['dp']:g}"
        raise SceneError(scene.source, "dp", what)
    prov = {k[len("provenance_") :]: v for k, v in attrs.items() if k.startswith("provenance_")}
    prov.setdefault("source_file", str(Path(path).resolve()))
    prov.setdefault("source_time", t)
    return State.from_snapshot(arrays, scene.dim), prov, float(attrs["hswl"]), t
