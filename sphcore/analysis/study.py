"""A study's runs as records: cost (wall time, steps, particles) and accuracy (error against the
study's reference), and the coarse-to-fine saving against the direct fine run."""

import csv
import math
from importlib import resources
from pathlib import Path

import numpy as np
import xarray as xr

from . import errors, plots
from .layout import BENCHMARK, REMAPS, RUN, fill

G = 9.81


def _table(name):
    """A reference table shipped in sphcore/data (comment lines start with #): its header list,
    the rows as strings split on commas, and the rows as numbers (NaN where empty or text)."""
    text = resources.files("sphcore").joinpath(f"data/{name}").read_text()
    lines = [r for r in text.splitlines() if r.strip() and not r.startswith("#")]
    return lines[0].split(","), [r.split(",") for r in lines[1:]], np.genfromtxt(lines[1:], delimiter=",", ndmin=2)


def martin_moyce():
    """Martin & Moyce (1952) surge front, n^2 = 2: (T = t sqrt(2g/a), Z = x/a)."""
    data = _table("martin_moyce_front.csv")[2]
    return data[:, 0], data[:, 1]


def dambreak_reference():
    """The Colagrossi/Marrone dam break's references: the H/400 WCSPH run of TrixiParticles
    (front x/H at T = t sqrt(g/H) = 0.5..2.25 and the P1 mean over T = 4..5) and De Courcy et al.
    (2024)'s H/400 delta-SPH P1 record (its mean over T = 4..5 and its impact time). Returns a
    dict: T_front, x_front, p1_mean, p1_mean_decourcy, impact_T."""
    head, rows, _ = _table("trixi_dambreak_sph_convergence.csv")
    row = next(r for r in rows if r[0] == "wcsph" and r[1] == "400")
    cols = [i for i, k in enumerate(head) if k.startswith("xfront_over_H_at_T")]
    T_front = np.array([float(head[i][len("xfront_over_H_at_T") :]) for i in cols])
    x_front = np.array([float(row[i]) for i in cols])
    T, pn = _table("decourcy2024_P1.csv")[2].T
    order = np.argsort(T)
    T, pn = T[order], pn[order]
    w = (T >= 4.0) & (T <= 5.0)
    return {
        "T_front": T_front,
        "x_front": x_front,
        "p1_mean": float(row[head.index("P1_mean_T4to5")]),
        "p1_mean_decourcy": float(pn[w].mean()),
        "impact_T": errors.impact_time(T, pn),
    }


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
            # the time stepping alone: the first step (numba's compilation or cache load) left out
            "stepping_s": float(at["wall_time_s"]) - float(at["startup_s"]),
            "benchmark_s": benchmark_seconds(benchmark_tsv),
            "steady": int(at.get("steady", 0)),
            "time_to_steady_s": float(at.get("time_to_steady_s", -1.0)),
            "particle_steps_per_s": float(at["particle_steps_per_s"]),
            "machine": str(at.get("machine", "unknown")),
        }
        kind = reference.get("kind", "none")
        if kind == "martin_moyce_front" and "front" in mon:
            rec["error"] = front_error(mon.time.values, mon.front.values)
        elif kind == "steady_value":
            rec["steady_quantity"] = steady_value(mon, reference["quantity"], window)
            rec["error"] = abs(rec["steady_quantity"] / reference["value"] - 1)
        elif kind in MEASURES:
            rec.update(MEASURES[kind](reference, st, mon))
        else:
            rec["error"] = math.nan
        if quantity and quantity in mon:
            rec.setdefault("steady_quantity", steady_value(mon, quantity, window))
    return rec


def startup_profile(ref, st, mon):
    """error: the start-up profile's L2 error averaged over ref's taus (errors.startup_error)."""
    taus = ref.get("taus") or errors.MORRIS_TAUS
    args = (ref["L"], ref["nu"], ref["u_ref"], ref["flow"], taus)
    return {"error": errors.startup_error(st.time.values, st.pos.values, st.vel.values, st.kind.values, *args)}


