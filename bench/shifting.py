"""What shifting costs and what it buys (issue 14).

Cost: the wall time of a step with each shifting model against the same run without it, on the
2D dam break (DualSPHysics' CaseDambreakVal2D settings, a free-surface flow) and the periodic
Taylor-Green vortex (an internal flow), in one process, the models alternated over `--repeat`
rounds of `--steps` steps each (after one compiling round); medians and ratios to `none`, and
the shifting timer's share of a step.
Accuracy: the Taylor-Green vortex (config/scenes/taylor_green_2d.yaml, Re = 100, L/dp = 50,
t U/L = 0..2) with each model: the largest errors of max|u| and of the kinetic energy against
the analytic decay, and the spread of the nearest-neighbour distance at the end.

    python bench/shifting.py [--steps 300] [--repeat 5] [--no-accuracy | --no-cost] [--runs TEXT]
"""

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sphcore.analysis.disorder import spread  # noqa: E402
from sphcore.config.scene import load_scene  # noqa: E402
from sphcore.physics.flows import decay_rate  # noqa: E402
from sphcore.run.loop import Run  # noqa: E402

DEFAULTS = ["physics.shifting.coefficient=null", "physics.shifting.free_surface_threshold=null"]  # each model's own
FICKIAN, ADVANCED = ["physics.shifting.model=fickian", *DEFAULTS], ["physics.shifting.model=advanced", *DEFAULTS]
MODELS = {
    "none": ["physics.shifting.model=none"],
    "fickian": FICKIAN,
    "advanced": ADVANCED,
    "fickian+volume": [*FICKIAN, "physics.shifting.correction=volume"],
    "fickian+hold": [*FICKIAN, "physics.shifting.hold_volume=true"],
    "advanced+ale": [*ADVANCED, "physics.shifting.ale=true"],
}
CASES = {
    "dambreak_2d dp 0.01": ("dambreak_2d.yaml", 0.01, ["time.integrator=verlet", "geometry[0].layers=1", "physics.viscosity.alpha=0.02"]),
    "taylor_green_2d dp 0.01": ("taylor_green_2d.yaml", 0.01, []),
}
# the Taylor-Green runs of the accuracy table: the shipped scene, and each model as a user would set it
TG_RUNS = {
    "none": ["physics.shifting.model=none"],
    "fickian (A = -2)": MODELS["fickian"][:2] + ["physics.shifting.free_surface_threshold=0"],
    "fickian (A = -20)": MODELS["fickian"][:1] + ["physics.shifting.coefficient=-20", "physics.shifting.free_surface_threshold=0"],
    "advanced (A = -0.01)": MODELS["advanced"][:2] + ["physics.shifting.free_surface_threshold=0"],
    "advanced (A = -0.4), the scene": [],
    "advanced (A = -0.4) + ALE": ["physics.shifting.ale=true"],
    "advanced (A = -0.4) + Taylor": ["physics.shifting.correction=taylor"],
    "advanced (A = -0.4) + volume": ["physics.shifting.correction=volume"],
    "advanced (A = -0.4) + hold": ["physics.shifting.hold_volume=true"],
    "fickian (A = -20) + hold": [
        *MODELS["fickian"][:1],
        "physics.shifting.coefficient=-20",
        "physics.shifting.free_surface_threshold=0",
        "physics.shifting.hold_volume=true",
    ],
}


def cost(steps, repeat, out):
    for case, (scene, dp, sets) in CASES.items():
        runs = {}
        for m, over in MODELS.items():
            sc = load_scene(ROOT / "config" / "scenes" / scene, ["output.vtk=false", *sets, *over], dp=dp)
            runs[m] = Run(sc, Path(out) / f"{scene}-{m}")
        per_step = {m: [] for m in MODELS}
        share = {m: [] for m in MODELS}
        for k in range(repeat + 1):
            for m, run in runs.items():
                st = run.stepper
                st.timing = True
                st.timers.clear()
                t0 = time.perf_counter()
                for _ in range(steps):
                    st.advance()
                wall = time.perf_counter() - t0
                if k:  # the first round compiles
                    per_step[m].append(wall / steps)
                    share[m].append(st.timers.get("shifting", 0.0) / wall)
        base = statistics.median(per_step["none"])
        n = len(runs["none"].state)
        print(f"\n{case}: {n} particles, {steps} steps x {repeat} rounds (medians)")
        for m in MODELS:
            med = statistics.median(per_step[m])
            print(
                f"  {m:14s} {med * 1e3:8.3f} ms/step  x{med / base:5.3f} of none   "
                f"(+{100 * (med / base - 1):5.1f}%; shifting timer {100 * statistics.median(share[m]):4.1f}% of a step)"
            )


def accuracy(out, runs=None):
    b = decay_rate(0.01, 1.0)
    print("\nTaylor-Green vortex, Re 100, L/dp 50, t U/L = 0..2 (errors: largest over the outputs)")
    for k, (name, over) in enumerate(TG_RUNS.items()):
        if runs and runs not in name:
            continue
        sc = load_scene(ROOT / "config" / "scenes" / "taylor_green_2d.yaml", ["output.vtk=false", *over])
        d = Path(out) / f"tg-{k}"
        run = Run(sc, d)
        t0 = time.perf_counter()
        run.run()
        wall = time.perf_counter() - t0
        mon = xr.open_dataset(d / "monitors.nc")
        t = mon.time.values
        eu = np.abs(mon.max_speed.values / np.exp(b * t) - 1).max()
        ek = np.abs(mon.kinetic_energy.values / mon.kinetic_energy.values[0] / np.exp(2 * b * t) - 1).max()
        st = run.state
        near, _, _ = spread(run.model, st.pos, st.rho, st.mass, st.kind)
        print(
            f"  {name:32s} max|u| error {100 * eu:6.2f}%  KE error {100 * ek:6.2f}%  "
            f"nearest-neighbour spread {near.std():.3f} dp (closest {near.min():.2f} dp)  {wall:5.1f} s"
        )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-accuracy", action="store_true")
    ap.add_argument("--no-cost", action="store_true")
    ap.add_argument("--runs", help="only the Taylor-Green runs whose name contains this text")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as out:
        if not a.no_cost:
            cost(a.steps, a.repeat, out)
        if not a.no_accuracy:
            accuracy(out, a.runs)


if __name__ == "__main__":
    main()
