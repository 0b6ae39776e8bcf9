"""The previous run as the source of initial conditions (docs/physics.md §11): its active fluid
at one time, sorted by cell (`Source`), Shepard interpolation of its fields at new points, and
its free surface per column, read by the kernel-sum threshold and corrected for the reading's
bias over a flat lattice. `initial_conditions.remap` draws the new particles from it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphcore.core.codes import ACTIVE, FLUID
from sphcore.core.kernels import make_kernel, name_of
from sphcore.core.neighbours import make_grid, sort_by_cell
from sphcore.core.sampling import ELEVATION_THRESHOLD, elevation_columns, flat_surface_bias, shepard_sums
from sphcore.io.netcdf import StateFileError, read_snapshot


@dataclass(kw_only=True)
class Source:
    """The previous run's active fluid at one time, sorted by cell, with its cell list."""

    path: str
    time: float
    dim: int
    dp: float
    h: float
    pos: np.ndarray
    vel: np.ndarray
    p: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    mk: np.ndarray
    kernel: tuple
    grid: tuple
    cells: tuple
    volume: float  # sum m/rho of the fluid [m^dim]
    fluid_mass: float  # [kg]
    fields: dict = None  # more named per-particle fields: name -> (values (n,) or (n, k), units)
    order: np.ndarray = None  # input row of each (cell-sorted) particle
    hswl: float | None = None  # [m] the height the run's c0 was set from (None: not known)


REMAPPED = ("pos", "vel", "rho", "p", "status", "kind", "mk", "idp", "mass")  # handled as state


def read_source(path, time=None, fields=()) -> Source:
    """The active fluid of a state.nc at `time` (default: the last snapshot), with the named
    extra per-particle `fields` of the file."""
    for f in fields:
        if f in REMAPPED:
            raise StateFileError(
                f"{path}: {f!r} is part of the state and is always carried over; --field names other per-particle variables"
            )
    arrays, attrs, t = read_snapshot(path, time, tuple(fields))
    dim = int(attrs["dim"])
    keep = (arrays["kind"] == FLUID) & (arrays["status"] == ACTIVE)
    if "zone" in arrays:  # buffer particles of open boundaries are not part of the flow
        keep &= arrays["zone"] < 0
    if not keep.any():
        raise StateFileError(f"{path}: no active fluid at t = {t:g} s")
    src = make_source(
        arrays["pos"][keep],
        arrays["vel"][keep],
        arrays["p"][keep],
        arrays["rho"][keep],
        arrays["mass"][keep],
        arrays["mk"][keep],
        dim,
        float(attrs["dp"]),
        float(attrs["h"]),
        str(attrs["kernel"]),
        t,
        str(path),
    )
    src.fields = {f: (np.asarray(arrays[f], float)[keep][src.order], arrays["units"][f]) for f in fields}
    src.hswl = float(attrs["hswl"]) if "hswl" in attrs else None
    return src


def make_source(pos, vel, p, rho, mass, mk, dim, dp, h, kernel="wendland", time=0.0, path="<arrays>") -> Source:
    """A Source from fluid arrays (pos, vel: (n, dim)), sorted by cell."""
    n = len(p)
    pos3 = np.zeros((n, 3))
    pos3[:, :dim] = pos
    vel3 = np.zeros((n, 3))
    vel3[:, :dim] = vel
    lo = pos3.min(0) - 2 * h
    hi = pos3.max(0) + 2 * h
    if dim == 2:
        lo[2] = hi[2] = 0.0
    grid = make_grid(lo, hi, 2.0 * h)
    order, cells = sort_by_cell(pos3, np.ones(n, bool), grid)
    rho, mass = np.asarray(rho, float)[order], np.asarray(mass, float)[order]
    src = Source(
        path=path,
        time=float(time),
        dim=dim,
        dp=float(dp),
        h=float(h),
        pos=pos3[order],
        vel=vel3[order],
        p=np.asarray(p, float)[order],
        rho=rho,
        mass=mass,
        kind=np.full(n, FLUID, np.int32),
        mk=np.asarray(mk, np.int32)[order],
        kernel=make_kernel(kernel, h, dim),
        grid=grid,
        cells=cells,
        volume=float(np.sum(mass / rho)),
        fluid_mass=float(mass.sum()),
        fields={},
        order=order,
    )
    return src


