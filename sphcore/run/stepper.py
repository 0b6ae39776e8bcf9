"""Time steps of a model over a state: sort, wall update, pair interaction, CFL step, integration.

`Stepper(model, state, walls, motions).advance()` makes one full step (docs/physics.md §6-7)
and owns what the step needs beside the state: the cell list, the rates the pair loop fills,
the clock (t, step, dt), and per-term timers [s] that do not overlap (neighbours, mdbc, shifting,
forces, dt, integration; the Fickian sums are part of the pair loop, so of `forces`).
`make_stepper` puts a scene's model, walls and motions together over a state.
"""

from __future__ import annotations

import math
import time as wallclock
from collections import Counter

import numpy as np

from sphcore.core.codes import ACTIVE, holds_particle
from sphcore.core.integrators import cfl_dt, step_maxima, symplectic_correct, symplectic_predict, verlet_step
from sphcore.core.kernels import as_any
from sphcore.core.neighbours import count_neighbours, sort_by_cell
from sphcore.gpu.device import cuda_module
from sphcore.openbc.boundaries import OpenBoundaries
from sphcore.openbc.buffers import zero_buffer_rows
from sphcore.physics.eos import pressure
from sphcore.physics.forces import Rates, count_fluid, interact
from sphcore.physics.shift_corrections import FULL_ALE, correct_shift, hold_volume
from sphcore.physics.shifting import Advanced, Fickian, add_ale, fickian_shift, pair_term
from sphcore.physics.shifting_advanced import advanced_shift, advanced_work
from sphcore.prepare.model import Model, fresh_state, make_model
from sphcore.walls.model import make_walls
from sphcore.walls.motion import make_motions, tank_translation


