"""Does this tree give the validation figures of a git revision? Runs the four cases whose
accuracy a speed-up must keep (the dam-break front, the hydrostatic wall pressure, the Poiseuille
profile, the Taylor-Green decay; the settings of their validation tests) with this tree and with
REV (a temporary worktree, through the command line), reads both runs' files with this tree's
analysis, and prints each figure from both and their relative difference against a bound.

    python bench/accuracy_vs.py REV [--rtol 1e-3] [--threads 2] [--cases front hydrostatic poiseuille taylor_green]

A restructuring that changes the order of sums moves results at rounding level, which a free
surface can grow; 1e-3 is the bound issue 34 sets. Figures are relative to a scale stated per
figure (the front to the column's width, the pressures to rho0 g H, the velocities to their
analytic peak), so that a figure near zero is not divided by itself.
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr
from revision import ROOT, checked_out

sys.path.insert(0, str(ROOT))

from sphcore.analysis.references import martin_moyce_error  # noqa: E402
from sphcore.physics.flows import decay_rate  # noqa: E402

G, H_TANK = 9.81, 0.9
# name: (scene, --set overrides, dp or None for the scene's own); the validation tests' settings
CASES = {
    "front": ("dambreak_2d", ["time.tmax=0.75", "time.output_interval=0.005"], 0.04),
    "hydrostatic": ("hydrostatic_tank_2d", [f"time.tmax={5 * math.sqrt(H_TANK / G)}", "time.output_interval=0.01"], 0.045),
    "poiseuille": ("poiseuille_2d", ["time.output_interval=0.02"], None),
    "taylor_green": ("taylor_green_2d", [], None),
}


def run(code_dir, scene, sets, dp, out, threads):
    """One run of a shipped scene with the sphcore in code_dir, through its command line."""
    cmd = [sys.executable, "-m", "sphcore", "run", str(code_dir / "config" / "scenes" / f"{scene}.yaml"), "--out", str(out)]
    cmd += ["--quiet", "--threads", str(threads), *(["--dp", str(dp)] if dp else [])]
    for s in ["output.vtk=false", *sets]:
        cmd += ["--set", s]
    r = subprocess.run(cmd, env=dict(os.environ, PYTHONPATH=str(code_dir)), capture_output=True, text=True, cwd=code_dir)
    if r.returncode != 0:
        raise RuntimeError(f"{scene} with {code_dir}: {r.stderr.strip()}")


def front(out):
    """The surge front [x/a over t in 0.05..0.75 s, a = 1 m column] and the Martin & Moyce error."""
    with xr.open_dataset(out / "monitors.nc") as mon:
        t, x = mon.time.values, mon.front.values
    grid = np.linspace(0.05, 0.75, 15)
    figures = {f"front x/a at t = {tk:.2f} s": (float(np.interp(tk, t, x)), 1.0) for tk in grid[::7]}
    figures["Martin & Moyce largest error of x/a"] = (martin_moyce_error(t, x), 1.0)
    figures["front x/a, largest difference over 0.05..0.75 s"] = (np.interp(grid, t, x), 1.0)
    return figures


def hydrostatic(out):
    """Mean gauge pressures over the last 0.3 s [Pa], against rho0 g H."""
    with xr.open_dataset(out / "monitors.nc") as mon:
        late = mon.time.values > mon.time.values[-1] - 0.3
        scale = 1000.0 * G * H_TANK
        return {f"{g} (last 0.3 s mean) [Pa]": (float(mon[g].values[late].mean()), scale) for g in ("p_mid", "p_bottom")}


def poiseuille(out):
    """The fluid's velocity profile u(y) by rows at tau = 0.2 and at the end, against u_max."""
    L, umax, dp = 1e-3, 1.25e-5, 2.5e-5  # poiseuille_2d.yaml: plates L apart, u_max = F L^2/(8 nu), its dp
    figures = {}
    with xr.open_dataset(out / "state.nc") as st:
        fluid = st.kind.values == 0
        for name, k in (("0.2 s", int(np.argmin(abs(st.time.values - 0.2)))), ("the end", -1)):
            y, u = st.pos.values[k, fluid, 1], st.vel.values[k, fluid, 0]
            rows = np.round(y / dp - 0.5).astype(int)
            profile = np.array([u[rows == r].mean() for r in range(round(L / dp))])
            figures[f"u(y) by rows at {name} [m/s]"] = (profile, umax)
    return figures


def taylor_green(out):
    """max|u| [m/s] and the kinetic energy over KE(0) over t, and their errors against exp(bt)."""
    with xr.open_dataset(out / "monitors.nc") as mon:
        t, u, ke = mon.time.values, mon.max_speed.values, mon.kinetic_energy.values
    b = decay_rate(0.01, 1.0)
    return {
        "max|u|(t) [m/s]": (u, 1.0),
        "KE(t) / KE(0)": (ke / ke[0], 1.0),
        "largest max|u| error against exp(bt)": (float(np.abs(u / np.exp(b * t) - 1).max()), 1.0),
        "largest KE error against exp(2bt)": (float(np.abs(ke / ke[0] / np.exp(2 * b * t) - 1).max()), 1.0),
    }


FIGURES = {"front": front, "hydrostatic": hydrostatic, "poiseuille": poiseuille, "taylor_green": taylor_green}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare against, e.g. the commit before a speed-up")
    ap.add_argument("--rtol", type=float, default=1e-3, help="the bound on |this - REV| / scale")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    args = ap.parse_args()
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp, checked_out(args.rev) as old:
        tmp = Path(tmp)
        for case in args.cases:
            scene, sets, dp = CASES[case]
            got = {}
            for name, code in (("this tree", ROOT), (args.rev, old)):
                run(code, scene, sets, dp, tmp / name / case, args.threads)
                got[name] = FIGURES[case](tmp / name / case)
            print(f"{case} ({scene}{f', dp {dp}' if dp else ''}):")
            for fig, (new, scale) in got["this tree"].items():
                ref = got[args.rev][fig][0]
                diff = float(np.max(np.abs(np.asarray(new) - np.asarray(ref)))) / scale
                worst = max(worst, diff)
                shown = (lambda v: f"{v:.6g}") if np.ndim(new) == 0 else (lambda v: f"({np.size(v)} values)")
                print(
                    f"  {fig:52s} {args.rev} {shown(ref):>14s}  this {shown(new):>14s}  "
                    f"difference {diff:.2e} of {scale:g}  {'ok' if diff <= args.rtol else 'ABOVE ' + format(args.rtol, 'g')}"
                )
    print(f"largest relative difference {worst:.2e} (bound {args.rtol:g})")
    return 0 if worst <= args.rtol else 1


if __name__ == "__main__":
    sys.exit(main())
