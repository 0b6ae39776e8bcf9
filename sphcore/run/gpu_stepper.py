"""The stepper on one CUDA GPU: run/stepper.py's Stepper with the particles on the device.

The step is the CPU's (Stepper.advance, the same order of sort, forces, CFL step and
integration); what runs where differs. Every array of the state lives on the GPU between outputs
(gpu/arrays.py); the sort (gpu/sort.py), the mDBC wall update (gpu/walls.py), the pair loop
(gpu/pairs.py), the pressures, the CFL maxima and the integration (gpu/integrate.py) run there. Per step the host reads back three
maxima and the count of active particles. `sync` (an output) and `download` (a checkpoint) copy
the state back, in the device's order, which is the CPU's cell order: the host's cells are then
built as a CPU run's are, and everything that measures a state (monitors, gauges, files) reads
it as it reads a CPU run's.

What it runs is everything a CPU run does: walls, DBC or mDBC (every slip mode, no-penetration;
the ghost nodes by gpu/walls.py), fixed or moving (gpu/motion.py), Fickian or advanced shifting
(gpu/shifting.py: ALE terms, corrections and the held volume too), open boundaries (their zone
work on the host: gpu/zones.py); every kernel, viscosity, DDT model and the tensile correction,
Verlet and symplectic, periodic axes."""

from __future__ import annotations

import numpy as np
from numba import cuda

from sphcore.core.neighbours import n_ranges
from sphcore.gpu.arrays import DeviceArrays, placeholder
from sphcore.gpu.device import name as gpu_name
from sphcore.gpu.integrate import Maxima, correct, limits_args, predict, verlet
from sphcore.gpu.motion import DeviceMotions
from sphcore.gpu.pairs import WallTerm, pair_kernel, pressure_kernel
from sphcore.gpu.shifting import AdvancedShift, HoldVolume, add_ale, correct_shift, fickian_shift
from sphcore.gpu.sort import TPB, CellSort, Scan, blocks, count_fluid
from sphcore.gpu.walls import ghost_kernel, wall_constants
from sphcore.gpu.zones import zero_buffer_rows
from sphcore.physics.forces import Rates
from sphcore.physics.shifting import Advanced, Fickian
from sphcore.run.stepper import Stepper