class Stepper:
    """Advances `state` under `model`; walls: None (DBC) or boundary.walls.MdbcWalls; motions:
    None or motion.Motions. `timing` turns the per-term timers on (a run leaves the first,
    compiling step untimed)."""

    device = "cpu"  # what steps the particles (run/gpu_stepper.py: the GPU by name)

    def __init__(self, model: Model, state, walls=None, motions=None, t=0.0, open_boundaries=None):
        self.model, self.state, self.walls, self.motions = model, state, walls, motions
        self.open = open_boundaries  # openbc.boundaries.OpenBoundaries or None
        self.integrator = model.scene.time.integrator
        state.for_integrator(self.integrator)
        n = len(state)
        sh = model.shifting
        self.shift_work = None  # the advanced model's scratch arrays
        self._fickian_dr = None  # the Fickian shift, computed after the step's last sort
        if isinstance(sh, Advanced):
            state.aux.setdefault("shift", np.zeros((n, 3)))  # sorted with the state between predictor and corrector
            self.shift_work = advanced_work(n)
        elif sh is not None:
            self._fickian_dr = np.zeros((n, 3))
        self.ale = isinstance(sh, Advanced) and sh.ale  # the advanced model's ALE terms (in the pair loop)
        # the pass after the shift (shift_corrections.correct_shift): the correction, or the
        # Fickian model's ALE terms, which need its shift; 0: none
        self.correction = 0 if sh is None else FULL_ALE if isinstance(sh, Fickian) and sh.ale else sh.correction
        sums = np.zeros((n, 4)) if isinstance(sh, Fickian) or self.ale else None
        self._no_dry = np.zeros(n, np.bool_) if self.correction else None  # DBC walls are never dry (mDBC: walls.off)
        self.rates = self._new_rates(n, walls.npen if walls else None, sums)
        self.nfluid = np.zeros(n + 1, np.int64)  # fluid among the first k sorted particles
        self.cells = None
        self.t = float(t)
        self.step = 0
        self.dt = 0.0
        self.dt_next = None  # symplectic: the dt of the next step, min of predictor and corrector
        self.dt_min_hits = 0
        self.timers = Counter()
        self.timing = False
        # what the run computed, independent of the machine: particle-steps (active particles
        # summed over the steps) and pair interactions (their neighbour pairs within 2h, read at
        # the first step and at every sync, times the steps until the next reading)
        self.work = Counter()
        self.pairs = None  # neighbour pairs per step at the last reading

    def _new_rates(self, n, npen, shift_sums) -> Rates:
        """The arrays the pair loop fills (physics/forces.py Rates) for n particles."""
        return Rates(np.zeros((n, 3)), np.zeros(n), np.zeros(n), npen, shift_sums)

    @property
    def shift_dr(self):
        """The shifting displacement of the step (N, 3) [m] in the current order, None without
        shifting. The advanced model's lives in the state (computed before the predictor, sorted
        with the particles after it), so it is looked up there at each use: every sort swaps the
        state's arrays with their spare buffers, and a reference kept across one is stale."""
        return self.state.aux["shift"] if self.shift_work is not None else self._fickian_dr

    def clock(self) -> dict:
        """What a checkpoint keeps of the stepper to continue bit for bit (JSON-able)."""
        return {
            "t": self.t,
            "step": self.step,
            "dt": self.dt,
            "dt_next": self.dt_next,
            "dt_min_hits": self.dt_min_hits,
            "timers": dict(self.timers),
            "work": dict(self.work),
            "pairs": self.pairs,
            **({"open_boundaries": self.open.clock()} if self.open is not None else {}),
        }

    def set_clock(self, c: dict):
        self.t, self.step, self.dt, self.dt_next = float(c["t"]), int(c["step"]), float(c["dt"]), c["dt_next"]
        self.dt_min_hits, self.timers = int(c["dt_min_hits"]), Counter(c["timers"])
        self.work, self.pairs = Counter(c.get("work", {})), c.get("pairs")
        if self.open is not None:
            self.open.set_clock(c["open_boundaries"])

    def n_active(self) -> int:
        """Active particles (they come first in the sorted order)."""
        return int(self.cells.start[-2])

    def move_walls(self, t):
        """Put the moving walls where their motion has them at time t [s]."""
        self.motions.move(self.state, self.model.grid, t)

    def sync(self):
        """Sort the state into cells (pressures from densities) and update the mDBC walls, as the
        next interaction sees them: what a measurement of the current state needs."""
        self._sort()
        if self.walls is not None:
            self.walls.update(self.state, self.cells, self.nfluid)
        self._read_pairs()

    def download(self):
        """Make the host's state current (a stepper on another device copies it back)."""

    def _read_pairs(self):
        self.pairs = int(count_neighbours(self.state.pos, self.cells, 2.0 * self.model.h)[: self.n_active()].sum())

    def _sort(self):
        st, m = self.state, self.model
        order, self.cells = sort_by_cell(st.pos, st.status == ACTIVE, m.grid)
        st.permute(order)
        count_fluid(st.kind, self.nfluid)
        pressure(m.eos, st.rho, st.p)

    def _tick(self, name, t0):
        t1 = wallclock.perf_counter()
        if self.timing:
            self.timers[name] += t1 - t0
        return t1

    def _forces(self, t0, first=True):
        """(First of a step: the open boundaries' crossings), sort, (first: the buffer values),
        walls, (first: the advanced shift), pair loop from the clock reading t0; returns the
        clock after them."""
        st, m, ob = self.state, self.model, self.open
        if first and ob is not None:
            ob.classify(st)
            t0 = self._tick("open_boundaries", t0)
        self._sort()
        t0 = self._tick("neighbours", t0)
        if first and ob is not None:
            ob.impose(st, self.cells, self.t)
            t0 = self._tick("open_boundaries", t0)
        walls = None
        if self.walls is not None:
            self.walls.update(st, self.cells, self.nfluid, first)
            t0 = self._tick("mdbc", t0)
            walls = self.walls.term(st)
        if first and self.shift_work is not None:
            advanced_shift(m.shifting, m.kernel, st, self.cells, self.shift_work)
            t0 = self._tick("shifting", t0)
        interact(st, self.cells, self.nfluid, m.pair_terms(walls, pair_term(m.shifting, st)), self.rates)
        if ob is not None:
            zero_buffer_rows(self.n_active(), st.aux["zone"], self.rates.ace)
        return self._tick("forces", t0)

    def _shifting(self, dt, t0, position=True):
        """With shifting on, add the ALE terms at dt [s] to the rates and, for the position update
        (`position`), compute the Fickian shift and the shift's corrections of the rates (taylor,
        volume, or the Fickian model's ALE terms); with hold_volume, last, remove the net volume
        rate of the density rates. Returns (the shift of the step (N, 3) [m], or None without
        shifting; the clock after it)."""
        sh, r, n = self.model.shifting, self.rates, self.n_active()
        if sh is None:
            return None, t0
        if self.ale:
            add_ale(n, self.state.kind, r.ace, r.drho, r.shift_sums, 1.0 / dt)
        if position and isinstance(sh, Fickian):
            fickian_shift(sh, dt, n, self.state.kind, self.state.vel, r.shift_sums, self.shift_dr)
        if position and self.open is not None:  # either model's shift, in the corrector's order
            zero_buffer_rows(n, self.state.aux["zone"], self.shift_dr)
        if position and self.correction:
            st = self.state
            tvel, off = (self.walls.tvel, self.walls.off) if self.walls is not None else (st.vel, self._no_dry)
            args = (st.pos, st.vel, st.rho, st.mass, st.kind, tvel, off, self.cells, self.shift_dr, r.ace, r.drho, 1.0 / dt)
            correct_shift(as_any(self.model.kernel), *args, self.correction)
        if sh.hold_volume:
            hold_volume(n, self.state.kind, self.state.rho, self.state.mass, r.drho)
        return self.shift_dr, self._tick("shifting", t0)

    def _time_step(self):
        """The CFL time step [s] of the forces just computed (not yet floored at dt_min)."""
        m = self.model
        dt = cfl_dt(*self._maxima(), m.h, m.c0, m.scene.time.cfl, m.dt_visc)
        if not math.isfinite(dt):
            raise FloatingPointError(f"non-finite time step at t = {self.t:.6g} s (step {self.step})")
        return dt

    def _maxima(self):
        """max |a| and max |v| of fluid, max vdt of all (integrators.step_maxima)."""
        r = self.rates
        return step_maxima(self.n_active(), self.state.kind, r.ace, self.state.vel, r.vdt)

    def _floored(self, dt):
        if dt < self.model.dt_min:
            self.dt_min_hits += 1
            return self.model.dt_min
        return dt

    def _particles(self):
        """What every integrator takes: the active count, the particle arrays, the rates, the limits."""
        st, r = self.state, self.rates
        return self.n_active(), st.pos, st.vel, st.rho, st.kind, st.status, r.ace, r.drho, self.model.limits

    def _zone(self):
        return self.state.aux["zone"] if self.open is not None else None

    def _predict(self, dt):
        a = self.state.aux
        symplectic_predict(dt, *self._particles(), a["pos0"], a["vel0"], a["rho_prev"], self._zone())

    def _correct(self, dt, shift):
        a = self.state.aux
        symplectic_correct(dt, *self._particles(), a["pos0"], a["vel0"], a["rho_prev"], self.rates.npen, shift, self._zone())

    def _verlet(self, dt, euler, shift):
        a = self.state.aux
        verlet_step(dt, euler, *self._particles(), a["vel_m1"], a["rho_m1"], self.rates.npen, shift, self._zone())

    def advance(self):
        """One full time step."""
        m = self.model
        t0 = self._forces(wallclock.perf_counter())
        if self.pairs is None:
            self._read_pairs()
        self.work["particle_steps"] += self.n_active()
        self.work["pair_interactions"] += self.pairs
        dt_n = self._time_step()
        t0 = self._tick("dt", t0)
        if self.integrator == "symplectic":
            # the step after the first uses the smaller dt of the previous predictor and corrector
            dt = self._floored(dt_n if self.dt_next is None else self.dt_next)
            _, t0 = self._shifting(dt, t0, position=False)
            self._predict(dt)
            if self.motions is not None:
                self.move_walls(self.t + 0.5 * dt)
            t0 = self._tick("integration", t0)
            t0 = self._forces(t0, first=False)
            self.dt_next = min(dt_n, self._time_step())
            t0 = self._tick("dt", t0)
            shift, t0 = self._shifting(dt, t0)
            self._correct(dt, shift)
        else:
            dt = self._floored(dt_n)
            shift, t0 = self._shifting(dt, t0)
            euler = (self.step + 1) % m.scene.time.verlet_steps == 0
            self._verlet(dt, euler, shift)
        if self.motions is not None:
            self.move_walls(self.t + dt)
        self._tick("integration", t0)
        self.dt = dt
        self.t += dt
        self.step += 1


