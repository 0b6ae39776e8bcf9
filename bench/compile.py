"""How long does a new combination of terms take to compile? Each case runs a shipped scene
briefly in a fresh process with an empty numba cache (compiling every function it needs), then,
in the same process, the scene with one term changed: what numba compiles for that second run
is the price of a new combination (issue 34's target: under 10 s). Prints, per case, the seconds
of each function compiled, wall and CPU (the process's own: on a shared machine the wall time
also holds what other processes took), medians over the repeats; with REV, alternated with that
revision's code (a temporary worktree), as bench/speed_vs.py does.

    python bench/compile.py [REV] [--cases dambreak-cubic dambreak-laminar mdbc-tensile] [--repeat 3]
"""

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile

from revision import ROOT, checked_out

# case: (scene, the new combination's settings), at the scene's own dp
CASES = {
    # a new kernel: the pair loop (the other passes take the kernel's form at run time)
    "dambreak-cubic": ("dambreak_2d", ["sph.kernel=cubic"]),
    # a new viscosity: the pair loop only
    "dambreak-laminar": ("dambreak_2d", ["physics.viscosity.model=laminar"]),
    # mDBC (slips 2 and 3), laminar viscosity, a new kernel with the tensile correction: the pair
    # loop (the wall update and the Shepard sums too before they took core.kernels.AnyKernel)
    "mdbc-tensile": ("channel_cylinder_2d", ["sph.kernel=cubic", "sph.tensile_correction=true"]),
}
# the child: the public Run API only, so that it runs any revision's code; numba's compile
# events, outermost only (a function compiled inside another's compile counts once, there)
CHILD = r"""
import json, sys, tempfile, time
from numba.core import event
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run

class Clock(event.Listener):
    def __init__(self):
        self.depth, self.seconds = 0, {}
    def on_start(self, ev):
        if self.depth == 0:
            self.began, self.name = (time.perf_counter(), time.process_time()), ev.data["dispatcher"].py_func.__qualname__
        self.depth += 1
    def on_end(self, ev):
        self.depth -= 1
        if self.depth == 0:
            wall, cpu = self.seconds.get(self.name, (0.0, 0.0))
            self.seconds[self.name] = (wall + time.perf_counter() - self.began[0], cpu + time.process_time() - self.began[1])

scene, new = sys.argv[1], json.loads(sys.argv[2])
brief = ["output.vtk=false", "time.tmax=0.002", "time.output_interval=0.002"]
with tempfile.TemporaryDirectory() as d:
    Run(load_scene(scene, brief), f"{d}/first").run()
    clock = Clock()
    with event.install_listener("numba:compile", clock):
        Run(load_scene(scene, brief + new), f"{d}/second").run()
print(json.dumps(clock.seconds))
"""


def compile_seconds(code, case):
    """{function: (wall s, CPU s)} that the new combination of `case` compiles with the sphcore
    at `code`, from an empty numba cache."""
    scene, new = CASES[case]
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, PYTHONPATH=str(code), NUMBA_CACHE_DIR=cache)
        args = [sys.executable, "-c", CHILD, str(code / "config" / "scenes" / f"{scene}.yaml"), json.dumps(new)]
        r = subprocess.run(args, env=env, capture_output=True, text=True, cwd=code, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def report(runs):
    """One line per function (the largest first) and the total: medians of wall and CPU seconds."""
    names = sorted({f for r in runs for f in r}, key=lambda f: -statistics.median(r.get(f, (0, 0))[1] for r in runs))
    for f in [*names, None]:
        wall = [sum(w for w, _ in r.values()) if f is None else r.get(f, (0, 0))[0] for r in runs]
        cpu = [sum(c for _, c in r.values()) if f is None else r.get(f, (0, 0))[1] for r in runs]
        print(
            f"  {f or 'all':24s} wall {statistics.median(wall):6.2f} s  CPU {statistics.median(cpu):6.2f} s"
            f"  (CPU {', '.join(f'{c:.2f}' for c in cpu)})"
        )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", nargs="?", help="a git revision to compare against, e.g. HEAD~1")
    ap.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    ap.add_argument("--repeat", type=int, default=3, help="measurements per tree and case (medians reported)")
    a = ap.parse_args()
    with checked_out(a.rev) if a.rev else contextlib.nullcontext() as old:
        trees = {"this tree": ROOT, **({a.rev: old} if a.rev else {})}
        for case in a.cases:
            runs = {k: [] for k in trees}
            for _ in range(a.repeat):  # alternate, so that the machine's drift hits both alike
                for k, code in trees.items():
                    runs[k].append(compile_seconds(code, case))
            scene, new = CASES[case]
            print(f"{case}: {scene} with {' '.join(new)}, compiled after a first run of the scene")
            for k, r in runs.items():
                print(f" {k}:")
                report(r)


if __name__ == "__main__":
    main()
