"""Particle shifting on the GPU, one thread per particle running physics/shifting.py's,
shifting_advanced.py's and shift_corrections.py's own steps: the Fickian shift from the sums the pair kernel
gathered (gpu/pairs.py, the `shift` term), the advanced model's ALE terms added from that
kernel's sums once dt is known, the shift's corrections (and the Fickian model's ALE terms) in
one neighbour pass once the shift is known, the held volume (block sums, then the blocks' sums
in order), and the advanced model's two passes before the step (class_pair, candidate_class,
in_umbrella over a particle's neighbours, then surface_pair over the surface particles near
it), gathering over the neighbour ranges in the CPU's order (core/neighbours.py cell_range).
The kernels are built per term (memoised; its floats enter as constants)."""

import functools
import math

import numpy as np
from numba import cuda, float64

from sphcore.core.codes import FLUID
from sphcore.core.kernels import kernel_f
from sphcore.core.neighbours import cell_range, image_offset
from sphcore.gpu.sort import TPB, Scan, blocks
from sphcore.physics.shift_corrections import (
    NO_CORRECTION,
    correction_pair,
    hold_particle,
    skips_correction,
    store_correction,
    volume_rates,
)
from sphcore.physics.shifting import add_ale_particle, fickian_particle
from sphcore.physics.shifting_advanced import (
    INTERIOR,
    NO_CLASS_SUMS,
    NONE,
    SURFACE,
    candidate_class,
    class_pair,
    in_umbrella,
    no_surface_sums,
    shift_begins,
    store_class,
    store_shift,
    surface_pair,
)


@functools.cache
def _fickian(term):
    @cuda.jit
    def fickian(scale, n, kind, vel, sums, dr):
        i = cuda.grid(1)
        if i < n:
            fickian_particle(term, scale, i, kind, vel, sums, dr)

    return fickian


def fickian_shift(term, dt, n, kind, vel, sums, dr):
    """physics/shifting.py fickian_shift on device arrays: dr (N, 3) [m], the Fickian shift of the
    first n particles over dt [s]."""
    _fickian(term)[blocks(n), TPB](term.ah * dt, n, kind, vel, sums, dr)


@cuda.jit
def _add_ale(n, kind, ace, drho, sums, inv_dt):
    i = cuda.grid(1)
    if i < n:
        add_ale_particle(i, kind, ace, drho, sums, inv_dt)


def add_ale(n, kind, ace, drho, sums, inv_dt):
    """physics/shifting.py add_ale on device arrays: the ALE sums (N, 4) of the first n particles
    added to their rates at 1/dt [1/s]."""
    _add_ale[blocks(n), TPB](n, kind, ace, drho, sums, inv_dt)


