"""Pictures (matplotlib, off-screen): a study's accuracy against cost and monitors over time, an initial condition's free surfaces."""

import math
from pathlib import Path

import numpy as np
import xarray as xr

from sphcore.core.codes import FLUID


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _fit_label(fits, variant):
    """' (order p, time ~ N^a)' from the variant's convergence fit, or ''."""
    f = next((f for f in fits if f["variant"] == variant), None)
    if f is None or math.isnan(f["order"]):
        return ""
    return f" (order {f['order']:.2f}, time ~ N^{f['cost_exponent']:.2f})"


def _error_against(x, rows, fits, path, title, xlabel, label, saving=()):
    """Error against the record's x (cost_s, particles), log-log: per variant its direct runs
    joined over dp (each point labelled with dp, the fitted order and cost exponent in the
    legend) and its routes from saving: the chains (squares) and the ladder (triangles)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for variant in sorted({r["variant"] for r in rows}):
        d = sorted((r for r in rows if r["variant"] == variant and r["stage"] == "direct"), key=lambda r: -r["dp"])
        ax.plot([r[x] for r in d], [r["error"] for r in d], "o-", label=label(variant) + _fit_label(fits, variant))
        for r in d:
            ax.annotate(f"dp {r['dp']:g}", (r[x], r["error"]), fontsize=7, xytext=(4, 4), textcoords="offset points")
        for route, marker, what in (("chain", "s", "coarse + IC + fine restart"), ("ladder", "^", "ladder of resolutions")):
            c = [s for s in saving if s["variant"] == variant and s["route"] == route]
            if c:
                ax.plot([s["chain_s"] for s in c], [s["restart_error"] for s in c], marker, ms=8, label=f"{what} ({variant})")
    ax.set_xscale("log")
    if any(r["error"] > 0 for r in rows if not math.isnan(r["error"])):
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("error against the reference")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def accuracy_vs_cost(rows, saving, fits, path, title):
    """Error against wall time: the direct runs, the coarse->fine chains and the ladder."""
    _error_against("cost_s", rows, fits, path, title, "wall time [s]", lambda v: f"direct from rest ({v})", saving)


def accuracy_vs_particles(rows, fits, path, title):
    """Error against the number of particles (hardware drops out), per variant's direct runs."""
    _error_against("particles", rows, fits, path, title, "particles", str)


def monitors_over_time(series, quantity, path, title, reference=None):
    """A monitor over time for the coarse run, the restart (its clock continues the coarse run's)
    and the direct fine run: series is [(label, monitors.nc)]; reference (value, label), when the
    study judges the monitor against a value, is drawn as a line. Returns the labels drawn."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for label, mon_path in series:
        with xr.open_dataset(mon_path, engine="netcdf4") as m:
            if quantity in m:
                ax.plot(m.time.values, m[quantity].values, label=label, lw=1.2)
    if reference is not None:
        ax.axhline(reference[0], color="black", ls="--", lw=1.0, label=reference[1])
    ax.set_xlabel("simulated time [s] (the restart continues the coarse run's clock)")
    ax.set_ylabel(quantity)
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    labels = [ln.get_label() for ln in ax.get_lines()]
    plt.close(fig)
    return labels


def initial_surfaces(ic, scene, ymid, x, eta, path):
    """PNG of an initial condition (initial_conditions.InitialState): previous fluid, new particles,
    the previous free surface eta [m] over x [m] and the new one (2D; 3D: the slice at y = ymid [m])."""
    plt = _plt()
    src = ic.source
    dim, up = scene.dim, scene.dim - 1
    fig, ax = plt.subplots(figsize=(10, 5), dpi=110)
    sel_src = np.ones(len(src.pos), bool)
    parts = ic.parts
    sel_new = np.ones(len(parts), bool)
    if dim == 3:  # a slice one dp_prev thick
        sel_src = abs(src.pos[:, 1] - ymid) < 0.5 * src.dp
        sel_new = abs(parts.pos[:, 1] - ymid) < 0.5 * scene.dp
    fl = (parts.kind == FLUID) & sel_new
    ax.scatter(parts.pos[~fl & sel_new, 0], parts.pos[~fl & sel_new, up], s=2, c="0.5", label="new walls")
    ax.scatter(
        parts.pos[fl, 0],
        parts.pos[fl, up],
        s=2,
        c=np.hypot(*parts.vel[fl, :dim].T),
        cmap="viridis",
        label=f"new fluid (dp = {scene.dp:g}), colour |v|",
    )
    ax.scatter(
        src.pos[sel_src, 0],
        src.pos[sel_src, up],
        s=6,
        facecolors="none",
        edgecolors="tab:red",
        linewidths=0.4,
        label=f"previous fluid (dp = {src.dp:g}, t = {src.time:g} s)",
    )
    ax.plot(x, eta, "r-", lw=1.2, label="previous free surface (kernel-sum threshold)")
    top = np.full(len(x), np.nan)
    xf, zf = parts.pos[fl, 0], parts.pos[fl, up]
    bins = np.clip(np.searchsorted(x, xf), 0, len(x) - 1)
    np.fmax.at(top, bins, zf + 0.5 * scene.dp)
    ok = np.isfinite(top)
    ax.plot(x[ok], top[ok], "b.", ms=2, label="new surface (top particle + dp/2)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("yz"[dim - 2] + " [m]")
    r = ic.report
    ax.set_title(
        f"initial condition: {r['fluid']} fluid, {r['removed_above_surface']} removed above the surface, "
        f"{r['hydrostatic_fallback']} hydrostatic fallback",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="upper right", markerscale=3)
    fig.tight_layout()
    tmp = Path(path).with_name(Path(path).stem + ".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)
