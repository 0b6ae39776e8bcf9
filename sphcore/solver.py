"""The time loop: sort, interact, step, exclude, measure, write, checkpoint.

`Run` owns one simulation of a scene into an output directory:
    state.nc     snapshots (README, 'What a run writes'), written as state.nc.part until complete
    monitors.nc  per output: energy, max |v|, mean density, counts, dt, gauges
    vtk/         particles_XXXX.vtp + particles.pvd for ParaView
    checkpoint.h5  what `--resume` needs to continue bit for bit
Timers exclude the first step, which carries numba's compilation (reported as `startup_s`).
"""
from __future__ import annotations

import json
import math
import signal
import time as wallclock
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from . import __version__
from . import boundaries, motion
from .constants import ACTIVE, FLUID, MOVING, STATUS_NAMES
from .geometry.build import Particles, build_particles
from .geometry.normals import check_normals, compute_normals
from .integrators import symplectic_correct, symplectic_predict, variable_dt, verlet_step
from .io import checkpoint as ckpt
from .io.lock import RunLock
from .io.netcdf import Appender, StateFileError, read_snapshot
from .io.vtk import Series
from .model import Model, initial_density, make_model
from .monitors import measure, monitor_series
from .neighbours import gather_rows, sort_by_cell, wrap_periodic
from .physics.eos import pressure
from .physics.forces import NoPen, Walls, count_fluid, interact
from .physics.mdbc import mdbc_update
from .scene import Scene, SceneError, apply_override, scene_from_dict

BASE_FIELDS = ("pos", "vel", "rho", "mass", "kind", "mk", "idp", "status")
AUX_FIELDS = {"symplectic": ("pos0", "vel0", "rho_prev"), "verlet": ("vel_m1", "rho_m1")}
AUX_START = {"pos0": "pos", "vel0": "vel", "rho_prev": "rho", "vel_m1": "vel", "rho_m1": "rho"}  # initial copies


def is_steady(history, spec) -> bool:
    """True when every quantity of spec varies by at most rtol |mean| (or atol) over the last
    spec['window'] seconds of the (t, monitors) history, after spec['min_time']."""
    t_now = history[-1][0]
    t0 = t_now - spec["window"]
    if t0 < max(spec["min_time"], history[0][0]) - 1e-12:
        return False
    for q in spec["quantities"]:
        v = np.array([m[q] for t, m in history if t >= t0 - 1e-12])
        if len(v) < 3 or not np.isfinite(v).all():
            return False
        spread = v.max() - v.min()
        if not (spread <= spec["rtol"] * abs(v.mean()) or spread <= spec["atol"]):
            return False
    return True


class Interrupted(RuntimeError):
    """The run was stopped by a signal after writing a checkpoint."""


@dataclass
class State:
    """Particle arrays in the solver's (cell-sorted) order; `idp` gives each one's stable id."""

    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    mk: np.ndarray
    idp: np.ndarray
    status: np.ndarray
    p: np.ndarray = None
    aux: dict = field(default_factory=dict)

    def fields(self):
        return {**{k: getattr(self, k) for k in BASE_FIELDS}, **self.aux}

    def permute(self, order):
        """Reorder every per-particle array by `order`, through reused buffers (no allocation
        after the first call)."""
        if not hasattr(self, "_spare"):
            self._spare = {}
        for k in BASE_FIELDS + ("p",):
            self._swap(k, getattr(self, k), order, lambda v, k=k: setattr(self, k, v))
        for k in list(self.aux):
            self._swap("aux_" + k, self.aux[k], order, lambda v, k=k: self.aux.__setitem__(k, v))

    def _swap(self, key, a, order, put):
        spare = self._spare.get(key)
        if spare is None or spare.shape != a.shape or spare.dtype != a.dtype:
            spare = np.empty_like(a)
        gather_rows(order, a, spare)
        self._spare[key] = a
        put(spare)

    def by_id(self, a):
        """Array `a` (in solver order) reordered by particle id."""
        out = np.empty_like(a)
        out[self.idp] = a
        return out