@functools.cache
def _correction(kernel):
    s2 = 4.0 * kernel.h * kernel.h

    @cuda.jit
    def correct(pos, vel, rho, mass, kind, tvel, off, start, cell, n, div, period, nq, n_active, dr, ace, drho, inv_dt, mode):
        i = cuda.grid(1)
        if i >= n_active or skips_correction(mode, i, kind, dr):
            return
        xi, yi, zi = pos[i, 0], pos[i, 1], pos[i, 2]
        nx, ny = n[0], n[1]
        c = cell[i]
        cx, cy, cz = c % nx, (c // nx) % ny, c // (nx * ny)
        sums = NO_CORRECTION
        for q in range(nq):
            first, end, ix, iy, iz, on = cell_range(q, cx, cy, cz, start, n, div, period)
            if not on:
                continue
            sx, sy, sz = ix * period[0], iy * period[1], iz * period[2]
            for j in range(first, end):
                dx, dy, dz, r2 = image_offset(xi, yi, zi, pos, j, sx, sy, sz)
                if r2 >= s2 or j == i:
                    continue
                vF = mass[j] / rho[j] * kernel_f(kernel, math.sqrt(r2))
                sums = correction_pair(sums, mode, i, j, kind, vel, rho, tvel, off, dr, vF, dx, dy, dz)
        store_correction(i, ace, drho, inv_dt, sums)

    return correct


def correct_shift(kernel, d, sorter, nq, n_active, tvel, off, dr, ace, drho, inv_dt, mode):
    """physics/shift_corrections.py correct_shift on the device: the shift dr's corrections of the
    rates (ace, drho) of the first n_active sorted particles at inv_dt [1/s]; d: the state's
    device arrays (gpu/arrays.py), sorter: its CellSort, tvel/off: the walls' slip velocity and
    dry flags (the velocities and no dry wall under DBC)."""
    _, _, grid_n, period, div = sorter.grid
    args = (d["pos"], d["vel"], d["rho"], d["mass"], d["kind"], tvel, off, sorter.start, sorter.cell, grid_n, div, period, nq, n_active)
    _correction(kernel)[blocks(n_active), TPB](*args, dr, ace, drho, inv_dt, mode)


@cuda.jit
def _volume_blocks(n, kind, rho, mass, drho, part):
    """Each block's sums of m drho / rho^2 and m / rho over its particles, into part[:, block]."""
    q = cuda.shared.array((2, TPB), float64)
    t = cuda.threadIdx.x
    i = cuda.grid(1)
    a, b = 0.0, 0.0
    if i < n:
        a, b = volume_rates(i, kind, rho, mass, drho)
    q[0, t] = a
    q[1, t] = b
    cuda.syncthreads()
    s = TPB // 2
    while s > 0:
        if t < s:
            q[0, t] += q[0, t + s]
            q[1, t] += q[1, t + s]
        cuda.syncthreads()
        s //= 2
    if t == 0:
        part[0, cuda.blockIdx.x] = q[0, 0]
        part[1, cuda.blockIdx.x] = q[1, 0]


@cuda.jit
def _volume_rate(nb, part, k):
    """k[0] = the net volume rate over the volume [1/s], the blocks' sums added in block order."""
    if cuda.grid(1) == 0:
        net, vol = 0.0, 0.0
        for b in range(nb):
            net += part[0, b]
            vol += part[1, b]
        k[0] = net / vol


@cuda.jit
def _hold(n, kind, rho, drho, k):
    i = cuda.grid(1)
    if i < n:
        hold_particle(i, kind, rho, drho, k[0])


class HoldVolume:
    """physics/shift_corrections.py hold_volume on the device for up to n particles: the same sums
    in another order (blocks of TPB, then the blocks in order), so the same bits from run to run
    on one device, not the CPU's to the last bit."""

    def __init__(self, n):
        self.part = cuda.device_array((2, blocks(n)), np.float64)
        self.k = cuda.device_array(1, np.float64)

    def __call__(self, n, kind, rho, mass, drho):
        nb = blocks(n)
        _volume_blocks[nb, TPB](n, kind, rho, mass, drho, self.part)
        _volume_rate[1, 1](nb, self.part, self.k)
        _hold[nb, TPB](n, kind, rho, drho, self.k)

    def nbytes(self) -> int:
        return int(self.part.nbytes + self.k.nbytes)


@functools.cache
def _advanced(term, kernel):
    """The advanced model's kernels (classify, is_surface, shift) for this term and kernel."""
    h = term.h
    s2 = 4.0 * h * h

    @cuda.jit
    def classify(pos, rho, mass, kind, start, cell, n, div, period, nq, n_active, gradc, normal, cls, touch):
        i = cuda.grid(1)
        if i >= n_active:
            return
        cls[i] = NONE
        if kind[i] != FLUID:
            return
        xi, yi, zi = pos[i, 0], pos[i, 1], pos[i, 2]
        c = cell[i]
        cx, cy, cz = c % n[0], (c // n[0]) % n[1], c // (n[0] * n[1])
        sums = NO_CLASS_SUMS
        for q in range(nq):
            first, end, ix, iy, iz, on = cell_range(q, cx, cy, cz, start, n, div, period)
            if on:
                for j in range(first, end):
                    dx, dy, dz, r2 = image_offset(xi, yi, zi, pos, j, ix * period[0], iy * period[1], iz * period[2])
                    if r2 < s2 and j != i:
                        sums = class_pair(term, kernel, sums, j, kind, mass, rho, dx, dy, dz, r2)
        k, nx, ny, nz = candidate_class(term, sums)
        if k == SURFACE:
            for q in range(nq):
                first, end, ix, iy, iz, on = cell_range(q, cx, cy, cz, start, n, div, period)
                if on and k == SURFACE:
                    for j in range(first, end):
                        dx, dy, dz, r2 = image_offset(xi, yi, zi, pos, j, ix * period[0], iy * period[1], iz * period[2])
                        if r2 < s2 and j != i and k == SURFACE and in_umbrella(h, nx, ny, nz, dx, dy, dz, r2):
                            k = INTERIOR  # fluid beyond it
        store_class(i, sums, k, nx, ny, nz, gradc, normal, cls, touch)

    @cuda.jit
    def is_surface(cls, flag):
        k = cuda.grid(1)
        if k < cls.size:
            flag[k] = cls[k] == SURFACE

    @cuda.jit
    def shift(pos, rho, mass, kind, start, cell, n, div, period, nq, n_active, gradc, normal, cls, touch, nsurf, dr):
        i = cuda.grid(1)
        if i >= n_active or not shift_begins(i, kind, cls, touch, dr):
            return
        xi, yi, zi = pos[i, 0], pos[i, 1], pos[i, 2]
        c = cell[i]
        cx, cy, cz = c % n[0], (c // n[0]) % n[1], c // (n[0] * n[1])
        surface_i = cls[i] == SURFACE
        sums = no_surface_sums(h)
        for q in range(nq):
            first, end, ix, iy, iz, on = cell_range(q, cx, cy, cz, start, n, div, period)
            if on and nsurf[end] > nsurf[first]:  # only surface particles count
                for j in range(first, end):
                    dx, dy, dz, r2 = image_offset(xi, yi, zi, pos, j, ix * period[0], iy * period[1], iz * period[2])
                    if r2 < s2 and j != i:
                        sums = surface_pair(kernel, sums, i, j, surface_i, kind, cls, mass, rho, normal, r2)
        store_shift(term, i, sums, cls, touch, gradc, normal, dr)

    return classify, is_surface, shift


class AdvancedShift:
    """physics/shifting_advanced.py advanced_shift on the device for n particles, with its work arrays."""

    def __init__(self, term, kernel, n: int):
        self.term, self.kernel = term, kernel
        self.gradc, self.normal = cuda.to_device(np.zeros((n, 3))), cuda.to_device(np.zeros((n, 3)))
        self.cls, self.touch = cuda.to_device(np.zeros(n, np.int8)), cuda.to_device(np.zeros(n, np.int8))
        self.flag = cuda.to_device(np.zeros(n, np.int64))
        self.nsurf = cuda.to_device(np.zeros(n + 1, np.int64))  # its first entry stays 0
        self.scan = Scan(n)

    def __call__(self, arrays, sorter, nq, n_active, dr):
        """The shift at the current sorted positions into dr (N, 3) [m]; sorter: gpu/sort.py
        CellSort after this step's sort."""
        classify, is_surface, shift = _advanced(self.term, self.kernel)
        a, (_, _, n, period, div) = arrays, sorter.grid
        common = (a["pos"], a["rho"], a["mass"], a["kind"], sorter.start, sorter.cell, n, div, period, nq, n_active)
        work = (self.gradc, self.normal, self.cls, self.touch)
        classify[blocks(n_active), TPB](*common, *work)
        is_surface[blocks(self.cls.size), TPB](self.cls, self.flag)
        self.scan(self.flag, self.nsurf[1:])
        shift[blocks(n_active), TPB](*common, *work, self.nsurf, dr)

    def nbytes(self) -> int:
        own = (self.gradc, self.normal, self.cls, self.touch, self.flag, self.nsurf)
        return sum(int(b.nbytes) for b in own) + self.scan.nbytes()
