"""What a run does between its steps, one callback each (the TrixiParticles pattern): outputs at
every interval, the steady-state stop, checkpoints every N steps or
seconds, the progress bar, and the stop on SIGTERM/SIGINT.

A callback has `start(run)` (before the first step), `after_step(run)` (returns True to end the
run as complete) and `finish(run)` (always, also after an error). The run calls them in order;
one that ends the run skips the rest for that step.
"""

import math
import signal
import time as wallclock

import numpy as np


class Interrupted(RuntimeError):
    """The run was stopped by a signal after writing a checkpoint."""


class Callback:
    def start(self, run):
        pass

    def after_step(self, run):
        return False

    def finish(self, run):
        pass


class Output(Callback):
    """A snapshot and its monitors every output interval and at the end (a fresh run also at its
    start); refuses to go on past a non-finite kinetic energy."""

    def __init__(self, t_end):
        self.t_end = t_end

    def start(self, run):
        if run.records is None:  # a resumed run has its snapshots already
            run.write_output()

    def after_step(self, run):
        t = run.stepper.t
        if t >= run.next_out * (1 - 1e-12) or t >= self.t_end * (1 - 1e-12):
            t0 = wallclock.perf_counter()
            mon = run.write_output()
            if run.stepper.timing:
                run.stepper.timers["output"] += wallclock.perf_counter() - t0
            if not math.isfinite(mon["kinetic_energy"]):
                raise FloatingPointError(f"non-finite kinetic energy at t = {t:.6g} s")
        return False


def is_steady(history, spec) -> bool:
    """True when every quantity of spec (a scene.Steady) holds over the (t, monitors) history,
    after spec.min_time: with test `range`, it varies by at most rtol |mean| (or atol) over the
    last spec.window seconds; with `means`, its means over the last two windows differ by at
    most that (a flow steady only in the mean, its monitors noisy or periodic)."""
    t_now = history[-1][0]
    means = spec.test == "means"
    t0 = t_now - spec.window * (2 if means else 1)
    if t0 < max(spec.min_time, history[0][0]) - 1e-12:
        return False
    t = np.array([h[0] for h in history])
    last = t >= t0 - 1e-12
    for q in spec.quantities:
        v = np.array([m[q] for (_, m), keep in zip(history, last) if keep])
        if len(v) < 3 or not np.isfinite(v).all():
            return False
        if means:
            second = t[last] >= t_now - spec.window - 1e-12
            if second.all() or not second.any():
                return False
            a, b = v[~second].mean(), v[second].mean()
            change, scale = abs(b - a), abs(0.5 * (a + b))
        else:
            change, scale = v.max() - v.min(), abs(v.mean())
        if not (change <= spec.rtol * scale or change <= spec.atol):
            return False
    return True


class SteadyStop(Callback):
    """Ends the run at the first output where the scene's `steady` test holds (run.t_steady)."""

    def __init__(self, spec):
        self.spec = spec
        self.seen = 0

    def after_step(self, run):
        if len(run.history) == self.seen:
            return False
        self.seen = len(run.history)
        if is_steady(run.history, self.spec):
            run.t_steady = run.stepper.t
            return True
        return False


class CheckpointEvery(Callback):
    """A checkpoint every `steps` steps or `seconds` of wall time (0: never)."""

    def __init__(self, steps, seconds):
        self.steps, self.seconds = steps, seconds

    def start(self, run):
        self.last = wallclock.perf_counter()

    def after_step(self, run):
        now = wallclock.perf_counter()
        if (self.steps and run.stepper.step % self.steps == 0) or (self.seconds and now - self.last > self.seconds):
            run.write_checkpoint()
            self.last = now
        return False


class Progress(Callback):
    """A tqdm bar over simulated time, with steps and steps per second."""

    def __init__(self, t_end):
        self.t_end = t_end

    def start(self, run):
        from tqdm import tqdm

        self.bar = tqdm(
            total=self.t_end,
            initial=run.stepper.t,
            unit="s sim",
            dynamic_ncols=True,
            mininterval=0.5,
            bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]",
        )
        self.t0, self.step0 = wallclock.perf_counter(), run.stepper.step

    def after_step(self, run):
        s = run.stepper
        rate = (s.step - self.step0) / max(wallclock.perf_counter() - self.t0, 1e-9)
        self.bar.set_postfix_str(f"{s.step} steps, {rate:.0f} steps/s", refresh=False)
        self.bar.update(min(s.t, self.t_end) - self.bar.n)
        return False

    def finish(self, run):
        self.bar.close()


class SignalStop(Callback):
    """On SIGTERM or SIGINT: finish the step, write a checkpoint, raise Interrupted."""

    def start(self, run):
        self.signum = None
        self.old = {s: signal.signal(s, self._on_signal) for s in (signal.SIGTERM, signal.SIGINT)}

    def _on_signal(self, signum, frame):
        self.signum = signum

    def after_step(self, run):
        if self.signum is not None:
            run.write_checkpoint()
            s = run.stepper
            raise Interrupted(
                f"stopped by signal {self.signum} at t = {s.t:.6g} s (step {s.step}); continue with: sphcore run --resume {run.out}"
            )
        return False

    def finish(self, run):
        for s, h in self.old.items():
            signal.signal(s, h)
