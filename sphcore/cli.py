"""Command line: `sphcore run | init-from | normals | info` (one command per workflow step)."""

import argparse
import math
import sys
from pathlib import Path

from sphcore.config.scene import SceneError
from sphcore.core.codes import FLUID
from sphcore.core.jit import CompileClock, set_threads
from sphcore.gpu.device import DEVICES, GpuUnavailable
from sphcore.io.lock import RunLocked, refuse_if_locked
from sphcore.io.netcdf import StateFileError

ERRORS = (SceneError, StateFileError, RunLocked, GpuUnavailable)  # bad input or no GPU: one line, exit status 2


def positive_int(text):
    """argparse type: a whole number >= 1."""
    try:
        v = int(text)
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return v


def finite_float(text):
    """argparse type: a finite number (not NaN or infinite)."""
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def fraction(text):
    """argparse type: a number from 0 to 1."""
    v = finite_float(text)
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a number from 0 to 1, got {text!r}")
    return v


def _not_a_directory(path, option):
    """A one-line refusal when `path` (a directory to write into) or one of its parents is an
    existing file; None when it can be made."""
    for p in (Path(path), *Path(path).parents):
        if p.exists():
            return None if p.is_dir() else f"{option} {path}: {p} is a file, not a directory"
    return None


def _fail(e) -> int:
    print(f"error: {e}", file=sys.stderr)
    return 2


def _common_scene_args(p):
    p.add_argument("--dp", type=finite_float, help="particle spacing [m] (overrides the scene's dp)")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scene value, e.g. --set time.tmax=2 (repeatable)",
    )


def cmd_run(a):
    from sphcore.config.scene import load_scene
    from sphcore.run.loop import Interrupted, Run

    threads = set_threads(a.threads)
    try:
        if a.resume:
            refuse_if_locked(a.resume)
            run = Run.resume(a.resume, a.overrides, progress=not a.quiet, device=a.device)
            out = Path(a.resume)
        else:
            if not a.scene or not a.out:
                print("sphcore run: give SCENE and --out DIR (or --resume DIR)", file=sys.stderr)
                return 2
            out = Path(a.out)
            if (why := _not_a_directory(out, "--out")) is not None:
                return _fail(why)
            refuse_if_locked(out)
            scene = load_scene(a.scene, a.overrides, a.dp)
            if (out / "state.nc").exists() and not a.force:
                print(
                    f"sphcore run: {out / 'state.nc'} exists; use --force to overwrite it or --resume {out} to extend it", file=sys.stderr
                )
                return 2
            if a.initial:
                run = Run.from_initial(scene, a.initial, out, progress=not a.quiet, time_origin=a.time_origin, device=a.device)
            else:
                run = Run(scene, out, progress=not a.quiet, device=a.device)
        m = run.model
        print(
            f"scene {m.scene.name}: {len(run.state)} particles, dp = {m.dp:g} m, h = {m.h:.4g} m, "
            f"c0 = {m.c0:.4g} m/s, terms: {m.term_names()}, "
            + (f"{threads} thread(s)" if a.device == "cpu" else f"on {run.stepper.device}")
        )
        summary = run.run()
    except ERRORS as e:
        return _fail(e)
    except Interrupted as e:
        print(f"interrupted: {e}", file=sys.stderr)
        return 130
    print(summary.text())
    print(f"wrote {out / 'state.nc'}, {out / 'monitors.nc'}" + (f", {out / 'vtk/particles.pvd'}" if run.files.vtk else ""))
    return 0


def cmd_init_from(a):
    from sphcore.config.scene import load_scene
    from sphcore.remap.init_from import remap, write_initial_state
    from sphcore.remap.source import read_source

    set_threads(a.threads)
    out = Path(a.out)
    if out.suffix != ".nc":
        print(f"sphcore init-from: --out names the state file to write (…/state.nc), got {out}", file=sys.stderr)
        return 2
    if (why := _not_a_directory(out.parent, "--out")) is not None:
        return _fail(why)
    if out.exists() and not a.force:
        print(f"sphcore init-from: {out} exists; use --force to overwrite it", file=sys.stderr)
        return 2
    try:
        scene = load_scene(a.scene, a.overrides, a.dp)
        with CompileClock() as clock:
            src = read_source(a.source, a.time, a.field or ())
            ic = remap(src, scene, a.mkfluid, a.kc_limit)
            write_initial_state(ic, scene, out, picture=not a.no_picture, clock=clock)
    except ERRORS as e:
        return _fail(e)
    r = ic.report
    print(
        f"initial state from {a.source} at t = {r['source_time']:g} s, dp {r['dp_prev']:g} -> {r['dp_new']:g} m (ratio {r['dp_ratio']:g})"
    )
    print(
        f"  fluid: {r['fluid_created']} created, {r['removed_above_surface']} removed above the previous surface, "
        f"{r['fluid']} kept; {r['boundary']} boundary particles"
    )
    print(f"  hydrostatic fallback (kernel sum < {a.kc_limit:g}): {r['hydrostatic_fallback']} particles")
    print(
        f"  fluid volume {r['volume_new']:.6g} vs previous {r['volume_prev']:.6g} "
        f"({r['volume_new'] / r['volume_prev'] - 1:+.2%}); mass {r['mass_new']:.6g} vs {r['mass_prev']:.6g} kg "
        f"({r['mass_new'] / r['mass_prev'] - 1:+.2%})"
    )
    print(f"wrote {out}, {out.parent / 'vtk/particles.pvd'}" + ("" if a.no_picture else f", {out.with_suffix('.png')}"))
    return 0


