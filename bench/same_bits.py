"""Do two versions of sphcore give the same bits? Runs every shipped scene briefly with this
tree and with a git revision (checked out into a temporary worktree and imported from there),
at the same threads, and compares every variable of state.nc and monitors.nc bit for bit.

    python bench/same_bits.py REV [--tmax 0.02] [--dp-scale 2.5] [--threads 2] [--scenes NAME ...]

For a restructuring that must not change results (compare against the commit before it).
Prints one line per scene: identical, or the variables that differ and by how much. For the
scenes in CHAIN it also compares `sphcore init-from` at 0.8 times the run's dp (from the same
source run) and a run restarted from that initial state.
"""

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr
from revision import ROOT, checked_out


def run(code_dir, scene, out, args, dp):
    """A short run of scene at dp with the code in code_dir, through the command line (which
    stays the same when modules move)."""
    env = dict(os.environ, PYTHONPATH=str(code_dir))
    sets = ["output.vtk=false", f"time.tmax={args.tmax}", f"time.output_interval={args.tmax / 2}"]
    cmd = ["run", str(scene), "--out", str(out), "--quiet", "--threads", str(args.threads), "--dp", str(dp)]
    r = subprocess.run(
        [sys.executable, "-m", "sphcore", *cmd, *[a for s in sets for a in ("--set", s)]],
        env=env,
        capture_output=True,
        text=True,
        cwd=code_dir,
    )
    if r.returncode != 0:
        raise RuntimeError(f"{scene.name} with {code_dir}: {r.stderr.strip().splitlines()[-1]}")


CHAIN = ("dambreak_2d", "sloshing_2d")  # a free surface; moving walls (the clock carried over)


def chain(code_dir, scene, src, out, args, dp):
    """init-from the state file src at dp, then a short run from it, with the code in code_dir."""
    env = dict(os.environ, PYTHONPATH=str(code_dir))
    common = ["--dp", str(dp), "--set", "output.vtk=false", "--threads", str(args.threads)]
    for cmd in (
        ["init-from", str(src), "--scene", str(scene), "--out", str(out / "ic" / "state.nc"), "--no-picture", *common],
        [
            "run",
            str(scene),
            "--out",
            str(out / "restart"),
            "--initial",
            str(out / "ic" / "state.nc"),
            "--quiet",
            "--set",
            f"time.duration={args.tmax}",
            "--set",
            f"time.output_interval={args.tmax / 2}",
            *common,
        ],
    ):
        r = subprocess.run([sys.executable, "-m", "sphcore", *cmd], env=env, capture_output=True, text=True, cwd=code_dir)
        if r.returncode != 0:
            raise RuntimeError(f"{scene.name} {cmd[0]} with {code_dir}: {r.stderr.strip()}")


def differences(a, b):
    """Variables of two netCDF files that differ, with the largest absolute difference."""
    out = []
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        for v in sorted(set(x.data_vars) | set(y.data_vars)):
            if v not in x or v not in y:
                out.append(f"{v} (only in one)")
            elif x[v].shape != y[v].shape:
                out.append(f"{v} (shape {x[v].shape} vs {y[v].shape})")
            elif not np.array_equal(x[v].values, y[v].values, equal_nan=True):
                d = np.nanmax(np.abs(x[v].values.astype(float) - y[v].values.astype(float)))
                out.append(f"{v} (max diff {d:.3g})")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare against, e.g. HEAD~1")
    ap.add_argument("--tmax", type=float, default=0.02, help="simulated time per scene [s]")
    ap.add_argument(
        "--dp-scale", type=float, default=2.5, help="run each scene at this times its dp (or at its own dp where that is refused)"
    )
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--scenes", nargs="+", metavar="NAME", help="only these shipped scenes (default: all)")
    args = ap.parse_args()
    import yaml

    with tempfile.TemporaryDirectory() as tmp, checked_out(args.rev) as old:
        tmp = Path(tmp)
        same = 0
        scenes = sorted((ROOT / "config" / "scenes").glob("*.yaml"))
        if args.scenes:
            unknown = set(args.scenes) - {s.stem for s in scenes}
            if unknown:
                ap.error(f"no shipped scene {', '.join(sorted(unknown))}")
            scenes = [s for s in scenes if s.stem in args.scenes]
        new_scenes = [s.stem for s in scenes if not (old / "config" / "scenes" / s.name).exists()]
        if new_scenes:
            print(f"not in {args.rev} (skipped): {', '.join(new_scenes)}")
        scenes = [s for s in scenes if s.stem not in new_scenes]
        for scene in scenes:
            dp0 = float(yaml.safe_load(scene.read_text(encoding="utf-8"))["dp"])
            for dp in (args.dp_scale * dp0, dp0):  # the scene's own dp where the coarser one is refused
                try:
                    for name, code in (("new", ROOT), ("old", old)):
                        run(code, scene, tmp / name / scene.stem, args, dp)
                    break
                except RuntimeError as e:
                    error = e
            else:
                print(f"{scene.stem:28s} not compared: {error}")
                continue
            files = ["state.nc", "monitors.nc"]
            if scene.stem in CHAIN:
                src = tmp / "new" / scene.stem / "state.nc"
                for name, code in (("new", ROOT), ("old", old)):
                    chain(code, scene, src, tmp / name / f"{scene.stem}_chain", args, 0.8 * dp)
                files += [f"../{scene.stem}_chain/{s}/{f}" for s in ("ic", "restart") for f in files]
            diff = [f"{f}: {d}" for f in files for d in differences(tmp / "new" / scene.stem / f, tmp / "old" / scene.stem / f)]
            same += not diff
            print(f"{scene.stem:28s} " + ("identical" if not diff else "DIFFERS " + "; ".join(diff)))
        print(f"{same} of {len(scenes)} scenes bit-identical to {args.rev}")


if __name__ == "__main__":
    main()