def new_state(model: Model, parts: Particles) -> State:
    """Initial state of freshly drawn particles (hydrostatic density unless asked otherwise)."""
    n = len(parts)
    rho = initial_density(model, parts.pos, parts.kind, model.scene.initial["density"])
    return State(parts.pos.copy(), parts.vel.copy(), rho, np.full(n, model.mass),
                 parts.kind.astype(np.int32), parts.mk.astype(np.int32), np.arange(n, dtype=np.int64),
                 np.zeros(n, np.int32), np.zeros(n))


@dataclass
class Summary:
    particles: int
    fluid: int
    boundary: int
    steps: int
    t_end: float
    wall_s: float
    startup_s: float
    particle_steps_per_s: float
    excluded: dict
    timers: dict
    dt_min_hits: int
    complete: bool
    t_steady: float | None = None

    def text(self) -> str:
        ex = ", ".join(f"{n} {why}" for why, n in self.excluded.items() if n) or "none"
        steady = f"steady at t = {self.t_steady:.4g} s; " if self.t_steady is not None else ""
        return (f"{self.particles} particles ({self.fluid} fluid, {self.boundary} boundary), "
                f"{self.steps} steps to t = {self.t_end:.4g} s in {self.wall_s:.1f} s wall ({steady}"
                f"first step incl. compilation {self.startup_s:.1f} s); "
                f"{self.particle_steps_per_s:.3g} particle-steps/s; excluded: {ex}")


