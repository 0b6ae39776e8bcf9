"""Throughput of the 2D dam break with DualSPHysics' CaseDambreakVal2D settings.

1 x 2 column in a 4 x 3 tank, one boundary layer, Verlet, Wendland, coefh 1.0, artificial
viscosity alpha 0.02, Fourtakas DDT delta 0.1, coefsound 20, CFL 0.2, 1 s simulated (shorten
with --tmax). Prints particles, steps, steps/s, particle-steps/s, mean neighbours, pair
interactions/s, peak memory per particle, first-run compile time and cached start-up time,
each case in a fresh process (1 and 2 threads at dp = 0.02, 1 thread at dp = 0.01), and the
ratios to DualSPHysics' own CPU figures on this class of machine (issue 2).

    python bench/throughput.py [--tmax 1.0] [--repeat 3]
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
SCENE = ROOT / "config" / "scenes" / "dambreak_2d.yaml"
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
DUALSPHYSICS = {(0.02, 1): 1.41e6, (0.02, 2): 2.49e6, (0.01, 1): 1.31e6}  # particle-steps/s, issue 2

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
first = make(0.04, 0.002, "warm").run()
ready_s = time.perf_counter() - t0  # imports, scene, particles, compile or cache load, a few steps
try:
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    base_kb, peak = status_kb("VmRSS"), lambda: status_kb("VmHWM")
except OSError:  # no reset available: the process's lifetime peak, compiled code included
    base_kb, peak = 0, lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
run = make(float(sys.argv[3]), tmax, "run")
s = run.run()
mem_kb = peak() - base_kb
st = run.state
stp = run.stepper
arrays = st.nbytes() + sum(a.nbytes for a in [*stp.rates, *stp.cells] if isinstance(a, np.ndarray))
stp.sync()
nb = count_neighbours(run.state.pos, stp.cells, 2 * run.model.h)[: stp.n_active()].mean()
print(json.dumps({"particles": s.particles, "steps": s.steps, "rate": s.particle_steps_per_s,
                  "startup_s": first.startup_s, "ready_s": ready_s, "wall_s": s.wall_s, "neighbours": float(nb),
                  "timers": s.timers, "mem_kb": mem_kb, "array_bytes": arrays}))
"""


def child(dp, threads, tmax, cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run(
            [sys.executable, "-c", CHILD, str(SCENE), str(threads), str(dp), json.dumps(SETTINGS), str(tmax), out],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
    return json.loads(r.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tmax", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=3, help="runs per case (median reported)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as cache:
        cold = child(0.02, 1, 0.001, cache)  # empty numba cache: compiles everything
        warm = child(0.02, 1, 0.001, cache)  # second process: loads from the cache
        for name, r in (("first-run compile (empty cache)", cold), ("cached start-up (second process)", warm)):
            print(f"{name}: first step {r['startup_s']:.2f} s; imports to first steps done {r['ready_s']:.2f} s")
        print(
            f"{'dp':>6} {'thr':>3} {'particles':>9} {'steps':>6} {'steps/s':>8} {'p-steps/s':>10} "
            f"{'neigh':>6} {'pairs/s':>9} {'B/part':>7} {'arrays':>7} {'vs DualSPHysics':>15}"
        )
        for dp, threads in ((0.02, 1), (0.02, 2), (0.01, 1)):
            runs = [child(dp, threads, a.tmax, cache) for _ in range(a.repeat)]
            rate = statistics.median(r["rate"] for r in runs)
            r = runs[0]
            loop_s = r["particles"] * (r["steps"] - 1) / r["rate"]
            peak = statistics.median(r["mem_kb"] for r in runs) * 1024 / r["particles"]
            ratio = rate / DUALSPHYSICS[(dp, threads)]
            print(
                f"{dp:>6} {threads:>3} {r['particles']:>9} {r['steps']:>6} {r['steps'] / loop_s:>8.0f} "
                f"{rate:>10.3g} {r['neighbours']:>6.1f} {rate * r['neighbours']:>9.3g} {peak:>7.0f} "
                f"{r['array_bytes'] / r['particles']:>7.0f} {ratio:>14.2f}x"
            )
            print("       per-term seconds:", {k: round(v, 2) for k, v in r["timers"].items()})
    print(
        "B/part: peak resident memory of building and running the case, above the process after a "
        "warm-up run (compiled code and libraries loaded), per particle; arrays: the solver's own arrays."
    )


if __name__ == "__main__":
    main()
