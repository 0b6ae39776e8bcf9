"""A study's runs as records: cost (wall time, steps, particles) and accuracy (error against the
study's reference), and the coarse-to-fine saving against the direct fine run."""

import csv
import math
from pathlib import Path

import numpy as np
import xarray as xr

from sphcore.analysis import errors, plots
from sphcore.analysis.references import MEASURES
from sphcore.io import finish, part_name
from sphcore.study.layout import BENCHMARK, REMAPS, RUN, fill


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
    return float(read_tsv(path)[0]["s"])


def remap_seconds(state_nc):
    """The seconds an initial state's remap took without numba's compiling (its ic_work_s: the
    source read, the remap and the file written; NaN for a file written without it)."""
    with xr.open_dataset(state_nc, engine="netcdf4") as st:
        return float(st.attrs.get("ic_work_s", math.nan))


def run_record(state_nc, monitors_nc, benchmark_tsv, reference, window=0.2, quantity=None):
    """One row of the cost table for a simulation, and the series (t, quantity, step) of its
    compared monitor (None when the run has no such monitor)."""
    with xr.open_dataset(state_nc, engine="netcdf4") as st, xr.open_dataset(monitors_nc, engine="netcdf4") as mon:
        at = st.attrs
        rec = {
            "particles": st.sizes["particle"],
            "fluid": int((st.kind.values == 0).sum()),
            "dp": at["dp"],
            "steps": int(at["steps"]),
            "t_end": float(st.time.values[-1]),
            "wall_s": float(at["wall_time_s"]),
            # the time stepping alone: the first step (numba's compilation or cache load) and any
            # compiling after it left out
            "stepping_s": float(at["wall_time_s"]) - float(at["startup_s"]) - float(at.get("compile_after_start_s", 0.0)),
            "benchmark_s": benchmark_seconds(benchmark_tsv),
            "steady": int(at.get("steady", 0)),
            "time_to_steady_s": float(at.get("time_to_steady_s", -1.0)),
            "particle_steps_per_s": float(at["particle_steps_per_s"]),
            # the work the run computed, the same on any machine and at any load
            "particle_steps": float(at.get("particle_steps", math.nan)),
            "pair_interactions": float(at.get("pair_interactions", math.nan)),
            "machine": str(at.get("machine", "unknown")),
        }
        kind = reference.get("kind", "none")
        if kind == "steady_value":
            rec["steady_quantity"] = steady_value(mon, reference["quantity"], window)
            rec["error"] = abs(rec["steady_quantity"] / reference["value"] - 1)
        elif kind in MEASURES:
            rec.update(MEASURES[kind](reference, st, mon))
        else:
            rec["error"] = math.nan
        series = None
        if quantity and quantity in mon:
            rec.setdefault("steady_quantity", steady_value(mon, quantity, window))
            series = (mon.time.values, mon[quantity].values, mon.step.values.astype(float))
    return rec, series


def write_tsv(path, rows):
    """Rows (dicts) as a tab-separated table with the union of their keys, written under a
    temporary name and renamed once complete."""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(part_name(path), "w", newline="") as f:
        w = csv.DictWriter(f, keys, delimiter="\t", restval="")
        w.writeheader()
        w.writerows(rows)
    finish(path)


def time_within(t, v, target, tol):
    """The first simulated time [s] from which v stays within tol (relative) of target to the end
    of the record; NaN when its last value lies outside."""
    off = ~(np.abs(np.asarray(v) / target - 1.0) <= tol)  # a NaN reading counts as outside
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


def timed_cost(runs, variant, per_pair):
    """The cost [s] of runs (records) at the rates measured alone: each run's pair interactions
    times the seconds a pair interaction took at its dp in the study's timing job (per_pair:
    {(dp, variant): s}); NaN where the timing has no rate for a run's dp. The remaps compute no
    pair interactions and are left out: their wall time, measured with whatever else the
    machine ran, would not compare (ic_s has it)."""
    return sum(r["pair_interactions"] * per_pair.get((float(r["dp"]), variant), math.nan) for r in runs)