class Run:
    """One simulation of a scene into `out_dir` (see the module docstring)."""

    def __init__(self, scene: Scene, out_dir, state: State | None = None, progress=False,
                 provenance: dict | None = None, hswl=None, state_name="state.nc", _resume=None,
                 time=0.0, walls_time=None):
        """A run that starts at `time` [s]. Moving walls in `state` stand at their scene (t = 0)
        positions, or with walls_time [s] where their motion has them at that time (a snapshot
        of an earlier run); either way they are moved to `time`."""
        self.scene = scene
        self.out = Path(out_dir)
        self.state_name = state_name
        self.progress = progress
        self.provenance = provenance or {}
        parts = None
        if state is None:
            parts = build_particles(scene)
            pos, kind = parts.pos, parts.kind
        else:
            pos, kind = state.pos, state.kind
        self.model = make_model(scene, pos, kind, hswl)
        self.state = state if state is not None else new_state(self.model, parts)
        if self.state.p is None:
            self.state.p = np.zeros(len(self.state.rho))
        self.integrator = scene.time["integrator"]
        n = len(self.state.rho)
        for k in AUX_FIELDS[self.integrator]:
            if k not in self.state.aux:
                self.state.aux[k] = getattr(self.state, AUX_START[k]).copy()
        self.ace = np.zeros((n, 3))
        self.drho = np.zeros(n)
        self.vdt = np.zeros(n)
        self.nfluid = np.zeros(n + 1, np.int64)  # fluid among the first k sorted particles
        self.t = float(time)
        self.t_start = self.t  # where this run's clock started (a restart: the source's time)
        self.step = 0
        self.dt = 0.0
        self.dt_next = None  # symplectic: the dt of the next step, min of predictor and corrector
        self.next_out = self.t
        self.excluded = Counter()
        self.dt_min_hits = 0
        self.timers = Counter()
        self._timing = False  # per-term timers run once the first (compiling) step is done
        self.startup_s = 0.0
        self.wall_before = 0.0  # wall time of the part of the run before a resume
        self.cells = None
        self._stop = None
        self._resume = _resume
        self.history = []  # (t, monitors) of every output, for the steady-state test
        self.t_steady = None
        self._setup_boundaries(fresh=_resume is None, walls_time=walls_time)

    # -- boundaries ------------------------------------------------------------------------------
    def _setup_boundaries(self, fresh, walls_time):
        """Per-particle boundary arrays the scene's terms need (none for plain fixed DBC walls).
        Normals are computed with the moving walls at their reference (t = 0) positions, then
        the walls are moved to the run's time."""
        st, m, sc = self.state, self.model, self.scene
        n = len(st.rho)
        self.npen = None  # no-penetration corrections, only when a wall asks for them
        setup_motion = m.moving and "pos_ref" not in st.aux
        if setup_motion:
            st.aux["pos_ref"] = st.pos.copy()
            st.aux["wall_acc"] = np.zeros((n, 3))
            if walls_time is not None:
                for spec, sel in self._moving_sets():
                    st.aux["pos_ref"][sel] = motion.reference_positions(spec, st.pos[sel], walls_time)
        if m.mdbc:
            st.aux["bmode"], st.aux["nopen"] = boundaries.boundary_arrays(sc, st.mk, st.kind)
            if "normal" not in st.aux:
                ref = st.aux["pos_ref"] if m.moving else st.pos
                st.aux["normal"], st.aux["normal_dist"] = compute_normals(sc, ref, st.kind, 2.0 * m.h)
            if setup_motion:
                st.aux["normal_ref"] = st.aux["normal"].copy()
            self.walls = Walls(np.zeros((n, 3)), np.zeros(n, bool), np.zeros(n, bool))
            self.npen = np.full((n, 3), np.nan) if st.aux["nopen"].any() else None
        if setup_motion:
            self._move(self.t)
        if m.mdbc and fresh:
            self._check_normals()

    def _moving_sets(self):
        """(motion spec, indices of its particles) for each motion of the scene."""
        st = self.state
        moving = st.kind == MOVING
        return [(spec, np.flatnonzero(moving & np.isin(st.mk, spec["mk"]))) for spec in self.scene.motion]

    def _check_normals(self):
        """Refuse an mDBC set-up whose normals cannot run (docs/physics.md §10), naming what to open."""
        st, m = self.state, self.model
        a = st.aux
        chk = check_normals(self.scene, st.pos, st.kind, a["normal"], a["normal_dist"], m.h, a["bmode"] > 0)
        if chk.ok:
            return
        from .normals_report import write_normals_files
        files = write_normals_files(self.out / "normals", self.scene, st.pos, st.kind, st.mk, a["normal"],
                                    a["normal_dist"], a["bmode"], chk, picture=False)
        what = "; ".join(f"{k} {chk.PROBLEMS[name]} (mk {sorted(set(st.mk[getattr(chk, name)].tolist()))})"
                         for name, k in chk.count().items() if k)
        raise SceneError(self.scene.source, "boundary", f"the mDBC normals cannot run: {what}; open {files[0]} "
                         "in ParaView (array 'problem'), or run `sphcore normals` on the scene")

    def _walls(self, with_mode1):
        """mDBC: wall densities, pressures and slip velocities from the ghost nodes."""
        st, m = self.state, self.model
        a = st.aux
        mdbc_update(st.pos, st.vel, st.rho, st.p, st.mass, st.kind, a["bmode"], a["normal"], a["normal_dist"],
                    a.get("wall_acc"), self.cells, m.grid, m.kernel, m.eos, m.mdbc, m.dim, with_mode1,
                    self.walls.tvel, self.walls.off, self.walls.ghost)

    def _move(self, t):
        """Put the moving walls where their motion has them at time t (positions, velocities,
        accelerations, turned normals)."""
        st, m = self.state, self.model
        a = st.aux
        for spec, sel in self._moving_sets():
            pos, vel, acc, R = motion.kinematics(spec, a["pos_ref"][sel], t)
            wrap_periodic(pos, m.grid)
            st.pos[sel], st.vel[sel], a["wall_acc"][sel] = pos, vel, acc
            if "normal_ref" in a:
                a["normal"][sel] = a["normal_ref"][sel] @ R.T

    # -- one step ---------------------------------------------------------------------------
    def _tick(self, name, t0):
        t1 = wallclock.perf_counter()
        if self._timing:
            self.timers[name] += t1 - t0
        return t1

    def _sort(self):
        st, m = self.state, self.model
        order, self.cells = sort_by_cell(st.pos, st.status == ACTIVE, m.grid)
        st.permute(order)
        count_fluid(st.kind, self.nfluid)
        pressure(m.eos, st.rho, st.p)

    def _interact(self, t0, with_mode1=True):
        """Forces of the sorted state from the clock reading t0; returns the clock after them.
        The mDBC ghost update and the pair loop are timed apart (`mdbc`, `forces`)."""
        st, m = self.state, self.model
        walls = nopen = None
        if m.mdbc:
            self._walls(with_mode1)
            t0 = self._tick("mdbc", t0)
            walls = self.walls
            if self.npen is not None:
                a = st.aux
                nopen = NoPen(m.dp, a["nopen"], a["normal"], a["normal_dist"])
        interact(st.pos, st.vel, st.rho, st.p, st.mass, st.kind, self.cells, self.nfluid, m.kernel, m.visc,
                 m.ddt, m.tensile, walls, nopen, self.npen, self.ace, self.drho, self.vdt)
        return self._tick("forces", t0)

    def _n_active(self):
        return int(self.cells.start[-2])

    def _time_step(self):
        """The CFL time step [s] of the forces just computed (not yet floored at dt_min)."""
        m = self.model
        dt = variable_dt(self._n_active(), self.state.kind, self.ace, self.state.vel, self.vdt,
                         m.h, m.c0, m.scene.time["cfl"], m.dt_visc)
        if not math.isfinite(dt):
            raise FloatingPointError(f"non-finite time step at t = {self.t:.6g} s (step {self.step})")
        return dt

    def _floored(self, dt):
        if dt < self.model.dt_min:
            self.dt_min_hits += 1
            return self.model.dt_min
        return dt

    def advance(self):
        """One full time step."""
        st, m = self.state, self.model
        t0 = wallclock.perf_counter()
        self._sort()
        t0 = self._tick("neighbours", t0)
        t0 = self._interact(t0)
        dt_n = self._time_step()
        t0 = self._tick("dt", t0)
        n = self._n_active()
        if self.integrator == "symplectic":
            # the step after the first uses the smaller dt of the previous predictor and corrector
            dt = self._floored(dt_n if self.dt_next is None else self.dt_next)
            a = st.aux
            symplectic_predict(dt, n, st.pos, st.vel, st.rho, st.kind, st.status, self.ace, self.drho,
                               m.limits, a["pos0"], a["vel0"], a["rho_prev"])
            if m.moving:
                self._move(self.t + 0.5 * dt)
            t0 = self._tick("integration", t0)
            self._sort()
            t0 = self._tick("neighbours", t0)
            t0 = self._interact(t0, with_mode1=False)
            self.dt_next = min(dt_n, self._time_step())
            t0 = self._tick("dt", t0)
            a = st.aux
            symplectic_correct(dt, self._n_active(), st.pos, st.vel, st.rho, st.kind, st.status,
                               self.ace, self.drho, m.limits, a["pos0"], a["vel0"], a["rho_prev"], self.npen)
        else:
            dt = self._floored(dt_n)
            euler = (self.step + 1) % m.scene.time["verlet_steps"] == 0
            a = st.aux
            verlet_step(dt, euler, n, st.pos, st.vel, st.rho, st.kind, st.status, self.ace,
                        self.drho, m.limits, a["vel_m1"], a["rho_m1"], self.npen)
        if m.moving:
            self._move(self.t + dt)
        self._tick("integration", t0)
        self.dt = dt
        self.t += dt
        self.step += 1

    # -- measurements and outputs ------------------------------------------------------------
    def monitors(self) -> dict:
        """The monitors of the current state (sorted first, and with mDBC the walls' densities and
        pressures updated as the next step will see them)."""
        self._sort()
        if self.model.mdbc:
            self._walls(True)
        return measure(self.state, self.cells, self.model, self.dt, self.step)

    def _attrs(self):
        m = self.model
        return {"title": f"sphcore run of scene {m.scene.name}", "Conventions": "CF-1.10",
                "scene_name": m.scene.name, "scene": m.scene.yaml(), "dim": m.dim, "dp": m.dp,
                "h": m.h, "c0": m.c0, "B": m.eos.B, "rho0": m.eos.rho0, "gamma": m.eos.gamma,
                "hswl": m.hswl, "kernel": m.scene.kernel,
                "boundary_modes": boundaries.describe(m.scene, self.state.mk, self.state.kind),
                "integrator": self.integrator, "sphcore_version": __version__,
                **{f"term_{k}": v for k, v in m.terms().items()},
                **{f"provenance_{k}": v for k, v in self.provenance.items()}}

    def _open_outputs(self, records=None):
        st, m = self.state, self.model
        dim, n = m.dim, len(st.rho)
        static = {"kind": (("particle",), st.by_id(st.kind), ""),
                  "mk": (("particle",), st.by_id(st.mk), ""),
                  "idp": (("particle",), np.arange(n, dtype=np.int64), ""),
                  "mass": (("particle",), st.by_id(st.mass), "kg"),
                  "normal": (("particle", "dim"), st.by_id(st.aux["normal"])[:, :dim] if m.mdbc
                             else np.zeros((n, dim)), "1"),
                  "normal_dist": (("particle",), st.by_id(st.aux["normal_dist"]) if m.mdbc else np.zeros(n), "m")}
        series = {"pos": (("time", "particle", "dim"), "f8", "m"),
                  "vel": (("time", "particle", "dim"), "f8", "m/s"),
                  "rho": (("time", "particle"), "f8", "kg/m^3"),
                  "p": (("time", "particle"), "f8", "Pa"),
                  "status": (("time", "particle"), "i1", "")}
        static.update(getattr(self, "extra_static", {}))  # named fields of an initial state
        attrs = self._attrs()
        self.state_nc = Appender(self.out / self.state_name, {"particle": n, "dim": dim}, static, series,
                                 attrs, resume_records=records and records[0])
        self.monitors_nc = Appender(self.out / "monitors.nc", {}, {}, monitor_series(self.model), attrs,
                                    resume_records=records and records[1])
        self.vtk = None
        if m.scene.output["vtk"]:
            entries = []
            if records:
                entries = [(t, f"particles_{k:04d}.vtp") for k, t in enumerate(self.state_nc.ds["time"][:records[0]])]
            self.vtk = Series(self.out / "vtk", "particles", entries)

    def write_output(self):
        st, m = self.state, self.model
        dim = m.dim
        mon = self.monitors()
        pos = st.by_id(st.pos)[:, :dim]
        vel = st.by_id(st.vel)[:, :dim]
        rho, p, status = st.by_id(st.rho), st.by_id(st.p), st.by_id(st.status)
        self.state_nc.append(self.t, pos=pos, vel=vel, rho=rho, p=p, status=status.astype(np.int8))
        self.monitors_nc.append(self.t, **mon)
        self.history.append((self.t, mon))
        if self.vtk is not None:
            self.vtk.add(self.t, pos, vel=vel, rho=rho, p=p, kind=st.by_id(st.kind),
                         mk=st.by_id(st.mk), idp=np.arange(len(rho)), status=status)
        self.next_out += m.scene.output_interval
        return mon

    # -- checkpoints ----------------------------------------------------------------------------
    def write_checkpoint(self):
        st = self.state
        arrays = {k: v for k, v in st.fields().items()}
        attrs = {"t": self.t, "step": self.step, "dt": self.dt, "next_out": self.next_out,
                 "dt_next": -1.0 if self.dt_next is None else self.dt_next, "t_start": self.t_start,
                 "records_state": self.state_nc.n, "records_monitors": self.monitors_nc.n,
                 "dt_min_hits": self.dt_min_hits, "scene": self.scene.yaml(),
                 "scene_source": self.scene.source, "wall_s": self.wall_before + self._wall(),
                 "excluded": json.dumps(dict(self.excluded)), "timers": json.dumps(dict(self.timers)),
                 "startup_s": self.startup_s, "hswl": self.model.hswl,
                 **{f"provenance_{k}": v for k, v in self.provenance.items()}}
        ckpt.save(self.out / "checkpoint.h5", arrays, attrs)

    @classmethod
    def resume(cls, out_dir, overrides=(), progress=False):
        """Continue the run in out_dir from its checkpoint (tmax may be raised by overrides)."""
        out = Path(out_dir)
        path = out / "checkpoint.h5"
        if not path.is_file():
            raise StateFileError(f"{path}: no checkpoint to resume from (a run writes one every "
                                 "checkpoint.every_steps steps, on SIGTERM and at its end)")
        arrays, attrs = ckpt.load(path)
        raw = yaml.safe_load(attrs["scene"])
        for a in overrides:
            apply_override(raw, a, source=f"{path} (--set {a})")
        scene = scene_from_dict(raw, source=attrs["scene_source"])
        aux = {k: arrays[k] for k in arrays if k not in BASE_FIELDS}
        state = State(**{k: arrays[k] for k in BASE_FIELDS}, aux=aux)
        prov = {k[len("provenance_"):]: v for k, v in attrs.items() if k.startswith("provenance_")}
        run = cls(scene, out, state=state, progress=progress, provenance=prov, hswl=float(attrs["hswl"]),
                  _resume=(int(attrs["records_state"]), int(attrs["records_monitors"])))
        run.t, run.step, run.dt = float(attrs["t"]), int(attrs["step"]), float(attrs["dt"])
        run.dt_next = float(attrs["dt_next"]) if float(attrs.get("dt_next", -1.0)) > 0 else None
        run.next_out = float(attrs["next_out"])
        run.t_start = float(attrs.get("t_start", 0.0))
        run.dt_min_hits = int(attrs["dt_min_hits"])
        run.excluded = Counter(json.loads(attrs["excluded"]))
        run.timers = Counter(json.loads(attrs["timers"]))
        run.startup_s = float(attrs["startup_s"])
        run.wall_before = float(attrs["wall_s"])
        for name in ("state.nc", "monitors.nc"):  # a completed run being extended
            final = out / name
            if final.is_file():
                final.replace(out / (name + ".part"))
        return run

    def write_initial(self, attrs=None):
        """Write the current state alone, as a complete one-snapshot run (an initial condition)."""
        self.out.mkdir(parents=True, exist_ok=True)
        self._t_start = wallclock.perf_counter()
        self._timing = False
        self._open_outputs()
        self.write_output()
        for f in (self.state_nc, self.monitors_nc):
            f.close(True, attrs)

    @classmethod
    def from_initial(cls, scene: Scene, path, out_dir, progress=False, time_origin=None):
        """A run of `scene` that starts from the last snapshot of the state file `path` (written
        by `sphcore init-from` or by any run at the scene's dp), keeping its provenance. Its clock
        continues from the snapshot's time (the source's time for init-from), so prescribed motion
        keeps its phase, unless time_origin [s] says where to start it instead."""
        arrays, attrs, t = read_snapshot(path)
        if int(attrs["dim"]) != scene.dim:
            raise SceneError(scene.source, "dim", f"the scene is {scene.dim}D but {path} is {attrs['dim']}D")
        if not math.isclose(float(attrs["dp"]), scene.dp, rel_tol=1e-9):
            raise SceneError(scene.source, "dp", f"{path} was made at dp = {attrs['dp']:g}, the scene runs at "
                             f"dp = {scene.dp:g}: give --dp {attrs['dp']:g}")
        n, dim = len(arrays["kind"]), scene.dim
        pad = np.zeros((n, 3))
        pos, vel = pad.copy(), pad.copy()
        pos[:, :dim], vel[:, :dim] = arrays["pos"], arrays["vel"]
        state = State(pos, vel, arrays["rho"].astype(float), arrays["mass"].astype(float),
                      arrays["kind"].astype(np.int32), arrays["mk"].astype(np.int32), np.arange(n, dtype=np.int64),
                      arrays["status"].astype(np.int32), np.zeros(n))
        prov = {k[len("provenance_"):]: v for k, v in attrs.items() if k.startswith("provenance_")}
        prov.setdefault("source_file", str(Path(path).resolve()))
        prov.setdefault("source_time", t)
        t0 = t if time_origin is None else float(time_origin)
        return cls(scene, out_dir, state=state, progress=progress, provenance=prov, hswl=float(attrs["hswl"]),
                   time=t0, walls_time=t)

    # -- the loop -----------------------------------------------------------------------------
    def t_end(self) -> float:
        """The time [s] this run ends at: t_start + time.duration when given, else time.tmax."""
        sc = self.scene
        t_end = sc.time["tmax"] if sc.time["duration"] is None else self.t_start + sc.time["duration"]
        if t_end <= self.t_start:
            raise SceneError(sc.source, "time.tmax", f"the run starts at t = {self.t_start:g} s (its initial "
                             f"state's time) and tmax = {t_end:g} s is not later: raise tmax, give "
                             "time.duration, or start the clock elsewhere with --time-origin")
        return t_end

    def _wall(self):
        return wallclock.perf_counter() - self._t_start

    def _on_signal(self, signum, frame):
        self._stop = signum

    def run(self) -> Summary:
        """Run to the scene's tmax (or for its duration); returns the summary. On SIGTERM/SIGINT:
        checkpoint, raise."""
        tmax = self.t_end()
        self.out.mkdir(parents=True, exist_ok=True)
        with RunLock(self.out) as lock:
            return self._loop(tmax, lock)

    def _loop(self, tmax, lock) -> Summary:
        sc = self.scene
        self._t_start = wallclock.perf_counter()
        self._timing = False
        self._open_outputs(self._resume)
        old = {s: signal.signal(s, self._on_signal) for s in (signal.SIGTERM, signal.SIGINT)}
        bar = None
        if self.progress:
            from tqdm import tqdm
            bar = tqdm(total=tmax, initial=self.t, unit="s sim", bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s "
                       "[{elapsed}<{remaining}{postfix}]", dynamic_ncols=True, mininterval=0.5)
        every_steps = sc.checkpoint["every_steps"]
        every_s = sc.checkpoint["every_seconds"]
        last_ckpt = wallclock.perf_counter()
        steps0, t_loop0 = self.step, None
        complete = False
        try:
            if self._resume is None:
                self.write_output()
            first = True
            while self.t < tmax * (1 - 1e-12):
                t_step = wallclock.perf_counter()
                self.advance()
                if first:  # compilation happens here: time it apart from the steady loop
                    self.startup_s += wallclock.perf_counter() - t_step
                    self._timing, first = True, False
                    steps0, t_loop0 = self.step, wallclock.perf_counter()
                self._count_exclusions()
                if self.t >= self.next_out * (1 - 1e-12) or self.t >= tmax * (1 - 1e-12):
                    t0 = wallclock.perf_counter()
                    mon = self.write_output()
                    self._tick("output", t0)
                    if not math.isfinite(mon["kinetic_energy"]):
                        raise FloatingPointError(f"non-finite kinetic energy at t = {self.t:.6g} s")
                    if sc.steady and is_steady(self.history, sc.steady):
                        self.t_steady = self.t
                        break
                now = wallclock.perf_counter()
                lock.beat(now)
                if (every_steps and self.step % every_steps == 0) or (every_s and now - last_ckpt > every_s):
                    self.write_checkpoint()
                    last_ckpt = now
                if bar is not None:
                    rate = (self.step - steps0) / max(now - t_loop0, 1e-9) if t_loop0 else 0.0
                    bar.set_postfix_str(f"{self.step} steps, {rate:.0f} steps/s", refresh=False)
                    bar.update(min(self.t, tmax) - bar.n)
                if self._stop is not None:
                    self.write_checkpoint()
                    raise Interrupted(f"stopped by signal {self._stop} at t = {self.t:.6g} s (step "
                                      f"{self.step}); continue with: sphcore run --resume {self.out}")
            complete = True
            self.write_checkpoint()
        finally:
            for s, h in old.items():
                signal.signal(s, h)
            if bar is not None:
                bar.close()
            summary = self.summary(complete, steps0, t_loop0)
            final = {"wall_time_s": summary.wall_s, "steps": self.step, "startup_s": self.startup_s,
                     "steady": int(self.t_steady is not None),
                     "time_to_steady_s": self.t_steady if self.t_steady is not None else -1.0,
                     "particle_steps_per_s": summary.particle_steps_per_s, "complete": int(complete),
                     "dt_min_hits": self.dt_min_hits,
                     **{f"timer_{k}_s": v for k, v in self.timers.items()},
                     **{f"excluded_{k.replace(' ', '_')}": v for k, v in summary.excluded.items()}}
            self.state_nc.close(complete, final)
            self.monitors_nc.close(complete, final)
        return summary

    def _count_exclusions(self):
        st = self.state
        if np.count_nonzero(st.status) == sum(self.excluded.values()):
            return
        counts = np.bincount(st.status, minlength=len(STATUS_NAMES))
        self.excluded = Counter({STATUS_NAMES[k]: int(counts[k]) for k in STATUS_NAMES if k != ACTIVE and counts[k]})

    def summary(self, complete, steps0=0, t_loop0=None) -> Summary:
        st = self.state
        n = len(st.rho)
        nf = int((st.kind == FLUID).sum())
        loop_s = (wallclock.perf_counter() - t_loop0) if t_loop0 else 0.0
        steps = self.step - steps0
        rate = n * steps / loop_s if loop_s > 0 else 0.0
        excluded = {STATUS_NAMES[k]: 0 for k in STATUS_NAMES if k != ACTIVE}
        excluded.update(self.excluded)
        return Summary(n, nf, n - nf, self.step, self.t, self.wall_before + self._wall(),
                       self.startup_s, rate, excluded, dict(self.timers), self.dt_min_hits, complete,
                       self.t_steady)