class GpuStepper(Stepper):
    """Advances `state` under `model` on the GPU (`state` is copied there at once and back at
    each sync/download); walls: None (DBC) or walls/model.py MdbcWalls, whose host arrays are
    current after each sync (the monitors read them); open_boundaries: as Stepper's, run on the
    host (gpu/zones.py)."""

    def __init__(self, model, state, walls=None, motions=None, t=0.0, open_boundaries=None):
        super().__init__(model, state, walls, motions, t=t, open_boundaries=open_boundaries)
        self.device = gpu_name(cuda)
        n = len(state)
        self.dev = DeviceArrays(cuda, state)
        self.sorter = CellSort(model.grid, n)
        self.nq = n_ranges(model.grid.div)
        self.irho = cuda.to_device(np.zeros(n))
        self.dev_nfluid = cuda.to_device(np.zeros(n + 1, np.int64))  # its first entry stays 0
        self.fluid_flag = cuda.device_array(n, np.int64)
        self.fluid_scan = Scan(n)
        self.limits = limits_args(model.limits)
        wall_term = None
        if walls is not None:
            wall_term = WallTerm(float(model.dp), walls.npen is not None)
            self.ghosts = ghost_kernel(model.kernel, model.eos, wall_constants(walls.constants), model.dim, motions is not None)
            self.wall_out = tuple(cuda.to_device(a) for a in (walls.tvel, walls.off, walls.ghost))
        self.dev_motions = DeviceMotions(motions, state) if motions is not None else None
        if self._fickian_dr is not None:  # the Fickian shift of the step, on the device
            self._fickian_dr = cuda.to_device(self._fickian_dr)
        if self._no_dry is not None:  # the corrections' dry flags of DBC walls
            self._no_dry = cuda.to_device(self._no_dry)
        sh = model.shifting
        self.advanced = AdvancedShift(sh, model.kernel, n) if isinstance(sh, Advanced) else None
        self.hold = HoldVolume(n) if sh is not None and sh.hold_volume else None
        fickian = sh if isinstance(sh, Fickian) else None  # the advanced model's pair term is its ALE terms (self.ale)
        self.pairs_of = pair_kernel(model.kernel, model.visc, model.ddt, model.tensile, wall_term, fickian, self.ale)
        self.pressures = pressure_kernel(model.eos)
        self.maxima = Maxima()
        self._n = n

    def _new_rates(self, n, npen, shift_sums) -> Rates:
        return Rates(
            *(cuda.to_device(np.zeros(s)) for s in ((n, 3), n, n)), *(None if a is None else cuda.to_device(a) for a in (npen, shift_sums))
        )

    def n_active(self) -> int:
        return self._n

    def _tick(self, name, t0):
        if self.timing:  # launches are asynchronous: a timer waits for them
            cuda.synchronize()
        return super()._tick(name, t0)

    def _sort(self):
        d = self.dev
        self._n = self.sorter.sort(d)
        count_fluid(d["kind"], self.fluid_flag, self.dev_nfluid, self.fluid_scan)
        self.pressures[blocks(len(self.state)), TPB](d["rho"], d["p"], self.irho)

    def _update_walls(self, with_mode1):
        """The mDBC walls from their ghost nodes, on the device (walls/ghosts.py mdbc_update)."""
        d, s = self.dev, self.sorter
        args = (d["pos"], d["vel"], d["rho"], self.irho, d["p"], d["mass"], d["kind"], d["bmode"], d["normal"], d["normal_dist"])
        wall_acc = d["wall_acc"] if self.motions is not None else placeholder((1, 3), np.float64)
        args += (wall_acc, s.start, self.dev_nfluid, *s.grid, self.nq, self._n, with_mode1)
        self.ghosts[blocks(self._n), TPB](*args, *self.wall_out)

    def move_walls(self, t):
        self.dev_motions.move(self.dev, self.sorter.grid, t)

    def download(self):
        """Copy the device's state into the host's, in the device's order (a checkpoint between
        outputs continues from that order, as the GPU run does)."""
        self.dev.download(self.state)

    def sync(self):
        self._sort()
        self._read_pairs()

    def _read_pairs(self):
        """Right after a sort on the device: the host's copy, then what Stepper.sync gives a CPU
        run of it: its cells (the host's sort of a state in cell order keeps the order), its
        mDBC walls (the device's values, computed again by the same code) and its pairs."""
        self.download()
        super()._sort()
        if self.walls is not None:
            self.walls.update(self.state, self.cells, self.nfluid)
        super()._read_pairs()

    def _zones_on_host(self):
        """The open boundaries' work of a step as a CPU run does it (Stepper._forces: crossings,
        the sort, the buffers' values at t), on the host's copy of the state, which then goes
        back onto the device in the host's cell order (the device's sort keeps it)."""
        st = self.state
        self.download()
        self.open.classify(st)
        super()._sort()
        self.open.impose(st, self.cells, self.t)
        self.dev.upload(st)

    def _forces(self, t0, first=True):
        if first and self.open is not None:
            self._zones_on_host()
            t0 = self._tick("open_boundaries", t0)
        self._sort()
        t0 = self._tick("neighbours", t0)
        if self.walls is not None:
            self._update_walls(first)
            t0 = self._tick("mdbc", t0)
        if first and self.advanced is not None:
            self.advanced(self.dev, self.sorter, self.nq, self._n, self.dev["shift"])
            t0 = self._tick("shifting", t0)
        d, s, r = self.dev, self.sorter, self.rates
        n, (_, _, grid_n, period, div) = self._n, s.grid
        args = (d["pos"], d["vel"], d["rho"], self.irho, d["p"], d["mass"], d["kind"], s.start, s.cell, self.dev_nfluid)
        shift_dr = d["shift"] if self.ale else placeholder((1, 3), np.float64)  # the shift as sorted now
        args += (grid_n, div, period, self.nq, n, *self._wall_args(), *r[:3], *(self._given(a) for a in r[3:]), shift_dr)
        self.pairs_of[blocks(n), TPB](*args)
        if self.open is not None:
            zero_buffer_rows(n, d["zone"], r.ace)
        return self._tick("forces", t0)

    def _wall_args(self):
        """(tvel, off, ghost, nopen, normal, ndist) of the pair kernel: placeholders without mDBC."""
        if self.walls is None:
            return (
                placeholder((1, 3), np.float64),
                *(placeholder(1, np.bool_) for _ in range(3)),
                placeholder((1, 3), np.float64),
                placeholder(1, np.float64),
            )
        d = self.dev
        return (*self.wall_out, d["nopen"], d["normal"], d["normal_dist"])

    @staticmethod
    def _given(a):
        return a if a is not None else placeholder((1, 3), np.float64)

    @property
    def shift_dr(self):
        """Stepper.shift_dr on the device."""
        return self.dev["shift"] if self.advanced is not None else self._fickian_dr

    def _shifting(self, dt, t0, position=True):
        """Stepper._shifting on the device, in the CPU's order: the advanced
        model's ALE terms added at dt, and, for the position update, the Fickian shift (the
        advanced one is computed before the step) with the buffer particles' rows zeroed, then
        the shift's corrections (or the Fickian model's ALE terms); last, the held volume."""
        if self.model.shifting is None:
            return None, t0
        if self.ale:
            add_ale(self._n, self.dev["kind"], self.rates.ace, self.rates.drho, self.rates.shift_sums, 1.0 / dt)
        if position and self.advanced is None:
            fickian_shift(self.model.shifting, dt, self._n, self.dev["kind"], self.dev["vel"], self.rates.shift_sums, self.shift_dr)
        if position and self.open is not None:
            zero_buffer_rows(self._n, self.dev["zone"], self.shift_dr)
        if position and self.correction:
            d, r = self.dev, self.rates
            tvel, off = self.wall_out[:2] if self.walls is not None else (d["vel"], self._no_dry)
            args = (self.shift_dr, r.ace, r.drho, 1.0 / dt, self.correction)
            correct_shift(self.model.kernel, d, self.sorter, self.nq, self._n, tvel, off, *args)
        if self.hold is not None:
            self.hold(self._n, self.dev["kind"], self.dev["rho"], self.dev["mass"], self.rates.drho)
        return self.shift_dr, self._tick("shifting", t0)

    def _maxima(self):
        r = self.rates
        return self.maxima(self._n, self.dev["kind"], r.ace, self.dev["vel"], r.vdt)

    def _particles(self):
        d = self.dev
        return (d["pos"], d["vel"], d["rho"], d["kind"], d["status"], self.rates.ace, self.rates.drho)

    def _zone(self):
        return self.dev["zone"] if self.open is not None else None

    def _predict(self, dt):
        d = self.dev
        predict(dt, self._n, self._particles(), self.limits, d["pos0"], d["vel0"], d["rho_prev"], self._zone())

    def _correct(self, dt, shift):
        d = self.dev
        correct(dt, self._n, self._particles(), self.limits, d["pos0"], d["vel0"], d["rho_prev"], self.rates.npen, shift, self._zone())

    def _verlet(self, dt, euler, shift):
        d = self.dev
        verlet(dt, euler, self._n, self._particles(), self.limits, d["vel_m1"], d["rho_m1"], self.rates.npen, shift, self._zone())

    def nbytes(self) -> int:
        """Bytes of GPU memory the run holds (state, spares, sort, rates, walls, motions, shifting)."""
        own = (*(r for r in self.rates if r is not None), self.irho, self.dev_nfluid, self.fluid_flag)
        own += self.wall_out if self.walls is not None else ()
        own += tuple(a for a in (self._fickian_dr, self._no_dry) if a is not None)
        parts = (self.dev, self.sorter, self.fluid_scan, self.advanced, self.hold, self.dev_motions)
        return sum(x.nbytes() for x in parts if x is not None) + sum(int(a.nbytes) for a in own)