def translated(src: Source, offset) -> Source:
    """The source with every position moved by offset (3,) [m] (velocities, fields and the rest
    as they are): a moving tank's fluid seen in the tank's frame."""
    dim = src.dim
    out = make_source(src.pos[:, :dim] + np.asarray(offset)[:dim], src.vel[:, :dim], src.p, src.rho, src.mass, src.mk, dim, src.dp,
                      src.h, name_of(src.kernel), src.time, src.path)  # fmt: skip
    out.fields = {k: (v[out.order], units) for k, (v, units) in (src.fields or {}).items()}
    out.order, out.hswl = src.order[out.order], src.hswl
    return out


def shepard(points, src: Source, field=None):
    """Kernel sum, a scalar field (default: pressure [Pa]) and velocity [m/s] at points (M, 3),
    Shepard-normalised (NaN where the kernel sum is zero)."""
    ksum, psum, vsum = shepard_sums(
        points, src.pos, src.vel, src.p if field is None else field, src.rho, src.mass, src.kind, src.cells, src.grid, src.kernel, True
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        return ksum, psum / ksum, vsum / ksum[:, None]


def free_surface(src: Source, columns, z_lo, z_hi):
    """Previous free-surface height [m] above horizontal positions (M, dim-1); NaN where dry.

    Sampled every dp_prev/2 along the vertical, the threshold taken relative to each column's
    largest kernel sum (see elevation_columns) so that columns beside a wall read true. That rule
    cannot tell a free vertical face (a dam-break column) from a wall: beyond such a face up to
    2h_prev reads wet, and the fill grows by that much. A dry column within dp_prev of a wet one takes
    its neighbour's height: outlines snap to each run's own lattice, so a wall of the new run can
    stand up to (dp_prev + dp_new)/2 from where the previous run had it."""
    columns = np.atleast_2d(np.asarray(columns, float))

    def read(cols):
        return elevation_columns(
            cols, src, src.cells, src.grid, src.kernel, src.dim, z_lo, z_hi, 0.5 * src.dp, ELEVATION_THRESHOLD[src.dim], per_column=True
        )

    eta = read(columns)
    dry = np.isnan(eta)
    if dry.any():
        shifted = []
        for d in range(src.dim - 1):
            for sign in (-1.0, 1.0):
                c = columns[dry].copy()
                c[:, d] += sign * src.dp
                shifted.append(read(c))
        eta[dry] = np.fmax.reduce(np.vstack(shifted), axis=0) if shifted else np.nan
    return eta


def surface_of_points(src: Source, pts, dp, z_lo, z_hi):
    """The previous surface [m] over the columns (dp wide) of points (M, 3), per point:
    free_surface() less its reading of a flat lattice surface (core.sampling.flat_surface_bias),
    so that the new fluid kept at or below it has its surface (top row + dp/2) at the previous
    one's nearest new row."""
    up = src.dim - 1
    ij = np.floor(pts[:, :up] / dp).astype(np.int64)
    key = ij[:, 0] if up == 1 else ij[:, 0] * (ij[:, 1].max() - ij[:, 1].min() + 1) + (ij[:, 1] - ij[:, 1].min())
    _, first, inv = np.unique(key, return_index=True, return_inverse=True)
    bias = flat_surface_bias(src.dim, src.dp, src.kernel, per_column=True)
    return free_surface(src, (ij[first] + 0.5) * dp, z_lo, z_hi)[inv.ravel()] - bias