def hydrostatic(ref, st, mon):
    """Per time of ref's times: the first wall layer's pressure error and the gap [dp]; error: the
    pressure error's magnitude at the last time."""
    out, rho0, dp = {}, float(st.attrs["rho0"]), float(st.attrs["dp"])
    for t in ref["times"]:
        k = errors.snapshot_at(st.time.values, t, "hydrostatic reference")
        p_err, gap = errors.hydrostatic_errors(st.pos.values[k], st.p.values[k], st.kind.values, rho0, G, ref["H"], dp, ref["margin"])
        out.update({f"p_wall_error_{t:g}s": p_err, f"gap_dp_{t:g}s": gap})
    out["error"] = abs(p_err)
    return out


def dambreak_colagrossi(ref, st, mon):
    """The front against the H/400 run (RMS of x/H over T = 0.5..2.25), the P1 mean over T = 4..5
    against that run and De Courcy et al., and the impact time at P1; error: ref's measure (front,
    p1_mean or impact)."""
    d, H, rho0 = dambreak_reference(), ref["H"], float(st.attrs["rho0"])
    t = mon.time.values
    out = {"front_error_H": errors.front_error(t, mon.front.values, H, d["T_front"], d["x_front"])}
    p1 = mon[ref["gauge"]].values
    out["p1_mean_error"], out["impact_T_error"] = errors.wall_pressure_errors(t, p1, rho0, H, d["p1_mean"], d["impact_T"])
    out["p1_mean_error_decourcy"] = errors.wall_pressure_errors(t, p1, rho0, H, d["p1_mean_decourcy"], d["impact_T"])[0]
    out["error"] = abs(out[{"front": "front_error_H", "p1_mean": "p1_mean_error", "impact": "impact_T_error"}[ref["measure"]]])
    return out


# reference kinds measured by sphcore.analysis.errors: kind -> f(reference, state, monitors) -> columns
MEASURES = {"startup_profile": startup_profile, "hydrostatic": hydrostatic, "dambreak_colagrossi": dambreak_colagrossi}


def write_tsv(path, rows):
    """Rows (dicts) as a tab-separated table with the union of their keys."""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, keys, delimiter="\t", restval="")
        w.writeheader()
        w.writerows(rows)


def time_within(t, v, target, tol):
    """The first simulated time [s] from which v stays within tol (relative) of target to the end
    of the record; NaN when its last value lies outside."""
    off = np.abs(np.asarray(v) / target - 1.0) > tol
    if len(off) == 0 or off[-1]:
        return math.nan
    k = np.flatnonzero(off)
    return float(t[0] if len(k) == 0 else t[k[-1] + 1])


def cost_until(rec, series, t_sim):
    """The cost [s] of a run up to simulated time t_sim: its whole cost less the share of its time
    stepping after t_sim (steps are counted by the `step` monitor, series = (t, v, step))."""
    t, _, step = series
    if math.isnan(t_sim):
        return math.nan
    done = (np.interp(t_sim, t, step) - step[0]) / max(step[-1] - step[0], 1)
    return rec["cost_s"] - rec["stepping_s"] * (1.0 - done)


