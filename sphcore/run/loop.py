"""A run: one simulation of a scene into an output directory, a loop of steps and callbacks.

`Run` builds the stepper (run/stepper.py) over a state, steps it to the end time and lets the
callbacks (run/callbacks.py) write outputs, stop at steady state, checkpoint, show progress and stop
on signals. It writes (run/files.py):
    state.nc     snapshots (README, 'What a run writes'), written as state.nc.part until complete
    monitors.nc  per output: energy, max |v|, mean density, counts, dt, gauges (run/monitors.py)
    vtk/         particles_XXXX.vtp + particles.pvd for ParaView
    checkpoint.h5  what `--resume` needs to continue bit for bit (io/checkpoint.py)
Timers exclude the first step, which carries numba's compilation (reported as `startup_s`).
"""

from __future__ import annotations

import os
import platform
import time as wallclock
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from sphcore.config.scene import Scene, SceneError
from sphcore.core.codes import ACTIVE, EXCLUDED, FLUID, STATUS_NAMES, word
from sphcore.core.jit import CompileClock
from sphcore.core.state import State
from sphcore.io import checkpoint as ckpt
from sphcore.io.lock import RunLock
from sphcore.prepare.model import fresh_state
from sphcore.run import callbacks as cb
from sphcore.run.files import RunFiles, file_attrs, read_initial
from sphcore.run.monitors import measure
from sphcore.run.stepper import make_stepper

Interrupted = cb.Interrupted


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
    work: dict | None = None  # particle_steps, pair_interactions (stepper.Stepper.work)
    compile_after_start_s: float = 0.0  # numba compiling after the first step (a term first used later)
    device: str = "cpu"  # what stepped the run: "cpu", or the GPU by name (run/gpu_stepper.py)

    def text(self) -> str:
        ex = ", ".join(f"{n} {why}" for why, n in self.excluded.items() if n) or "none"
        steady = f"steady at t = {self.t_steady:.4g} s; " if self.t_steady is not None else ""
        return (
            f"{self.particles} particles ({self.fluid} fluid, {self.boundary} boundary), "
            f"{self.steps} steps to t = {self.t_end:.4g} s in {self.wall_s:.1f} s wall ({steady}"
            f"first step incl. compilation {self.startup_s:.1f} s); "
            f"{self.particle_steps_per_s:.3g} particle-steps/s; excluded: {ex}"
        )

    def attrs(self) -> dict:
        """The summary as the final attributes of state.nc and monitors.nc (with the machine the
        wall times were measured on)."""
        return {
            "machine": machine(),
            "device": self.device,
            "wall_time_s": self.wall_s,
            "steps": self.steps,
            "startup_s": self.startup_s,
            "compile_after_start_s": self.compile_after_start_s,
            "steady": int(self.t_steady is not None),
            "time_to_steady_s": self.t_steady if self.t_steady is not None else -1.0,
            "particle_steps_per_s": self.particle_steps_per_s,
            "complete": int(self.complete),
            "dt_min_hits": self.dt_min_hits,
            **{k: int(v) for k, v in (self.work or {}).items()},
            **{f"timer_{k}_s": v for k, v in self.timers.items()},
            **{f"excluded_{word(k)}": v for k, v in self.excluded.items()},
        }


def machine() -> str:
    """'HOST: CPU model, N CPUs, T numba threads': where a run's wall times were measured."""
    cpu = platform.processor() or platform.machine()
    try:
        names = [ln.split(":", 1)[1].strip() for ln in Path("/proc/cpuinfo").read_text().splitlines() if ln.startswith("model name")]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    return f"{platform.node()}: {cpu}, {os.cpu_count()} CPUs, {numba.get_num_threads()} numba threads"


