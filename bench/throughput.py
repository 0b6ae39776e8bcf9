"""Throughput with DualSPHysics' CaseDambreakVal2D settings, in 2D and 3D.

Settings: one boundary layer, Verlet, Wendland, coefh 1.0, artificial viscosity alpha 0.02,
Fourtakas DDT delta 0.1, coefsound 20, CFL 0.2. 2D: a 1 x 2 column in a 4 x 3 tank (1 and 2
threads at dp 0.02, 1 thread at dp 0.01). 3D (--case 3d): a 0.4 x 0.68 x 0.3 column in a
1.6 x 0.68 x 0.6 tank with walls on five faces, dp 0.02 (2.0e4 particles), 1 and 2 threads;
--scaling runs it from 2e4 to about 1e6 particles (dp 0.02 down to 0.0047, a few steps each).
Prints particles, steps, steps/s, particle-steps/s, mean neighbours, pair interactions/s, peak
memory per particle, first-run compile time and cached start-up time, each case in a fresh
process, and the ratios to DualSPHysics 5.4's CPU build measured on the same 2-core machine
(bench/README.md).

    python bench/throughput.py [--case 2d|3d] [--tmax 1.0] [--repeat 3] [--scaling]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SETTINGS = [
    "time.integrator=verlet",
    "geometry[0].layers=1",
    "physics.viscosity.alpha=0.02",
    "physics.density_diffusion.model=fourtakas",
    "physics.density_diffusion.delta=0.1",
    "sph.coefh=1.0",
    "sph.kernel=wendland",
    "fluid.coefsound=20",
    "time.cfl=0.2",
    "output.vtk=false",
]
BOX_3D = [
    "geometry[0].max=[1.6, 0.68, 0.6]",
    "geometry[0].layers=1",
    "geometry[1].max=[0.4, 0.68, 0.3]",
    "domain={min: [-0.1, -0.1, -0.1], max: [1.7, 0.78, 0.8]}",
]
CASES = {  # scene, overrides, (dp, threads) of the table
    "2d": (ROOT / "config" / "scenes" / "dambreak_2d.yaml", SETTINGS, ((0.02, 1), (0.02, 2), (0.01, 1))),
    "3d": (
        ROOT / "config" / "scenes" / "dambreak_3d.yaml",
        [s for s in SETTINGS if not s.startswith("geometry")] + BOX_3D,
        ((0.02, 1), (0.02, 2)),
    ),
}
# DualSPHysics 5.4's CPU build on the same 2-core AMD EPYC machine, particle-steps/s: the median of
# its runs before and after ours (bench/README.md; 2D at dp 0.01 not measured there)
DUALSPHYSICS = {("2d", 0.02, 1): 0.99e6, ("2d", 0.02, 2): 1.905e6, ("3d", 0.02, 1): 2.815e5, ("3d", 0.02, 2): 5.295e5}
# sphcore's own rate in that table (the mean of its runs there), so that a ratio between commits
# measured on another machine (bench/speed_vs.py) carries over: after/before x this / DUALSPHYSICS
BASELINE = {("2d", 0.02, 1): 1.285e6, ("2d", 0.02, 2): 2.275e6, ("3d", 0.02, 1): 3.30e5, ("3d", 0.02, 2): 5.75e5}
SCALING_DP = (0.02, 0.0126, 0.0079, 0.0058, 0.0047)  # 2.0e4, 6.6e4, 2.3e5, 5.3e5 and about 1e6 particles of the 3D box

CHILD = r"""
import json, resource, sys, time
t0 = time.perf_counter()
import numpy as np
from sphcore.core.jit import set_threads
set_threads(int(sys.argv[2]))
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run
from sphcore.core.neighbours import count_neighbours
sets, tmax, out = json.loads(sys.argv[4]), sys.argv[5], sys.argv[6]


def status_kb(key):
    for line in open("/proc/self/status"):
        if line.startswith(key + ":"):
            return int(line.split()[1])


def make(dp, tmax, sub):
    sc = load_scene(sys.argv[1], sets + [f"time.tmax={tmax}", f"time.output_interval={tmax}"], dp=dp)
    return Run(sc, f"{out}/{sub}")


# a short run at the coarsest dp loads every compiled function and library first, so that the
# peak measured next is what the particles cost; then the kernel's peak-RSS mark is reset
first = make(0.04 if "2d" in sys.argv[1] else 0.05, 0.002, "warm").run()
ready_s = time.perf_counter() - t0  # imports, scene, particles, compile or cache load, a few steps
try:
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    base_kb, peak = status_kb("VmRSS"), lambda: status_kb("VmHWM")
except OSError:  # no reset available: the process's lifetime peak, compiled code included
    base_kb, peak = 0, lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t_build = time.perf_counter()