def route_record(route, key, levels, coarse, direct, last_series, direct_series, quantity, tol):
    """One route to a fine dp against the direct run there (key: (dp, variant)): the coarse run, then levels
    [(initial conditions, run), ...] (one for the two-level chain, more for a ladder), in
    seconds and as a fraction of the direct run, the relative difference of their steady
    `quantity`, and (tol given) the saving at equal accuracy: the cost each route needs until its
    `quantity` stays within tol of the converged fine value (the direct run's steady value) - the
    direct run up to that time, the route with everything before its last run and that run up
    to it."""
    r, d = levels[-1][1], direct
    ic_s, runs_s = sum(ic["cost_s"] for ic, _ in levels), sum(run["cost_s"] for _, run in levels)
    total = coarse["cost_s"] + ic_s + runs_s
    qr, qd = r.get("steady_quantity", math.nan), d.get("steady_quantity", math.nan)
    rec = {
        "route": route,
        "levels": len(levels),
        "variant": key[1],
        "dp": key[0],
        "coarse_s": coarse["cost_s"],
        "ic_s": ic_s,
        "restart_s": runs_s,
        "chain_s": total,
        "direct_s": d["cost_s"],
        "chain_over_direct": total / d["cost_s"] if d["cost_s"] else math.nan,
        "coarse_steady": coarse["steady"],
        "direct_steady": d["steady"],
        "direct_time_to_steady_s": d["time_to_steady_s"],
        "quantity": quantity,
        "restart_value": qr,
        "direct_value": qd,
        "relative_difference": qr / qd - 1 if qd else math.nan,
        "restart_error": r["error"],
    }
    if tol is not None and last_series is not None and direct_series is not None:
        direct_tol = cost_until(d, direct_series, time_within(direct_series[0], direct_series[1], qd, tol))
        route_tol = total - r["cost_s"] + cost_until(r, last_series, time_within(last_series[0], last_series[1], qd, tol))
        rec.update(
            {
                "tolerance": tol,
                "chain_s_to_tolerance": route_tol,
                "direct_s_to_tolerance": direct_tol,
                "chain_over_direct_at_tolerance": route_tol / direct_tol if direct_tol else math.nan,
            }
        )
    return rec


def chain_saving(rows, coarse_dp, quantity, series=None, tol=None, ladder=()):
    """Per fine dp and variant: coarse + IC + fine restart against the direct fine run (route
    "chain"), and per variant the ladder of resolutions against the direct run at its last dp
    (route "ladder", when the study has a ladder and a direct run there): route_record's columns.

    rows: {(stage, dp, variant): record}; series: {(stage, dp, variant): (t, quantity, step)} of
    the runs (none: no saving at equal accuracy)."""
    series = series or {}
    out = []
    for (stage, dp, variant), r in rows.items():
        if stage != "restart":
            continue
        levels = [(rows[("ic", dp, variant)], r)]
        d = rows[("direct", dp, variant)]
        last, direct = series.get(("restart", dp, variant)), series.get(("direct", dp, variant))
        out.append(route_record("chain", (dp, variant), levels, rows[("coarse", coarse_dp, variant)], d, last, direct, quantity, tol))
    for (stage, dp, variant), d in rows.items():
        if not ladder or stage != "direct" or dp != ladder[-1]:
            continue
        levels = [(rows[("ladder_ic", k, variant)], rows[("ladder", k, variant)]) for k in ladder]
        last, direct = series.get(("ladder", dp, variant)), series.get(("direct", dp, variant))
        out.append(route_record("ladder", (dp, variant), levels, rows[("coarse", coarse_dp, variant)], d, last, direct, quantity, tol))
    return out


def convergence_fits(rows):
    """Per variant, over its direct runs: the order of convergence p (error ~ dp^p), the cost
    exponent a (time stepping seconds ~ particles^a; the compilation, which the first job of a
    study pays, left out), their number and dp range. rows: run records."""
    out = []
    for variant in sorted({r["variant"] for r in rows}):
        d = sorted((r for r in rows if r["variant"] == variant and r["stage"] == "direct"), key=lambda r: -r["dp"])
        if not d:
            continue
        order, _ = errors.power_fit([r["dp"] for r in d], [r["error"] for r in d])
        cost_exponent, _ = errors.power_fit([r["particles"] for r in d], [r["stepping_s"] for r in d])
        out.append(
            {
                "variant": variant,
                "runs": len(d),
                "dp_max": d[0]["dp"],
                "dp_min": d[-1]["dp"],
                "error_at_dp_max": d[0]["error"],
                "error_at_dp_min": d[-1]["error"],
                "order": order,
                "cost_exponent": cost_exponent,
            }
        )
    return out


