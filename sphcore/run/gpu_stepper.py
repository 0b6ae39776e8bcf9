"""The stepper on one CUDA GPU: run/stepper.py's Stepper with the particles on the device.

The step is the CPU's (Stepper.advance, the same order of sort, forces, CFL step and
integration); what runs where differs. Every array of the state lives on the GPU between outputs
(gpu/arrays.py); the sort (gpu/sort.py), the pair loop (gpu/pairs.py), the pressures, the CFL
maxima and the integration (gpu/integrate.py) run there. Per step the host reads back three
maxima and the count of active particles. `sync` (an output) and `download` (a checkpoint) copy
the state back, in the device's order, which is the CPU's cell order: the host's cells are then
built as a CPU run's are, and everything that measures a state (monitors, gauges, files) reads
it as it reads a CPU run's.

What it runs is what gpu/device.py `unsupported` does not list: DBC walls that do not move, no
shifting, no open boundaries; every kernel, viscosity, DDT model and the tensile correction,
Verlet and symplectic, periodic axes."""

from __future__ import annotations

import numpy as np
from numba import cuda

from sphcore.gpu.arrays import DeviceArrays
from sphcore.gpu.device import name as gpu_name
from sphcore.gpu.integrate import Maxima, correct, limits_args, predict, verlet
from sphcore.gpu.pairs import pair_kernel, pressure_kernel
from sphcore.gpu.sort import TPB, CellSort, blocks, count_fluid
from sphcore.physics.forces import Rates
from sphcore.run.stepper import Stepper


class GpuStepper(Stepper):
    """Advances `state` under `model` on the GPU (`state` is copied there at once and back at
    each sync/download)."""

    def __init__(self, model, state, t=0.0):
        super().__init__(model, state, t=t)
        self.device = gpu_name(cuda)
        n = len(state)
        self.dev = DeviceArrays(cuda, state)
        self.sorter = CellSort(model.grid, n)
        self.irho = cuda.to_device(np.zeros(n))
        self.dev_nfluid = cuda.to_device(np.zeros(n + 1, np.int64))  # its first entry stays 0
        self.fluid_flag = cuda.device_array(n, np.int64)
        self.limits = limits_args(model.limits)
        self.pairs_of = pair_kernel(model.kernel, model.visc, model.ddt, model.tensile)
        self.pressures = pressure_kernel(model.eos)
        self.maxima = Maxima()
        self._n = n

    def _new_rates(self, n, npen, shift_sums) -> Rates:
        return Rates(cuda.to_device(np.zeros((n, 3))), cuda.to_device(np.zeros(n)), cuda.to_device(np.zeros(n)), None, None)

    def n_active(self) -> int:
        return self._n

    def _tick(self, name, t0):
        if self.timing:  # launches are asynchronous: a timer waits for them
            cuda.synchronize()
        return super()._tick(name, t0)

    def _sort(self):
        d = self.dev
        self._n = self.sorter.sort(d)
        count_fluid(d["kind"], self.fluid_flag, self.dev_nfluid)
        self.pressures[blocks(len(self.state)), TPB](d["rho"], d["p"], self.irho)

    def download(self):
        """Copy the device's state into the host's, in the device's order (a checkpoint between
        outputs continues from that order, as the GPU run does)."""
        self.dev.download(self.state)

    def sync(self):
        self._sort()
        self._read_pairs()

    def _read_pairs(self):
        """Right after a sort on the device: the host's copy, its cells (the host's sort of a
        state in cell order keeps the order) and its neighbour pairs."""
        self.download()
        super()._sort()
        super()._read_pairs()

    def _forces(self, t0, first=True):
        self._sort()
        t0 = self._tick("neighbours", t0)
        d, s = self.dev, self.sorter
        n, (_, _, grid_n, period, div) = self._n, s.grid
        args = (d["pos"], d["vel"], d["rho"], self.irho, d["p"], d["mass"], d["kind"], s.start, s.cell, self.dev_nfluid)
        args += (grid_n, div, period, n)
        self.pairs_of[blocks(n), TPB](*args, *self.rates[:3])
        return self._tick("forces", t0)

    def _maxima(self):
        r = self.rates
        return self.maxima(self._n, self.dev["kind"], r.ace, self.dev["vel"], r.vdt)

    def _particles(self):
        d = self.dev
        return (d["pos"], d["vel"], d["rho"], d["kind"], d["status"], self.rates.ace, self.rates.drho)

    def _predict(self, dt):
        d = self.dev
        predict(dt, self._n, self._particles(), self.limits, d["pos0"], d["vel0"], d["rho_prev"])

    def _correct(self, dt, shift):
        d = self.dev
        correct(dt, self._n, self._particles(), self.limits, d["pos0"], d["vel0"], d["rho_prev"])

    def _verlet(self, dt, euler, shift):
        d = self.dev
        verlet(dt, euler, self._n, self._particles(), self.limits, d["vel_m1"], d["rho_m1"])

    def nbytes(self) -> int:
        """Bytes of GPU memory the run holds (state, spares, sort, rates)."""
        own = (*self.rates[:3], self.irho, self.dev_nfluid, self.fluid_flag)
        return self.dev.nbytes() + self.sorter.nbytes() + sum(int(a.nbytes) for a in own)
