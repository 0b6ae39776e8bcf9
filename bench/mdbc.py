"""Cost of mDBC walls against DBC on the same case: the 2D dam break (1 x 2 column, 4 x 3 tank,
dp = 0.02, walls of ceil(2h/dp) layers, CaseDambreakVal2D physics), each boundary set-up in a
fresh process with a shared, warm numba cache. Prints particle-steps/s, wall time per step and
its ratio to DBC (median of --repeat runs, interleaved), and the share of the ghost-node update.

    python bench/mdbc.py [--tmax 0.5] [--repeat 3] [--threads 1] [--integrator verlet]

--integrator verlet runs CaseDambreakVal2D's own integrator (bench/throughput.py's), where the
ghost-node update runs once a step; the scene's symplectic one runs it in predictor and corrector.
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
    "physics.viscosity.alpha=0.02",
    "physics.density_diffusion.model=fourtakas",
    "sph.coefh=1.0",
    "fluid.coefsound=20",
    "time.cfl=0.2",
    "output.vtk=false",
]
CASES = {
    "dbc": [],
    "mdbc slip 1": ["boundary.default.method=mdbc", "boundary.default.slip=1"],
    "mdbc slip 2": ["boundary.default.method=mdbc", "boundary.default.slip=2"],
    "mdbc slip 3": ["boundary.default.method=mdbc", "boundary.default.slip=3"],
    "mdbc slip 11": ["boundary.default.method=mdbc", "boundary.default.slip=11"],
    "mdbc slip 2 + nopen": ["boundary.default.method=mdbc", "boundary.default.slip=2", "boundary.default.no_penetration=true"],
}

CHILD = r"""
import json, sys
from sphcore.core.jit import set_threads
set_threads(int(sys.argv[2]))
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run
sc = load_scene(sys.argv[1], json.loads(sys.argv[3]) + [f"time.tmax={sys.argv[4]}", f"time.output_interval={sys.argv[4]}"],
                dp=0.02)
s = Run(sc, sys.argv[5]).run()
print(json.dumps({"particles": s.particles, "steps": s.steps, "rate": s.particle_steps_per_s, "timers": s.timers}))
"""


def child(sets, threads, tmax, cache):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run(
            [sys.executable, "-c", CHILD, str(SCENE), str(threads), json.dumps(sets), str(tmax), out],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
    return json.loads(r.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tmax", type=float, default=0.5)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--integrator", choices=["symplectic", "verlet"], default="symplectic")
    a = ap.parse_args()
    settings = SETTINGS + [f"time.integrator={a.integrator}"]
    with tempfile.TemporaryDirectory() as cache:
        for sets in CASES.values():  # compile every variant once, outside the measurements
            child(settings + sets, a.threads, 0.001, cache)
        print(f"dam break dp = 0.02, {a.integrator}, {a.tmax} s simulated, {a.threads} thread(s), median of {a.repeat}")
        print(f"{'walls':>20} {'particles':>9} {'steps':>6} {'p-steps/s':>10} {'ms/step':>8} {'vs DBC':>7} {'ghost %':>8}")
        # the repeats interleaved (every case, then again): a slow spell of a shared machine then
        # weighs on every case alike, not on the ratios
        measured = {name: [] for name in CASES}
        for _ in range(a.repeat):
            for name, sets in CASES.items():
                measured[name].append(child(settings + sets, a.threads, a.tmax, cache))
        base = None
        for name, runs in measured.items():
            rate = statistics.median(r["rate"] for r in runs)
            r = runs[0]
            ms = 1e3 * r["particles"] / rate
            base = base or ms
            share = statistics.median(100 * q["timers"].get("mdbc", 0.0) / sum(q["timers"].values()) for q in runs)
            print(f"{name:>20} {r['particles']:>9} {r['steps']:>6} {rate:>10.3g} {ms:>8.3f} {ms / base:>6.2f}x {share:>7.1f}%")


if __name__ == "__main__":
    main()