def option_costs(rows, baseline):
    """Per dp and variant (direct runs): cost and error relative to the baseline variant's run at
    the same dp - cost as the whole step (cost_s) and as its time stepping alone (stepping_s,
    compilation left out)."""
    base = {r["dp"]: r for r in rows if r["stage"] == "direct" and r["variant"] == baseline}
    out = []
    for r in rows:
        b = base.get(r["dp"])
        if r["stage"] != "direct" or b is None:
            continue
        out.append(
            {
                "variant": r["variant"],
                "dp": r["dp"],
                "cost_s": r["cost_s"],
                "stepping_s": r["stepping_s"],
                "error": r["error"],
                "cost_over_baseline": r["cost_s"] / b["cost_s"],
                "stepping_over_baseline": r["stepping_s"] / b["stepping_s"],
                "error_over_baseline": r["error"] / b["error"] if b["error"] else math.nan,
            }
        )
    return sorted(out, key=lambda o: (-o["dp"], o["variant"] != baseline))


def study_quantity(study: dict) -> str:
    """The monitor a study compares its runs on: the reference's, else the first steady one."""
    steady = study.get("steady") or {}
    return study["reference"].get("quantity") or (steady.get("quantities") or ["kinetic_energy"])[0]


def study_rows(jobs, study: dict, root="."):
    """({(stage, dp, variant): record}, {(stage, dp, variant): (t, quantity, step)}) of a study's
    jobs (layout.Job) under root: the cost of each step, cost_s, is its benchmark's wall time;
    the series are the compared monitor of each run that has it."""
    ref, quantity = study["reference"], study_quantity(study)
    window = (study.get("steady") or {}).get("window", 0.2)
    rows, series = {}, {}
    for j in jobs:
        run, bench = Path(fill(RUN, j, root)), fill(BENCHMARK, j, root)
        rec = {"study": j.study, "variant": j.variant, "stage": j.stage, "dp": j.dp}
        if j.stage in REMAPS:
            rec.update(benchmark_s=benchmark_seconds(bench), error=math.nan)
        else:
            rec.update(run_record(run / "state.nc", run / "monitors.nc", bench, ref, window, quantity))
            with xr.open_dataset(run / "monitors.nc") as mon:
                if quantity in mon:
                    series[(j.stage, j.dp, j.variant)] = (mon.time.values, mon[quantity].values, mon.step.values.astype(float))
        rec["cost_s"] = rec["benchmark_s"]
        rows[(j.stage, j.dp, j.variant)] = rec
    return rows, series


def write_study(jobs, study: dict, outputs: dict, root="."):
    """The tables and pictures of a study: outputs names the files cost (TSV, one row per step),
    saving (TSV, the chain against the direct run), convergence (TSV, the fitted order and cost
    exponent per variant), options (TSV, each variant's cost and error relative to the first
    variant's, the baseline), accuracy (error against wall time), particles (error against
    particles) and monitors (PNG). Returns the saving rows."""
    rows, series = study_rows(jobs, study, root)
    quantity = study_quantity(study)
    saving = chain_saving(rows, study["coarse"]["dp"], quantity, series, study["fine"]["tolerance"], study["ladder"])
    fits = convergence_fits(list(rows.values()))
    write_tsv(outputs["cost"], list(rows.values()))
    write_tsv(outputs["saving"], saving)
    write_tsv(outputs["convergence"], fits)
    write_tsv(outputs["options"], option_costs(list(rows.values()), study["variants"][0]["name"]))
    machines = sorted({r["machine"] for r in rows.values() if "machine" in r})
    title = f"study {jobs[0].study}: {jobs[0].scene}, reference {study['reference'].get('kind', 'none')}\non {'; '.join(machines)}"
    plots.accuracy_vs_cost(list(rows.values()), saving, fits, outputs["accuracy"], title)
    plots.accuracy_vs_particles(list(rows.values()), fits, outputs["particles"], title)
    series = [(f"{j.stage} dp {j.dp:g} ({j.variant})", Path(fill(RUN, j, root)) / "monitors.nc") for j in jobs if j.stage not in REMAPS]
    plots.monitors_over_time(series, quantity, outputs["monitors"], title)
    return saving