class Run:
    """One simulation of `scene` into `out_dir` (the module docstring), starting at `time` [s]
    from `state` (default: the scene's particles at rest). Moving walls in `state` stand at their
    scene (t = 0) positions, or with walls_time [s] where their motion had them then."""

    def __init__(
        self,
        scene: Scene,
        out_dir,
        state: State | None = None,
        progress=False,
        provenance: dict | None = None,
        hswl=None,
        time=0.0,
        walls_time=None,
        records=None,
        device="cpu",
    ):
        self.scene, self.out, self.progress = scene, Path(out_dir), progress
        self.provenance = provenance or {}
        self.records = records  # (state, monitor) records of the files a resumed run continues
        state = fresh_state(scene) if state is None else state
        check = self.out / "normals" if records is None else None  # a resumed run's normals passed
        self.stepper = make_stepper(scene, state, hswl, time, walls_time, check_dir=check, device=device)
        self.t_start = self.next_out = float(time)  # a restart's clock starts at the source's time
        self.excluded, self.startup_s, self.wall_before = Counter(), 0.0, 0.0
        self.compile_before = 0.0  # compile_after_start_s of the run's earlier processes (--resume)
        self.history, self.t_steady, self.files = [], None, None  # history: (t, monitors) per output

    state = property(lambda self: self.stepper.state)
    model = property(lambda self: self.stepper.model)

    @classmethod
    def from_initial(cls, scene: Scene, path, out_dir, progress=False, time_origin=None, device="cpu"):
        """A run of `scene` from the last snapshot of the state file `path` (written by `sphcore
        init-from` or by any run at the scene's dp), keeping its provenance. Its clock continues
        from the snapshot's time (the source's time for init-from), so prescribed motion keeps its
        phase, unless time_origin [s] says where to start it instead."""
        state, prov, hswl, t = read_initial(scene, path)
        t0 = t if time_origin is None else float(time_origin)
        return cls(scene, out_dir, state, progress, prov, hswl, time=t0, walls_time=t, device=device)

    @classmethod
    def resume(cls, out_dir, overrides=(), progress=False, device="cpu"):
        """Continue the run in out_dir from its checkpoint (tmax may be raised by overrides), on
        either device, whichever wrote the checkpoint."""
        out = Path(out_dir)
        scene, state, meta = ckpt.load_run(out / "checkpoint.h5", overrides)
        run = cls(scene, out, state, progress, meta["provenance"], meta["hswl"], records=meta["records"], device=device)
        run.stepper.set_clock(meta["clock"])
        run.t_start, run.next_out = meta["t_start"], meta["next_out"]
        run.excluded, run.startup_s, run.wall_before = Counter(meta["excluded"]), meta["startup_s"], meta["wall_s"]
        run.compile_before = meta.get("compile_after_start_s", 0.0)
        for name in ("state.nc", "monitors.nc"):  # a completed run being extended
            if (out / name).is_file():
                (out / name).replace(out / (name + ".part"))
        return run

    def t_end(self) -> float:
        """The time [s] this run ends at: t_start + time.duration when given, else time.tmax."""
        sc = self.scene
        t_end = sc.time.tmax if sc.time.duration is None else self.t_start + sc.time.duration
        if t_end <= self.t_start:
            raise SceneError(
                sc.source,
                "time.tmax",
                f"the run starts at t = {self.t_start:g} s (its initial "
                f"state's time) and tmax = {t_end:g} s is not later: raise tmax, give "
                "time.duration, or start the clock elsewhere with --time-origin",
            )
        return t_end

    def write_output(self) -> dict:
        """Measure the current state and append it to the files; returns its monitors."""
        s = self.stepper
        s.sync()
        mon = measure(s.state, s.cells, s.model, s.dt, s.step, s.walls.term(s.state) if s.walls is not None else None)
        if s.open is not None:
            mon.update(s.open.monitors(s.state, s.t))
        self.files.write(s.t, s.state, mon)
        self.history.append((s.t, mon))
        self._count_exclusions()  # the host's state is current here, whatever the device
        self.next_out += self.scene.output_interval
        return mon

    def write_checkpoint(self):
        """What --resume needs to continue bit for bit (io/checkpoint.py)."""
        self.stepper.download()
        meta = dict(clock=self.stepper.clock(), t_start=self.t_start, next_out=self.next_out, records=self.files.records,
                    scene=self.scene.yaml(), scene_source=self.scene.source, excluded=dict(self.excluded),
                    wall_s=self.wall_before + wallclock.perf_counter() - self._t0, startup_s=self.startup_s,
                    compile_after_start_s=self.compile_after_start(), hswl=self.model.hswl, provenance=self.provenance)  # fmt: skip
        ckpt.save(self.out / "checkpoint.h5", self.state.fields(), meta)

    def callbacks(self, t_end) -> list:
        """The callbacks of this run, in the order they act after each step."""
        sc = self.scene
        out = [cb.Output(t_end)] + ([cb.SteadyStop(sc.steady)] if sc.steady else [])
        out += [cb.CheckpointEvery(sc.checkpoint.every_steps, sc.checkpoint.every_seconds)]
        return out + ([cb.Progress(t_end)] if self.progress else []) + [cb.SignalStop()]

    def run(self) -> Summary:
        """Run to the end time (or to steady state); returns the summary. On SIGTERM/SIGINT:
        checkpoint, raise Interrupted."""
        t_end = self.t_end()
        self.out.mkdir(parents=True, exist_ok=True)
        with RunLock(self.out):
            return self._loop(t_end, self.callbacks(t_end))

    def _loop(self, t_end, callbacks) -> Summary:
        s = self.stepper
        self._t0 = wallclock.perf_counter()
        s.timing, complete, self._loop_from = False, False, None
        self.files = RunFiles(self.out, self.model, self.state, file_attrs(self.model, self.state, self.provenance), records=self.records)
        self._compile_at_start = None
        with CompileClock() as self._clock:  # numba's compiling, to leave out of the stepping
            started = []
            try:
                for c in callbacks:
                    c.start(self)
                    started.append(c)
                while s.t < t_end * (1 - 1e-12):
                    t_step = wallclock.perf_counter()
                    s.advance()
                    if not s.timing:  # the first step compiles: time it apart from the steady loop
                        self.startup_s += wallclock.perf_counter() - t_step
                        s.timing, self._loop_from = True, (s.step, wallclock.perf_counter())
                        self._compile_at_start = self._clock.seconds()[1]
                    self._count_exclusions()
                    if any(c.after_step(self) for c in callbacks):
                        break
                complete = True
                self.write_checkpoint()
            finally:
                for c in started:
                    c.finish(self)
                summary = self.summary(complete)
                self.files.close(complete, summary.attrs())
        return summary

    def compile_after_start(self) -> float:
        """Seconds numba compiled after the run's first step, over all its processes: code
        first needed later (the Verlet corrector's step, the first output), which a cold cache
        adds to the stepping time."""
        if self._compile_at_start is None:
            return self.compile_before
        return self.compile_before + self._clock.seconds()[1] - self._compile_at_start

    def _count_exclusions(self):
        st = self.state
        if np.count_nonzero(st.status) == sum(self.excluded.values()):
            return  # no change (without open boundaries, every nonzero status is an exclusion)
        counts = np.bincount(st.status, minlength=len(STATUS_NAMES) + 2)
        if counts[list(EXCLUDED)].sum() == sum(self.excluded.values()):
            return
        self.excluded = Counter({STATUS_NAMES[k]: int(counts[k]) for k in STATUS_NAMES if k != ACTIVE and counts[k]})

    def summary(self, complete) -> Summary:
        s, n = self.stepper, len(self.state)
        nf = int((self.state.kind == FLUID).sum())
        step0, t_loop0 = self._loop_from or (s.step, None)
        loop_s = wallclock.perf_counter() - t_loop0 if t_loop0 else 0.0
        rate = n * (s.step - step0) / loop_s if loop_s > 0 else 0.0
        excluded = {STATUS_NAMES[k]: 0 for k in STATUS_NAMES if k != ACTIVE} | dict(self.excluded)
        wall_s = self.wall_before + wallclock.perf_counter() - self._t0
        return Summary(particles=n, fluid=nf, boundary=n - nf, steps=s.step, t_end=s.t, wall_s=wall_s, startup_s=self.startup_s,
                       particle_steps_per_s=rate, excluded=excluded, timers=dict(s.timers), dt_min_hits=s.dt_min_hits,
                       complete=complete, t_steady=self.t_steady, work={"particle_steps": 0, "pair_interactions": 0, **s.work},
                       compile_after_start_s=self.compile_after_start(), device=s.device)  # fmt: skip
