"""Is this tree as fast as a git revision? The throughput cases of bench/throughput.py (DualSPHysics'
CaseDambreakVal2D settings: the 2D dam break and the 3D box, dp 0.02) run alternately with this
tree and with REV (a temporary worktree imported through PYTHONPATH), through the public Run API
only, so that it works across restructurings; prints each tree's particle-steps/s, the median
ratio, and for the cases of the baseline table (bench/README.md) that ratio times the baseline's
ratio to DualSPHysics 5.4's CPU build: this tree against DualSPHysics when REV is the baseline's
code (41bb407 or any later commit as fast).

    python bench/speed_vs.py REV [--case 2d|3d] [--threads 1 2] [--tmax 0.3] [--repeat 3]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

from revision import ROOT, checked_out
from throughput import BASELINE, CASES, DUALSPHYSICS

CHILD = r"""
import json, sys, tempfile
from sphcore.core.jit import set_threads
set_threads(int(sys.argv[3]))
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run
tmax = float(sys.argv[2])
sets = json.loads(sys.argv[4])
sc = load_scene(sys.argv[1], sets + [f"time.tmax={tmax}", f"time.output_interval={tmax / 2}"], 0.02)
with tempfile.TemporaryDirectory() as d:
    print(json.dumps({"rate": Run(sc, d).run().particle_steps_per_s}))
"""


def rate(code, case, threads, tmax):
    """Particle-steps/s of `case` run by the sphcore at `code` with `threads` threads."""
    scene, settings, _ = CASES[case]
    env = dict(os.environ, PYTHONPATH=str(code))
    args = [sys.executable, "-c", CHILD, str(scene), str(tmax), str(threads), json.dumps(settings)]
    r = subprocess.run(args, env=env, capture_output=True, text=True, cwd=code, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])["rate"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare against, e.g. HEAD~1")
    ap.add_argument("--case", choices=sorted(CASES), default="2d")
    ap.add_argument("--threads", type=int, nargs="+", default=[1])
    ap.add_argument("--tmax", type=float, default=None, help="simulated time per run [s] (default 0.3 in 2D, 0.05 in 3D)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per tree (median reported)")
    a = ap.parse_args()
    tmax = a.tmax or (0.3 if a.case == "2d" else 0.05)
    with checked_out(a.rev) as old:
        trees = {f"{a.rev}": old, "this tree": ROOT}
        for code in trees.values():  # compile both, outside the measurements
            rate(code, a.case, 1, 0.002)
        for threads in a.threads:
            rates = {k: [] for k in trees}
            for _ in range(a.repeat):  # alternate, so that the machine's drift hits both alike
                for k, code in trees.items():
                    rates[k].append(rate(code, a.case, threads, tmax))
            print(f"{a.case}, {threads} thread(s), dp 0.02, {tmax} s:")
            for k, v in rates.items():
                print(f"{k:>12}: particle-steps/s {', '.join(f'{x:.3g}' for x in v)}; median {statistics.median(v):.3g}")
            old_rate, new_rate = (statistics.median(v) for v in rates.values())
            line = f"this tree / {a.rev} = {new_rate / old_rate:.3f}"
            key = (a.case, 0.02, threads)
            if key in BASELINE:
                base = BASELINE[key] / DUALSPHYSICS[key]
                line += f"; against DualSPHysics 5.4 CPU {new_rate / old_rate * base:.2f}x (the baseline's {base:.2f}x)"
            print(line)


if __name__ == "__main__":
    main()
