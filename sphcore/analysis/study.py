"""A study's runs as records: cost (wall time, steps, particles) and accuracy (error against the
study's reference), and the coarse-to-fine saving against the direct fine run."""

import csv
import math
from importlib import resources
from pathlib import Path

import numpy as np
import xarray as xr

from . import plots
from .layout import BENCHMARK, RUN, fill

G = 9.81


def martin_moyce():
    """Martin & Moyce (1952) surge front, n^2 = 2: (T = t sqrt(2g/a), Z = x/a)."""
    text = resources.files("sphcore").joinpath("data/martin_moyce_front.csv").read_text()
    rows = [r for r in text.splitlines() if r.strip() and not r.startswith("#")]
    data = np.genfromtxt(rows[1:], delimiter=",")
    return data[:, 0], data[:, 1]


def front_error(t, front, a=1.0, x0=0.0, max_shift=0.2):
    """Largest relative error of the front Z = (x - x0)/a against Martin & Moyce over 1.5 < T < 3,
    for the best time shift in [0, max_shift] (SPH has no gate and leads the experiment)."""
    T_ref, Z_ref = martin_moyce()
    T = np.asarray(t) * math.sqrt(2 * G / a)
    Z = (np.asarray(front) - x0) / a
    sel = (T_ref > 1.5) & (T_ref < 3.0) & (T_ref < T.max())
    if not sel.any():
        return math.nan
    return min(float(np.max(abs(np.interp(T_ref[sel] - s, T, Z) / Z_ref[sel] - 1))) for s in np.linspace(0.0, max_shift, 21))


def steady_value(monitors, quantity, window):
    """Mean of a monitor over the last `window` seconds."""
    t = monitors.time.values
    v = monitors[quantity].values
    return float(np.mean(v[t >= t[-1] - window]))


def benchmark_seconds(path):
    """Wall seconds of a Snakemake benchmark file (the cost of a step: process start, numba's
    cache, the run and its outputs)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no benchmark of this step (the workflow writes one per job; rerun the job to measure its cost)")
    with path.open() as f:
        row = next(csv.DictReader(f, delimiter="\t"))
    return float(row["s"])


def run_record(state_nc, monitors_nc, benchmark_tsv, reference, window=0.2, quantity=None):
    """One row of the cost table for a simulation."""
    with xr.open_dataset(state_nc) as st, xr.open_dataset(monitors_nc) as mon:
        at = st.attrs
        rec = {
            "particles": st.sizes["particle"],
            "fluid": int((st.kind.values == 0).sum()),
            "dp": at["dp"],
            "steps": int(at["steps"]),
            "t_end": float(st.time.values[-1]),
            "wall_s": float(at["wall_time_s"]),
            "benchmark_s": benchmark_seconds(benchmark_tsv),
            "steady": int(at.get("steady", 0)),
            "time_to_steady_s": float(at.get("time_to_steady_s", -1.0)),
            "particle_steps_per_s": float(at["particle_steps_per_s"]),
        }
        kind = reference.get("kind", "none")
        if kind == "martin_moyce_front" and "front" in mon:
            rec["error"] = front_error(mon.time.values, mon.front.values)
        elif kind == "steady_value":
            rec["steady_quantity"] = steady_value(mon, reference["quantity"], window)
            rec["error"] = abs(rec["steady_quantity"] / reference["value"] - 1)
        else:
            rec["error"] = math.nan
        if quantity and quantity in mon:
            rec.setdefault("steady_quantity", steady_value(mon, quantity, window))
    return rec


def write_tsv(path, rows):
    """Rows (dicts) as a tab-separated table with the union of their keys."""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, keys, delimiter="\t", restval="")
        w.writeheader()
        w.writerows(rows)


def chain_saving(rows, coarse_dp, quantity):
    """Per fine dp and variant: coarse + IC + fine restart against the direct fine run, in
    seconds and as a fraction, and the relative difference of their steady `quantity`.

    rows: {(stage, dp, variant): record} with stages coarse, ic, restart, direct."""
    out = []
    for (stage, dp, variant), r in rows.items():
        if stage != "restart":
            continue
        c, ic, d = rows[("coarse", coarse_dp, variant)], rows[("ic", dp, variant)], rows[("direct", dp, variant)]
        chain = c["cost_s"] + ic["cost_s"] + r["cost_s"]
        qr, qd = r.get("steady_quantity", math.nan), d.get("steady_quantity", math.nan)
        out.append(
            {
                "variant": variant,
                "dp": dp,
                "coarse_s": c["cost_s"],
                "ic_s": ic["cost_s"],
                "restart_s": r["cost_s"],
                "chain_s": chain,
                "direct_s": d["cost_s"],
                "chain_over_direct": chain / d["cost_s"] if d["cost_s"] else math.nan,
                "coarse_steady": c["steady"],
                "direct_steady": d["steady"],
                "direct_time_to_steady_s": d["time_to_steady_s"],
                "quantity": quantity,
                "restart_value": qr,
                "direct_value": qd,
                "relative_difference": qr / qd - 1 if qd else math.nan,
                "restart_error": r["error"],
            }
        )
    return out


def study_quantity(study: dict) -> str:
    """The monitor a study compares its runs on: the reference's, else the first steady one."""
    steady = study.get("steady") or {}
    return study["reference"].get("quantity") or (steady.get("quantities") or ["kinetic_energy"])[0]


def study_rows(jobs, study: dict, root="."):
    """{(stage, dp, variant): record} of a study's jobs (layout.Job) under root; the cost of
    each step, cost_s, is its benchmark's wall time."""
    ref, quantity = study["reference"], study_quantity(study)
    window = (study.get("steady") or {}).get("window", 0.2)
    rows = {}
    for j in jobs:
        run, bench = Path(fill(RUN, j, root)), fill(BENCHMARK, j, root)
        rec = {"study": j.study, "variant": j.variant, "stage": j.stage, "dp": j.dp}
        if j.stage == "ic":
            rec.update(benchmark_s=benchmark_seconds(bench), error=math.nan)
        else:
            rec.update(run_record(run / "state.nc", run / "monitors.nc", bench, ref, window, quantity))
        rec["cost_s"] = rec["benchmark_s"]
        rows[(j.stage, j.dp, j.variant)] = rec
    return rows


def write_study(jobs, study: dict, outputs: dict, root="."):
    """The tables and pictures of a study: outputs names the files cost (TSV, one row per step),
    saving (TSV, the chain against the direct run), accuracy and monitors (PNG). Returns the
    saving rows."""
    rows = study_rows(jobs, study, root)
    quantity = study_quantity(study)
    saving = chain_saving(rows, study["coarse"]["dp"], quantity)
    write_tsv(outputs["cost"], list(rows.values()))
    write_tsv(outputs["saving"], saving)
    title = f"study {jobs[0].study}: {jobs[0].scene}, reference {study['reference'].get('kind', 'none')}"
    plots.accuracy_vs_cost(list(rows.values()), saving, outputs["accuracy"], title)
    series = [(f"{j.stage} dp {j.dp:g} ({j.variant})", Path(fill(RUN, j, root)) / "monitors.nc") for j in jobs if j.stage != "ic"]
    plots.monitors_over_time(series, quantity, outputs["monitors"], title)
    return saving