def cmd_normals(a):
    import numpy as np

    from sphcore.config.scene import load_scene
    from sphcore.core.codes import holds_particle
    from sphcore.openbc.pool import add_zones
    from sphcore.prepare.particles import Particles, build_particles
    from sphcore.walls.report import analyse, report, write_normals_files

    try:
        scene = load_scene(a.scene, a.overrides, a.dp)
        parts = build_particles(scene)
        if not (parts.kind != FLUID).any():
            raise SceneError(
                scene.source, "geometry", "no boundary particles: there are no walls whose normals and conditions could be shown"
            )
        zone = None
        if scene.zones:  # the buffers too: walls beside them need normals as beside the fluid
            pool = add_zones(scene, parts.pos, parts.vel, parts.kind, parts.mk)
            placed = holds_particle(pool.status)
            parts = Particles(pool.pos[placed], pool.vel[placed], pool.kind[placed], pool.mk[placed], np.full(placed.sum(), -1))
            zone = pool.zone[placed]
    except ERRORS as e:
        return _fail(e)
    out = Path(a.out) if a.out else Path(a.scene).parent
    if (why := _not_a_directory(out, "--out")) is not None:
        return _fail(why)
    mode, normal, dist, chk = analyse(scene, parts, scene.h)
    needs = mode > 0
    files = write_normals_files(out, scene, parts.pos, parts.kind, parts.mk, normal, dist, mode, chk, not a.no_picture, zone)
    print(report(scene, parts, normal, dist, chk, needs, zone))
    print("wrote " + ", ".join(map(str, files)))
    fatal = any(needs[getattr(chk, k)].any() for k in chk.PROBLEMS)
    if fatal:
        print("error: the mDBC set-up cannot run (see the problems above; the VTK array 'problem' marks them)", file=sys.stderr)
        return 1
    return 0


def cmd_info(a):
    import xarray as xr

    path = Path(a.file)
    if not path.is_file():
        return _fail(StateFileError(f"{path}: no such file"))
    try:
        ds = xr.open_dataset(path, engine="netcdf4")  # what sphcore writes; guessing warns once per engine tried
    except (OSError, ValueError) as e:
        return _fail(StateFileError(f"{path}: not a netCDF file sphcore can read ({str(e).splitlines()[0]})"))
    with ds:
        at = ds.attrs
        print(f"{path}: {at.get('title', 'netCDF file')}")
        dims = ", ".join(f"{k} = {v}" for k, v in ds.sizes.items())
        print(f"  dims: {dims}")
        if "time" in ds.coords and ds.sizes.get("time"):
            t = ds["time"].values
            print(f"  time: {t[0]:.6g} .. {t[-1]:.6g} s ({len(t)} records)")
        for name, var in ds.data_vars.items():
            print(f"  {name}{tuple(var.dims)} [{var.attrs.get('units', '')}]")
        keys = [
            "dim",
            "dp",
            "h",
            "c0",
            "B",
            "kernel",
            "integrator",
            "boundary_modes",
            "sphcore_version",
            "machine",
            "wall_time_s",
            "steps",
            "particle_steps_per_s",
            "complete",
        ]
        for k in keys + sorted(k for k in at if k.startswith(("term_", "timer_", "excluded_", "provenance_"))):
            if k in at:
                print(f"  {k}: {at[k]}")
    return 0