def route_record(route, key, levels, coarse, direct, last_series, direct_series, quantity, tol, per_pair=None):
    """One route to a fine dp against the direct run there (key: (dp, variant)): the coarse run,
    then levels [(initial conditions, run), ...] (one for the two-level chain, more for a
    ladder), in seconds and as a fraction of the direct run, the relative difference of their steady
    `quantity`, and (tol given) the saving at equal accuracy: the cost each route needs until its
    `quantity` stays within tol of the converged fine value (the direct run's steady value) - the
    direct run up to that time, the route with everything before its last run and that run up
    to it. per_pair ({(dp, variant): seconds a pair interaction took}, from a study's timing
    job) adds chain_over_direct_timed: the route's runs at those rates against the direct run."""
    r, d = levels[-1][1], direct
    ic_s, runs_s = sum(ic["cost_s"] for ic, _ in levels), sum(run["cost_s"] for _, run in levels)
    total = coarse["cost_s"] + ic_s + runs_s
    # what does not depend on the schedule: the time stepping alone (each run's first step, which
    # carries numba's compilation or cache load, left out; the initial conditions' remaps less
    # their compiling), and the runs' pair interactions (the initial conditions do none)
    stepping = sum(s["stepping_s"] for s in [coarse, *(ic for ic, _ in levels), *(run for _, run in levels)])
    work = coarse["pair_interactions"] + sum(run["pair_interactions"] for _, run in levels)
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
        "chain_over_direct_stepping": stepping / d["stepping_s"] if d["stepping_s"] else math.nan,
        "chain_over_direct_work": work / d["pair_interactions"] if d["pair_interactions"] else math.nan,
        "coarse_steady": coarse["steady"],
        "direct_steady": d["steady"],
        "direct_time_to_steady_s": d["time_to_steady_s"],
        "quantity": quantity,
        "restart_value": qr,
        "direct_value": qd,
        "relative_difference": qr / qd - 1 if qd else math.nan,
        "restart_error": r["error"],
    }
    if per_pair is not None:
        timed = timed_cost([coarse, *(run for _, run in levels)], key[1], per_pair)
        rec["chain_over_direct_timed"] = timed / timed_cost([d], key[1], per_pair)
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


def chain_saving(rows, coarse_dp, quantity, series=None, tol=None, ladder=(), timing=None):
    """Per fine dp and variant: coarse + IC + fine restart against the direct fine run (route
    "chain"), and per variant the ladder of resolutions against the direct run at its last dp
    (route "ladder", when the study has a ladder and a direct run there): route_record's columns.

    rows: {(stage, dp, variant): record}; series: {(stage, dp, variant): (t, quantity, step)} of
    the runs (none: no saving at equal accuracy); timing: the rows of the study's step_timing.tsv
    (none: no chain_over_direct_timed)."""
    series = series or {}
    per_pair = None if timing is None else {(float(t["dp"]), t["variant"]): 1e-6 * float(t["us_per_pair"]) for t in timing}
    out = []
    for (stage, dp, variant), r in rows.items():
        if stage != "restart":
            continue
        levels = [(rows[("ic", dp, variant)], r)]
        d = rows[("direct", dp, variant)]
        last, direct = series.get(("restart", dp, variant)), series.get(("direct", dp, variant))
        coarse = rows[("coarse", coarse_dp, variant)]
        out.append(route_record("chain", (dp, variant), levels, coarse, d, last, direct, quantity, tol, per_pair))
    for (stage, dp, variant), d in rows.items():
        if not ladder or stage != "direct" or dp != ladder[-1]:
            continue
        levels = [(rows[("ladder_ic", k, variant)], rows[("ladder", k, variant)]) for k in ladder]
        last, direct = series.get(("ladder", dp, variant)), series.get(("direct", dp, variant))
        coarse = rows[("coarse", coarse_dp, variant)]
        out.append(route_record("ladder", (dp, variant), levels, coarse, d, last, direct, quantity, tol, per_pair))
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


