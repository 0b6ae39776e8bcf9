"""Is this tree as fast as a git revision? The throughput case of bench/throughput.py (2D dam break,
dp 0.02, Verlet, one wall layer, alpha 0.02, coefh 1.0, 1 thread) run alternately with this tree
and with REV (a temporary worktree imported through PYTHONPATH), through the public Run API only,
so that it works across restructurings; prints each tree's particle-steps/s and the median ratio.

    python bench/speed_vs.py REV [--tmax 0.3] [--repeat 3]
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
CHILD = r"""
import json, sys, tempfile
from sphcore.core.jit import set_threads
set_threads(1)
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run
tmax = float(sys.argv[2])
sc = load_scene(sys.argv[1], ["output.vtk=false", f"time.tmax={tmax}", f"time.output_interval={tmax / 2}",
                              "time.integrator=verlet", "geometry[0].layers=1", "physics.viscosity.alpha=0.02",
                              "sph.coefh=1.0"], 0.02)
with tempfile.TemporaryDirectory() as d:
    print(json.dumps({"rate": Run(sc, d).run().particle_steps_per_s}))
"""


def rate(code, tmax):
    env = dict(os.environ, PYTHONPATH=str(code))
    scene = ROOT / "config" / "scenes" / "dambreak_2d.yaml"
    r = subprocess.run([sys.executable, "-c", CHILD, str(scene), str(tmax)], env=env, capture_output=True, text=True,
                       cwd=code, check=True)  # fmt: skip
    return json.loads(r.stdout.strip().splitlines()[-1])["rate"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare against, e.g. HEAD~1")
    ap.add_argument("--tmax", type=float, default=0.3, help="simulated time per run [s]")
    ap.add_argument("--repeat", type=int, default=3, help="runs per tree (median reported)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        old = Path(tmp) / "old"
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(old), a.rev], cwd=ROOT, check=True)
        try:
            trees = {f"{a.rev}": old, "this tree": ROOT}
            for code in trees.values():  # compile both, outside the measurements
                rate(code, 0.002)
            rates = {k: [] for k in trees}
            for _ in range(a.repeat):  # alternate, so that the machine's drift hits both alike
                for k, code in trees.items():
                    rates[k].append(rate(code, a.tmax))
            for k, v in rates.items():
                print(f"{k:>12}: particle-steps/s {', '.join(f'{x:.3g}' for x in v)}; median {statistics.median(v):.3g}")
            old_rate, new_rate = (statistics.median(v) for v in rates.values())
            print(f"this tree / {a.rev} = {new_rate / old_rate:.3f}")
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(old)], cwd=ROOT)


if __name__ == "__main__":
    main()