run = make(float(sys.argv[3]), tmax, "run")
build_s = time.perf_counter() - t_build  # the scene's particles, its model and stepper
s = run.run()
mem_kb = peak() - base_kb
st = run.state
stp = run.stepper
arrays = st.nbytes() + sum(a.nbytes for a in [*stp.rates, *stp.cells] if isinstance(a, np.ndarray))
stp.sync()
nb = count_neighbours(run.state.pos, stp.cells, 2 * run.model.h)[: stp.n_active()].mean()
print(json.dumps({"particles": s.particles, "steps": s.steps, "rate": s.particle_steps_per_s,
                  "startup_s": first.startup_s, "ready_s": ready_s, "start_s": build_s + s.startup_s,
                  "wall_s": s.wall_s, "neighbours": float(nb),
                  "timers": s.timers, "mem_kb": mem_kb, "array_bytes": arrays}))
"""


def child(case, dp, threads, tmax, cache_dir):
    scene, settings, _ = CASES[case]
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run(
            [sys.executable, "-c", CHILD, str(scene), str(threads), str(dp), json.dumps(settings), str(tmax), out],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
    return json.loads(r.stdout.strip().splitlines()[-1])


def row(case, dp, threads, runs):
    """One line of the table: the median rate of the runs and the first run's other figures."""
    rate = statistics.median(r["rate"] for r in runs)
    r = runs[0]
    loop_s = r["particles"] * (r["steps"] - 1) / r["rate"]
    peak = statistics.median(r["mem_kb"] for r in runs) * 1024 / r["particles"]
    ds = DUALSPHYSICS.get((case, dp, threads))
    ratio = f"{rate / ds:>14.2f}x" if ds else f"{'-':>15}"
    print(
        f"{dp:>7} {threads:>3} {r['particles']:>9} {r['steps']:>6} {r['steps'] / loop_s:>8.0f} "
        f"{rate:>10.3g} {r['neighbours']:>6.1f} {rate * r['neighbours']:>9.3g} {peak:>7.0f} "
        f"{r['array_bytes'] / r['particles']:>7.0f} {r['start_s']:>7.1f} {ratio}"
    )
    print("        per-term seconds:", {k: round(v, 2) for k, v in r["timers"].items()})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", choices=sorted(CASES), default="2d")
    ap.add_argument("--tmax", type=float, default=None, help="simulated time [s] (default: 1.0 in 2D, 0.1 in 3D)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per case (median reported)")
    ap.add_argument("--scaling", action="store_true", help="3D: particle-steps/s and memory from 2e4 to 1e6 particles")
    a = ap.parse_args()
    case = "3d" if a.scaling else a.case
    tmax = a.tmax or (1.0 if case == "2d" else 0.1)
    with tempfile.TemporaryDirectory() as cache:
        cold = child(case, 0.02, 1, 0.001, cache)  # empty numba cache: compiles everything
        warm = child(case, 0.02, 1, 0.001, cache)  # second process: loads from the cache
        for name, r in (("first-run compile (empty cache)", cold), ("cached start-up (second process)", warm)):
            print(f"{name}: first step {r['startup_s']:.2f} s; imports to first steps done {r['ready_s']:.2f} s")
        print(
            f"{'dp':>7} {'thr':>3} {'particles':>9} {'steps':>6} {'steps/s':>8} {'p-steps/s':>10} "
            f"{'neigh':>6} {'pairs/s':>9} {'B/part':>7} {'arrays':>7} {'start s':>7} {'vs DualSPHysics':>15}"
        )
        if a.scaling:  # a few steps each: the rate per particle, not the flow
            for dp in SCALING_DP:
                row(case, dp, 2, [child(case, dp, 2, min(tmax, 4e-3), cache) for _ in range(a.repeat)])
        else:
            for dp, threads in CASES[case][2]:
                row(case, dp, threads, [child(case, dp, threads, tmax, cache) for _ in range(a.repeat)])
    print(
        "B/part: peak resident memory of building and running the case, above the process after a "
        "warm-up run (compiled code and libraries loaded), per particle; arrays: the solver's own arrays; "
        "start s: building the case's particles, model and stepper, and its first step (code compiled)."
    )


if __name__ == "__main__":
    main()