def option_costs(rows, baseline, timing=None):
    """Per dp and variant (direct runs): cost and error relative to the baseline variant's run at
    the same dp - cost as the whole step (cost_s) and as its time stepping alone (stepping_s,
    compilation left out), both from the one run, so as noisy as the machine. With timing (the
    rows of a study's step_timing.tsv, analysis.timing), also the measured ratio of one step's
    time (step_over_baseline, in one process) and the stepping-time ratio it gives with the runs'
    step counts, timed_stepping_over_baseline = step_over_baseline x steps_over_baseline."""
    base = {r["dp"]: r for r in rows if r["stage"] == "direct" and r["variant"] == baseline}
    timed = {(float(t["dp"]), t["variant"]): t for t in timing or []}
    out = []
    for r in rows:
        b = base.get(r["dp"])
        if r["stage"] != "direct" or b is None:
            continue
        o = {
            "variant": r["variant"],
            "dp": r["dp"],
            "cost_s": r["cost_s"],
            "stepping_s": r["stepping_s"],
            "error": r["error"],
            "cost_over_baseline": r["cost_s"] / b["cost_s"],
            "stepping_over_baseline": r["stepping_s"] / b["stepping_s"],
            "error_over_baseline": r["error"] / b["error"] if b["error"] else math.nan,
        }
        if timing is not None:
            t = timed.get((r["dp"], r["variant"]))
            if t is None:
                raise KeyError(f"the step timing has no row for variant {r['variant']} at dp {r['dp']:g}")
            steps = r["steps"] / b["steps"]
            o.update(
                steps_over_baseline=steps,
                step_ms=float(t["step_ms"]),
                step_over_baseline=float(t["step_over_baseline"]),
                timed_stepping_over_baseline=steps * float(t["step_over_baseline"]),
            )
        out.append(o)
    return sorted(out, key=lambda o: (-o["dp"], o["variant"] != baseline))


def read_tsv(path) -> list:
    """The rows (dicts of strings) of a tab-separated table."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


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
            rec.update(benchmark_s=benchmark_seconds(bench), error=math.nan, stepping_s=remap_seconds(run / "state.nc"))
        else:
            record, compared = run_record(run / "state.nc", run / "monitors.nc", bench, ref, window, quantity)
            rec.update(record)
            if compared is not None:
                series[(j.stage, j.dp, j.variant)] = compared
        rec["cost_s"] = rec["benchmark_s"]
        rows[(j.stage, j.dp, j.variant)] = rec
    return rows, series


def write_study(jobs, study: dict, outputs: dict, root="."):
    """The tables and pictures of a study: outputs names the files cost (TSV, one row per step),
    saving (TSV, the chain against the direct run), convergence (TSV, the fitted order and cost
    exponent per variant), options (TSV, each variant's cost and error relative to the first
    variant's, the baseline), accuracy (error against wall time), particles (error against
    particles) and monitors (PNG); a study with a `timing` block also needs outputs["timing"], its
    step_timing.tsv (read). Returns the saving rows."""
    rows, series = study_rows(jobs, study, root)
    quantity = study_quantity(study)
    timing = read_tsv(outputs["timing"]) if study.get("timing") else None
    saving = chain_saving(rows, study["coarse"]["dp"], quantity, series, study["fine"]["tolerance"], study["ladder"], timing)
    fits = convergence_fits(list(rows.values()))
    write_tsv(outputs["cost"], list(rows.values()))
    write_tsv(outputs["saving"], saving)
    write_tsv(outputs["convergence"], fits)
    write_tsv(outputs["options"], option_costs(list(rows.values()), study["variants"][0]["name"], timing))
    machines = sorted({r["machine"] for r in rows.values() if "machine" in r})
    title = f"study {jobs[0].study}: {jobs[0].scene}, reference {study['reference'].get('kind', 'none')}\non {'; '.join(machines)}"
    plots.accuracy_vs_cost(list(rows.values()), saving, fits, outputs["accuracy"], title)
    plots.accuracy_vs_particles(list(rows.values()), fits, outputs["particles"], title)
    series = [(f"{j.stage} dp {j.dp:g} ({j.variant})", Path(fill(RUN, j, root)) / "monitors.nc") for j in jobs if j.stage not in REMAPS]
    ref = study["reference"]
    judged = (
        (ref["value"], f"reference: {quantity} = {ref['value']:g}")
        if ref.get("kind") == "steady_value" and ref.get("quantity") == quantity
        else None
    )
    plots.monitors_over_time(series, quantity, outputs["monitors"], title, judged)
    return saving
