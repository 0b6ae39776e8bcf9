"""The references a study's error is measured against: the tables shipped in sphcore/data (with
their sources) and, per `reference.kind`, the measure of one run (sphcore.analysis.errors)."""

import math
from functools import lru_cache
from importlib import resources

import numpy as np

from sphcore.analysis import errors
from sphcore.core.codes import ACTIVE, FLUID

G = 9.81


def _table(name):
    """A reference table shipped in sphcore/data (comment lines start with #; sources in its
    README): its header list, the rows as strings split on commas, and the rows as numbers (NaN
    where empty or text). A missing table is an error, never a skip."""
    path = resources.files("sphcore").joinpath(f"data/{name}")
    if not path.is_file():
        raise FileNotFoundError(f"reference table sphcore/data/{name} is missing (sources in sphcore/data/README.md)")
    lines = [r for r in path.read_text(encoding="utf-8").splitlines() if r.strip() and not r.startswith("#")]
    return lines[0].split(","), [r.split(",") for r in lines[1:]], np.genfromtxt(lines[1:], delimiter=",", ndmin=2)


def columns(name) -> dict:
    """A reference table shipped in sphcore/data as a dict of its columns (arrays; NaN where a
    cell is text)."""
    head, _, data = _table(name)
    return {k: data[:, i] for i, k in enumerate(head)}


def martin_moyce():
    """Martin & Moyce (1952) surge front, n^2 = 2: (T = t sqrt(2g/a), Z = x/a)."""
    data = _table("martin_moyce_front.csv")[2]
    return data[:, 0], data[:, 1]


@lru_cache(maxsize=1)  # read once per process, not once per run of a study (callers only read it)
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


def martin_moyce_error(t, front, a=1.0, x0=0.0, max_shift=0.2):
    """Largest relative error of the front Z = (x - x0)/a against Martin & Moyce over 1.5 < T < 3,
    for the best time shift in [0, max_shift] (SPH has no gate and leads the experiment)."""
    T_ref, Z_ref = martin_moyce()
    T = np.asarray(t) * math.sqrt(2 * G / a)
    Z = (np.asarray(front) - x0) / a
    sel = (T_ref > 1.5) & (T_ref < 3.0) & (T_ref < T.max())
    if not sel.any():
        return math.nan
    return min(float(np.max(abs(np.interp(T_ref[sel] - s, T, Z) / Z_ref[sel] - 1))) for s in np.linspace(0.0, max_shift, 21))


def martin_moyce_front(ref, st, mon):
    """error: the front's largest relative error against Martin & Moyce (martin_moyce_error)."""
    return {"error": martin_moyce_error(mon.time.values, mon.front.values) if "front" in mon else math.nan}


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


def sloshing(ref, st, mon):
    """The free oscillation of a 2D tank of length L and depth H: the period of the active fluid's
    centre of mass x (median between upward crossings over the snapshots, errors.oscillation_period)
    against linear theory's mode 1 (errors.sloshing_period); error: |T / T1 - 1|."""
    inside = (st.kind.values == FLUID) & (st.status.values == ACTIVE)  # per snapshot
    x = np.nanmean(np.where(inside, st.pos.values[..., 0], np.nan), axis=1)
    T, T1 = errors.oscillation_period(st.time.values, x), errors.sloshing_period(ref["L"], ref["H"])
    return {"period_s": T, "period_error": T / T1 - 1, "error": abs(T / T1 - 1)}


# reference kinds measured by sphcore.analysis.errors: kind -> f(reference, state, monitors) -> columns
MEASURES = {
    "martin_moyce_front": martin_moyce_front,
    "startup_profile": startup_profile,
    "hydrostatic": hydrostatic,
    "dambreak_colagrossi": dambreak_colagrossi,
    "sloshing": sloshing,
}
