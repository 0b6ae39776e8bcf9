"""What a run measures at every output (monitors.nc): pure functions of a sorted state and its
cell list, and the description of each variable (dims, type, units). Nothing here changes the
state; the run sorts it (and updates mDBC walls) before measuring."""

import math

import numpy as np

from sphcore.config.checks import gauge_names, gauge_units
from sphcore.config.zones import monitor_names
from sphcore.core import sampling as gauge_ops
from sphcore.core.codes import ACTIVE, EXCLUDED, FLUID
from sphcore.core.kernels import as_any
from sphcore.run.force_gauge import force_by_fluid

# the monitors every run has: (units, long name) (kinetic energy per metre in 2D), and the integer ones
BASE = {
    "kinetic_energy": (None, "kinetic energy of the fluid outside open-boundary zones"),
    "max_speed": ("m/s", "largest fluid speed"),
    "mean_density": ("kg/m^3", "mean fluid density"),
    "fluid_count": ("1", "active fluid particles outside open-boundary zones"),
    "excluded_count": ("1", "excluded particles"),
    "dt": ("s", "time step"),
    "step": ("1", "steps since the start"),
}
INTEGER = ("fluid_count", "excluded_count", "step")


def measure(state, cells, model, dt, step, walls=None) -> dict:
    """Kinetic energy [J or J/m], max |v| [m/s], mean fluid density [kg/m^3], fluid and excluded
    counts (of the fluid outside open-boundary zones), the last dt [s] and step, and every gauge of the scene, of a cell-sorted state."""
    st = state
    fl = fluid_mask(st)
    v2 = (st.vel[fl] ** 2).sum(1)
    out = {
        "kinetic_energy": 0.5 * float(np.sum(st.mass[fl] * v2)),
        "max_speed": float(np.sqrt(v2.max())) if v2.size else 0.0,
        "mean_density": float(st.rho[fl].mean()) if fl.any() else math.nan,
        "fluid_count": int(fl.sum()),
        "excluded_count": int(np.isin(st.status, EXCLUDED).sum()),
        "dt": dt,
        "step": step,
    }
    for g in model.scene.gauges:
        out.update(gauge_values(g, st, cells, model, walls))
    return out


def fluid_mask(state):
    """The active fluid particles, without the buffer particles of open boundaries."""
    fl = (state.kind == FLUID) & (state.status == ACTIVE)
    if "zone" in state.aux:
        fl &= state.aux["zone"] < 0
    return fl


def gauge_values(g, state, cells, model, walls=None) -> dict:
    """The value(s) of one gauge: pressure [Pa], velocity components [m/s] (NAME_x, ...),
    free-surface elevation [m], the front (largest coordinate of the fluid along an axis) [m], or
    the force on a body's mk [N, N/m in 2D] (NAME_x, ...; walls: the mDBC wall term or None)."""
    st, m = state, model
    dim = m.dim
    name = g["name"]
    if g["type"] == "force":
        body = np.isin(st.mk, g["mk"]) & (st.kind != FLUID)
        f = np.empty((len(st), 3))
        tvel, off = (walls.tvel, walls.off) if walls is not None else (None, None)
        refs = [0.0] + ([float(g["reference_pressure"])] if g.get("reference_pressure") is not None else [])
        out, kernel = [], as_any(m.kernel)
        for p_ref in refs:  # the run's force, then the one relative to the reference pressure
            force_by_fluid(st.pos, st.vel, st.rho, st.p, st.mass, st.kind, body, cells, kernel, m.visc, m.tensile, tvel, off, p_ref, f)
            out.extend(f[: int(cells.start[-2])].sum(0)[:dim].tolist())
        return dict(zip(gauge_names(g, dim), out))
    if g["type"] in ("pressure", "velocity"):
        pt = np.zeros((1, 3))
        pt[0, :dim] = g["point"]
        p, v = gauge_ops.point_values(pt, st, cells, m.grid, m.kernel, g["kclimit"], g["of"] == "fluid")
        if g["type"] == "pressure":
            return {name: float(p[0])}
        return dict(zip(gauge_names(g, dim), v[0, :dim].tolist()))
    if g["type"] == "elevation":
        z = gauge_ops.elevation_columns(
            [g["point"]], st, cells, m.grid, m.kernel, dim, m.scene.domain_min[dim - 1], m.scene.domain_max[dim - 1], 0.5 * m.dp
        )
        return {name: float(z[0])}
    ax = "xyz".index(g["axis"])
    fl = fluid_mask(st)
    return {name: float(st.pos[fl, ax].max()) if fl.any() else math.nan}


def monitor_series(model) -> dict:
    """{name: (dims, netCDF type, attributes)} of every monitor of the model's scene."""
    dim = model.dim
    series = {}
    for k, (unit, long_name) in BASE.items():
        unit = unit or ("J" if dim == 3 else "J/m")
        series[k] = (("time",), "i8" if k in INTEGER else "f8", {"units": unit, "long_name": long_name})
    for g in model.scene.gauges:
        for name in gauge_names(g, dim):
            relative, _, axis = name[len(g["name"]) + 1 :].rpartition("_")  # "", "x" or "relative_x"
            what = f"{g['type']} gauge {g['name']}" + (", relative to the reference pressure" if relative else "")
            what += f", {axis} component" if axis else ""
            series[name] = (("time",), "f8", {"units": gauge_units(g["type"], dim), "long_name": what})
    zones = [(z.name, z.surface["mode"]) for z in model.scene.zones]
    for name, (dtype, unit) in monitor_names(zones, dim).items() if zones else ():
        series[name] = (("time",), dtype, {"units": unit, "long_name": f"open boundaries: {name.replace('_', ' ')}"})
    return series
