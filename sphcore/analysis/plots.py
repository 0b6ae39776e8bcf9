"""Study pictures (matplotlib, off-screen): accuracy against cost, monitors over time."""
import math

import xarray as xr


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def accuracy_vs_cost(rows, saving, path, title):
    """Error against wall time: direct runs joined over dp, and each coarse->fine chain."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for variant in sorted({r["variant"] for r in rows}):
        d = sorted((r for r in rows if r["variant"] == variant and r["stage"] == "direct"), key=lambda r: -r["dp"])
        ax.plot([r["cost_s"] for r in d], [r["error"] for r in d], "o-", label=f"direct from rest ({variant})")
        for r in d:
            ax.annotate(f"dp {r['dp']:g}", (r["cost_s"], r["error"]), fontsize=7, xytext=(4, 4), textcoords="offset points")
        c = [s for s in saving if s["variant"] == variant]
        if c:
            ax.plot([s["chain_s"] for s in c], [s["restart_error"] for s in c], "s", ms=8,
                    label=f"coarse + IC + fine restart ({variant})")
    ax.set_xscale("log")
    if any(r["error"] > 0 for r in rows if not math.isnan(r["error"])):
        ax.set_yscale("log")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("error against the reference")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def monitors_over_time(series, quantity, path, title):
    """A monitor over time for the coarse run, the restart (after the coarse end) and the direct
    fine run: series is [(label, monitors.nc, time offset)]."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for label, mon_path, t0 in series:
        with xr.open_dataset(mon_path) as m:
            if quantity in m:
                ax.plot(m.time.values + t0, m[quantity].values, label=label, lw=1.2)
    ax.set_xlabel("simulated time [s] (restart drawn after the coarse run)")
    ax.set_ylabel(quantity)
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