def make_stepper(scene, state, hswl=None, t=0.0, walls_time=None, check_dir=None, device="cpu") -> Stepper:
    """The stepper of `scene` over `state` at time t [s]: its model (hswl [m] of the run's start
    when continuing one), walls and motions. Moving walls in the state stand at their scene
    (t = 0) positions, or with walls_time [s] where their motion has them then; normals are
    computed at those reference positions and the walls are then moved to t. With check_dir,
    mDBC normals that cannot run are refused (the report is written there): checked on the
    state, or, when walls_time finds walls that moved against others, on the scene at t = 0.
    Open boundaries start with the levels of t. device "gpu": the run on a CUDA GPU
    (run/gpu_stepper.py), refused with gpu.device.GpuUnavailable, before anything is computed
    or written, without a GPU or numba-cuda."""
    if device == "gpu":
        cuda_module()
    placed = holds_particle(state.status)
    model = make_model(scene, state.pos[placed], state.kind[placed], hswl)
    motions = make_motions(scene, state, walls_time)
    walls = make_walls(scene, model, state, reference=state.aux["pos_ref"] if motions else None)
    if walls is not None and motions is not None:
        motions.carry_normals(state)
    ob = OpenBoundaries(model, state, t) if scene.zones else None
    if device == "gpu":
        from sphcore.run.gpu_stepper import GpuStepper  # imports numba.cuda: only when asked for

        stepper = GpuStepper(model, state, walls, motions, t, ob)
    else:
        stepper = Stepper(model, state, walls, motions, t, ob)
    if motions is not None and motions.new:
        stepper.move_walls(t)
        stepper.download()  # the checks below read the host's state
    if walls is not None and check_dir is not None:
        if walls_time and motions is not None and tank_translation(scene.motion, state.kind, state.mk, walls_time) is None:
            # walls moved against others (a piston over its floor) are checked where their
            # normals are computed and checked in a fresh run: the scene at t = 0
            fresh = fresh_state(scene)
            make_walls(scene, make_model(scene, fresh.pos, fresh.kind), fresh).check(scene, fresh, check_dir)
        else:
            walls.check(scene, state, check_dir)
    return stepper