def cmd_analyse(a):
    from sphcore.study.layout import STEP_TIMING, STUDY_OUTPUTS, load_config, resolve_studies, study_jobs
    from sphcore.study.tables import write_study

    root = Path(a.workdir)
    try:
        config = load_config(a.config)
        studies = resolve_studies(config, Path.cwd(), a.config)  # scenes relative to where it runs, as snakemake's
    except (OSError, ValueError) as e:
        return _fail(e)
    names = a.study or list(config["studies"])
    for name in names:
        if name not in config["studies"]:
            return _fail(ValueError(f"{a.config}: studies: no study {name!r} (it has {', '.join(config['studies'])})"))
        study = studies[name]
        out = root / "results" / name
        outputs = {k: out / f for k, f in STUDY_OUTPUTS.items()}
        timing = root / STEP_TIMING.format(study=name)
        if study.get("timing") and not timing.is_file():
            return _fail(StateFileError(f"study {name}: {timing}: no step timing (the workflow's time_steps job writes it)"))
        outputs["timing"] = timing
        try:
            saving = write_study(study_jobs(name, study, study["scene_name"]), study, outputs, root)
        except (OSError, KeyError) as e:
            return _fail(StateFileError(f"study {name}: {e}"))
        print(f"study {name}: wrote " + ", ".join(map(str, outputs.values())))
        for row in saving:
            print(
                f"  dp {row['dp']:g} ({row['variant']}, {row['route']}): {row['chain_s']:.1f} s vs direct {row['direct_s']:.1f} s "
                f"({row['chain_over_direct']:.0%}); time stepping {row['chain_over_direct_stepping']:.0%}, "
                f"pair interactions {row['chain_over_direct_work']:.0%}"
            )
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="sphcore", description="numba WCSPH runs for coarse-to-fine studies")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene")
    r.add_argument("scene", nargs="?", help="scene YAML file")
    r.add_argument("--out", help="output directory (state.nc, monitors.nc, vtk/)")
    r.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its checkpoint")
    r.add_argument("--threads", type=positive_int, help="numba threads (default: all cores)")
    r.add_argument(
        "--device",
        choices=DEVICES,
        default="cpu",
        help="where the particles are stepped: cpu (default) or gpu (one NVIDIA GPU, needs the gpu extra: numba-cuda)",
    )
    r.add_argument("--force", action="store_true", help="overwrite an existing run in --out")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument(
        "--initial", metavar="STATE", help="start from this state file (e.g. made by init-from); the clock continues from its time"
    )
    r.add_argument(
        "--time-origin",
        type=finite_float,
        metavar="T",
        help="with --initial: start the clock at T [s] instead of the state's time (prescribed motion restarts at that phase)",
    )
    _common_scene_args(r)
    r.set_defaults(func=cmd_run)
    f = sub.add_parser("init-from", help="initial state at a new dp from a previous run")
    f.add_argument("source", help="the previous run's state.nc")
    f.add_argument("--scene", required=True, help="the target scene YAML")
    f.add_argument("--out", required=True, help="the state file to write, e.g. runs/fine_ic/state.nc")
    f.add_argument("--time", type=finite_float, help="time of the previous snapshot to use [s] (default: the last)")
    f.add_argument("--mkfluid", type=int, action="append", help="mk of the fluid whose surface is redrawn (repeatable; default: all fluid)")
    f.add_argument(
        "--kc-limit",
        type=fraction,
        default=0.2,
        help="smallest kernel sum for Shepard values; below it hydrostatic pressure and zero velocity (default 0.2)",
    )
    f.add_argument(
        "--field",
        action="append",
        metavar="NAME",
        help="another per-particle variable of the source to interpolate into the new state (repeatable; p, vel and rho always are)",
    )
    f.add_argument("--threads", type=positive_int, help="numba threads (default: all cores)")
    f.add_argument("--no-picture", action="store_true", help="no PNG of the surfaces")
    f.add_argument("--force", action="store_true", help="overwrite an existing --out")
    _common_scene_args(f)
    f.set_defaults(func=cmd_init_from)
    nm = sub.add_parser("normals", help="boundary normals and conditions: VTK files, a picture and a check")
    nm.add_argument("scene", help="scene YAML file")
    nm.add_argument("--out", help="directory for SCENE_bound.vtk, SCENE_fluid.vtk, SCENE_normals.png (default: the scene's directory)")
    nm.add_argument("--no-picture", action="store_true", help="no PNG")
    _common_scene_args(nm)
    nm.set_defaults(func=cmd_normals)
    i = sub.add_parser("info", help="say what a state.nc or monitors.nc holds")
    i.add_argument("file")
    i.set_defaults(func=cmd_info)
    an = sub.add_parser("analyse", help="a study's cost table, chain saving and pictures from its finished jobs")
    an.add_argument("workdir", nargs="?", default=".", help="the workflow's directory, holding results/ and benchmarks/ (default: .)")
    an.add_argument("--config", default="config/config.yaml", help="the study configuration the jobs ran with")
    an.add_argument("--study", action="append", help="analyse only this study (repeatable; default: all)")
    an.set_defaults(func=cmd_analyse)
    a = ap.parse_args(argv)
    return a.func(a)


if __name__ == "__main__":
    sys.exit(main())
