"""The GPU stepper (run/gpu_stepper.py, gpu/) under numba's CUDA simulator (tests/gpu/conftest.py;
CI has no GPU): the scan, the cell sort, and whole runs against the CPU stepper.

In the simulator the kernels run the CPU's shared physics functions in plain Python with the
same arithmetic, and every pass but the pair loop visits the neighbours in the CPU's order, so
those compare exactly. The pair kernel gathers each particle's neighbours, where the CPU
evaluates each pair once and adds it to both particles (physics/forces.py): the same terms
summed in another order, so whole runs agree to rounding (RTOL below, 80 times what they
differ by; a neighbour missed or a term left out moves them by orders of magnitude more).
On a GPU the arithmetic differs in rounding too (fused multiply-adds, the device's pow), which
tests/gpu/test_gpu_device.py bounds.
The simulator runs a few thousand threads a second: the scenes here have about 100 particles
and the runs a few steps."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest
import xarray as xr

from sphcore.config.scene import load_scene
from sphcore.core.neighbours import make_grid, sort_by_cell
from sphcore.gpu.device import simulated
from sphcore.run.loop import Run

pytestmark = pytest.mark.skipif(not simulated(), reason="the simulator tests (SPHCORE_TEST_GPU=device runs test_gpu_device.py)")

TANK_2D = """
name: tiny_dambreak_2d
dim: 2
dp: 0.025
domain: {min: [-0.1, -0.1], max: [0.5, 0.4]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.02}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [0.4, 0.3], hollow: true, faces: [xmin, xmax, ymin], layers: 1}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [0.125, 0.2]}
time: {tmax: 0.1, output_interval: 0.02, cfl: 0.2, integrator: symplectic}
output: {vtk: false}
gauges:
  - {name: front, type: front, axis: x}
  - {name: p_wall, type: pressure, point: [0.01, 0.05], kclimit: 0.2}
"""
# periodic along x (the gather's wrapped rows), laminar viscosity, a body force, Verlet
CHANNEL_2D = """
name: tiny_channel_2d
dim: 2
dp: 0.01
domain: {min: [0.0, -0.03], max: [0.1, 0.07], periodic: [x]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 1.0, gravity: [0.0, 0.0]}
sph: {kernel: cubic, coefh: 1.0, tensile_correction: true}
physics:
  viscosity: {model: laminar, nu: 1.0e-3}
  density_diffusion: {model: molteni, delta: 0.1}
  body_force: [0.5, 0.0]
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [0.1, 0.04], hollow: true, faces: [ymin, ymax], layers: 1}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [0.1, 0.04]}
initial: {density: uniform}
time: {tmax: 1.0, output_interval: 0.01, integrator: verlet, verlet_steps: 2}
output: {vtk: false}
"""
TANK_3D = """
name: tiny_dambreak_3d
dim: 3
dp: 0.03
domain: {min: [-0.05, -0.05, -0.05], max: [0.26, 0.17, 0.2]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.1}
  density_diffusion: {model: fourtakas_full, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0, 0.0], max: [0.21, 0.12, 0.15], hollow: true,
     faces: [xmin, xmax, ymin, ymax, zmin], layers: 1}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0, 0.0], max: [0.06, 0.12, 0.09]}
time: {tmax: 0.1, output_interval: 0.02, cfl: 0.2, integrator: symplectic}
output: {vtk: false}
"""
# open boundaries: a fixed inflow (the buffer's velocity and density imposed) into a channel
# whose fluid already moves at it, out through an outlet that extrapolates both; at u = c0 / 10
# and CFL 1 the first rows cross the openings in the fourth step, the fifth finds them (created,
# converted, removed)
OPEN_2D = """
name: tiny_open_channel_2d
dim: 2
dp: 0.02
domain: {min: [-0.1, -0.08], max: [0.22, 0.14]}
fluid: {rho0: 1000.0, c0: 10.0, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.05}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [-0.08, 0.0], max: [0.2, 0.06], hollow: true, faces: [ymin, ymax], layers: 2}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [0.12, 0.06], velocity: [1.0, 0.0]}
open_boundaries:
  capacity: 24
  zones:
    - {name: inlet, mk: 10, box: {min: [-0.06, 0.0], max: [0.0, 0.06]}, direction: +x,
       velocity: {mode: fixed, value: 1.0}, density: {mode: extrapolated}}
    - {name: outlet, mk: 11, box: {min: [0.12, 0.0], max: [0.18, 0.06]}, direction: -x,
       velocity: {mode: extrapolated}, density: {mode: fixed, pressure: 0.0}}
initial: {density: uniform}
time: {tmax: 0.1, output_interval: 0.02, cfl: 1.0, integrator: symplectic}
output: {vtk: false}
"""
SCENES = {"tank_2d": TANK_2D, "channel_2d": CHANNEL_2D, "tank_3d": TANK_3D, "open_2d": OPEN_2D}


def scene(tmp_path, name, overrides=()):
    path = tmp_path / f"{name}.yaml"
    path.write_text(textwrap.dedent(SCENES[name]))
    return load_scene(path, list(overrides))


def steps(tmp_path, name, n):
    """tmax for about n steps of the scene (its first dt, times n)."""
    run = Run(scene(tmp_path, name), tmp_path / "probe")
    run.stepper.sync()
    return n * run.stepper._time_step()


# the runs here differ by at most 1.3e-14 of a variable's largest magnitude after their few
# steps (the pressure; the CPU's symmetric pair loop against the simulator's gather): RTOL
# leaves 80 times that
RTOL = 1e-12


def assert_agree(x, y, what):
    """Integers and flags the same; floats within RTOL of the largest magnitude of x, NaN where
    the other is NaN."""
    if not np.issubdtype(x.dtype, np.floating):
        assert np.array_equal(x, y), what
        return
    assert np.array_equal(np.isnan(x), np.isnan(y)), f"{what}: NaN"
    scale = np.nanmax(np.abs(x), initial=0.0)
    diff = np.nanmax(np.abs(x - y), initial=0.0)
    assert diff <= RTOL * scale, f"{what} differs by {diff:.3g} of {scale:.3g}"


def assert_same_files(a, b):
    """Every variable of state.nc and monitors.nc of run dirs a and b, to rounding (assert_agree)."""
    for f in ("state.nc", "monitors.nc"):
        with xr.open_dataset(a / f) as da, xr.open_dataset(b / f) as db:
            assert set(da.data_vars) == set(db.data_vars)
            for v in da.data_vars:
                assert_agree(da[v].values, db[v].values, f"{f}: {v}")


@pytest.mark.parametrize("n", [1, 31, 32, 33, 32 * 32 + 5])
def test_the_scan_sums_across_blocks(n):
    from numba import cuda

    from sphcore.gpu.sort import Scan

    scan = Scan(n)
    for seed in (n, n + 1):  # twice: the block sums of the first scan must not leak into the next
        a = np.random.default_rng(seed).integers(0, 9, n).astype(np.int64)
        d = cuda.to_device(a)
        scan(d, d)
        assert np.array_equal(d.copy_to_host(), np.cumsum(a))


@pytest.mark.parametrize("dim, periodic", [(2, (False, False, False)), (3, (True, False, False))])
def test_the_cell_sort_gives_the_cpus_order(dim, periodic):
    """The order, cell starts and cells of the GPU's sort are those of the CPU's counting sort
    (stable, inactive particles last), from an arbitrary previous order."""
    from numba import cuda

    from sphcore.core.state import State
    from sphcore.gpu.arrays import DeviceArrays
    from sphcore.gpu.sort import CellSort

    rng = np.random.default_rng(dim)
    n = 300
    pos = np.zeros((n, 3))
    pos[:, :dim] = rng.uniform(0.0, 1.0, (n, dim))
    grid = make_grid([0.0] * 3, [1.0, 1.0, 1.0 if dim == 3 else 0.0], 0.25, periodic, (3, 1, 1) if dim == 3 else (1, 1, 1))
    st = State.from_particles(pos, np.zeros((n, 3)), np.full(n, 1000.0), 1.0, np.zeros(n), np.zeros(n))
    st.status[rng.choice(n, 20, replace=False)] = 1
    order, cells = sort_by_cell(st.pos, st.status == 0, grid)
    d = DeviceArrays(cuda, st)
    sort = CellSort(grid, n)
    n_active = sort.sort(d)
    assert n_active == n - 20
    assert np.array_equal(sort.order.copy_to_host(), order)
    assert np.array_equal(sort.start.copy_to_host(), cells.start)
    assert np.array_equal(sort.cell.copy_to_host(), cells.cell)
    assert np.array_equal(d["idp"].copy_to_host(), st.idp[order])


def disordered_block(columns, rows, seed, dp=0.01):
    """A 2D block of fluid, `columns` x `rows` particles dp apart jittered by up to 0.3 dp, over
    two rows of wall particles: (dp, h = 1.2 sqrt(2) dp, the generator, pos (N, 3), kind)."""
    rng = np.random.default_rng(seed)
    xs, ys = np.meshgrid(np.arange(columns) * dp, np.arange(-2, rows) * dp)
    pos = np.zeros((xs.size, 3))
    pos[:, 0], pos[:, 1] = xs.ravel(), ys.ravel()
    kind = np.where(pos[:, 1] < 0.0, 1, 0)
    pos[kind == 0, :2] += rng.uniform(-0.3, 0.3, ((kind == 0).sum(), 2)) * dp
    return dp, 1.2 * dp * np.sqrt(2.0), rng, pos, kind


def test_the_advanced_shifts_passes_give_the_cpus_classes_and_shift():
    """The advanced model's two passes on the GPU (gpu/shifting.py AdvancedShift) against the
    CPU's (physics/shifting.py advanced_shift) on a disordered 2D block of fluid over a wall
    row, whose jitter leaves surface candidates that the umbrella test turns interior: classes,
    normals, grad C, wall contacts and the shift, bit for bit."""
    from numba import cuda

    from sphcore.core.kernels import make_kernel
    from sphcore.core.neighbours import n_ranges
    from sphcore.core.state import State
    from sphcore.gpu.arrays import DeviceArrays
    from sphcore.gpu.shifting import AdvancedShift
    from sphcore.gpu.sort import CellSort
    from sphcore.physics.shifting import make_shifting
    from sphcore.physics.shifting_advanced import INTERIOR, SURFACE, advanced_shift, advanced_work

    dp, h, rng, pos, kind = disordered_block(12, 8, seed=7)
    st = State.from_particles(pos, np.zeros_like(pos), np.full(len(pos), 1000.0), 0.1, kind, np.zeros(len(pos)))
    grid = make_grid([-0.05, -0.05, 0.0], [0.17, 0.13, 0.0], 2 * h, (False, False, False))
    order, cells = sort_by_cell(st.pos, st.status == 0, grid)
    st.permute(order)
    spec = {"model": "advanced", "coefficient": None, "free_surface_threshold": None, "particles": "all"}
    term = make_shifting({**spec, "neighbours": "fluid_and_walls", "correction": "none", "hold_volume": False, "ale": False}, h, dp, 2)
    kernel = make_kernel("cubic", h, 2)  # the kernel of the channel's advanced run: compiled once
    st.aux["shift"] = np.zeros((len(st), 3))
    work = advanced_work(len(st))
    advanced_shift(term, kernel, st, cells, work)
    d = DeviceArrays(cuda, st)
    sort = CellSort(grid, len(st))
    sort.sort(d)  # the state is in cell order already: the order stays
    gpu = AdvancedShift(term, kernel, len(st))
    gpu(d, sort, n_ranges(grid.div), len(st), d["shift"])
    cls = work[2]
    assert (cls == SURFACE).sum() > 5 and (cls == INTERIOR).sum() > 20
    assert np.array_equal(gpu.cls.copy_to_host(), cls)
    for dev, host in ((gpu.gradc, work[0]), (gpu.normal, work[1]), (gpu.touch, work[3]), (d["shift"], st.aux["shift"])):
        assert np.array_equal(dev.copy_to_host(), host)
    assert np.abs(st.aux["shift"]).max() > 0.0


@pytest.mark.parametrize("mode", ["taylor", "volume", "full_ale"])
def test_the_shifts_corrections_on_the_gpu_are_the_cpus(mode):
    """The pass after the shift (gpu/shifting.py correct_shift against physics/shift_corrections.py)
    on a disordered 2D block of fluid over two wall rows, one of them dry, with random velocities,
    densities and shifts: the corrected rates bit for bit, for each mode."""
    from numba import cuda

    from sphcore.core.kernels import make_kernel
    from sphcore.core.neighbours import n_ranges
    from sphcore.core.state import State
    from sphcore.gpu.arrays import DeviceArrays
    from sphcore.gpu.shifting import correct_shift as gpu_correct
    from sphcore.gpu.sort import CellSort
    from sphcore.physics.shift_corrections import CORRECTION, FULL_ALE, correct_shift

    dp, h, rng, pos, kind = disordered_block(10, 6, seed=11)
    n = len(pos)
    vel = np.zeros((n, 3))
    vel[:, :2] = rng.uniform(-0.1, 0.1, (n, 2))
    st = State.from_particles(pos, vel, rng.uniform(990.0, 1010.0, n), 0.1, kind, np.zeros(n))
    grid = make_grid([-0.05, -0.05, 0.0], [0.15, 0.11, 0.0], 2 * h, (False, False, False))
    order, cells = sort_by_cell(st.pos, st.status == 0, grid)
    st.permute(order)
    dr = np.zeros((n, 3))
    dr[:, :2] = rng.uniform(-1e-4, 1e-4, (n, 2)) * (st.kind[:, None] == 0)
    dr[rng.choice(n, 10, replace=False)] = 0.0  # some not shifted (taylor skips them)
    tvel = rng.uniform(-0.1, 0.1, (n, 3))
    off = (st.kind == 1) & (st.pos[:, 1] < -1.5 * dp)  # the lower wall row dry
    code = FULL_ALE if mode == "full_ale" else CORRECTION[mode]
    kernel = make_kernel("cubic", h, 2)
    ace, drho = rng.normal(0.0, 1.0, (n, 3)), rng.normal(0.0, 1.0, n)
    cpu_ace, cpu_drho = ace.copy(), drho.copy()
    correct_shift(kernel, st.pos, st.vel, st.rho, st.mass, st.kind, tvel, off, cells, dr, cpu_ace, cpu_drho, 1.0e3, code)
    d = DeviceArrays(cuda, st)
    sort = CellSort(grid, n)
    sort.sort(d)  # the state is in cell order already: the order stays
    dev = [cuda.to_device(a) for a in (tvel, off, dr, ace, drho)]
    gpu_correct(kernel, d, sort, n_ranges(grid.div), n, *dev, 1.0e3, code)
    assert np.array_equal(cpu_ace, ace) == (mode == "volume") and not np.array_equal(cpu_drho, drho)  # volume: continuity only
    assert np.array_equal(dev[3].copy_to_host(), cpu_ace) and np.array_equal(dev[4].copy_to_host(), cpu_drho)


def test_the_held_volume_on_the_gpu_is_the_cpus_to_rounding():
    """gpu/shifting.py HoldVolume against physics/shift_corrections.py hold_volume on 3000 random
    particles (many blocks): the density rates within 1e-12 of the largest (the sums are added in
    another order: blocks, then the blocks' sums) and the fluid's net volume rate removed."""
    from numba import cuda

    from sphcore.gpu.shifting import HoldVolume
    from sphcore.physics.shift_corrections import hold_volume

    n, rng = 3000, np.random.default_rng(5)
    kind = (rng.random(n) < 0.2).astype(np.int32)  # a fifth walls, which keep their rates
    rho, mass, drho = rng.uniform(990.0, 1010.0, n), rng.uniform(0.09, 0.11, n), rng.normal(0.5, 1.0, n)
    cpu = drho.copy()
    hold_volume(n, kind, rho, mass, cpu)
    dev = cuda.to_device(drho)
    HoldVolume(n)(n, *(cuda.to_device(a) for a in (kind, rho, mass)), dev)
    gpu = dev.copy_to_host()
    fl = kind == 0
    assert np.abs(gpu - cpu).max() < 1e-12 * np.abs(drho).max() and np.array_equal(gpu[~fl], drho[~fl])
    net = lambda r: np.sum(mass[fl] * r[fl] / rho[fl] ** 2)  # noqa: E731 (the fluid's volume rate, m^3/s)
    scale = np.sum(mass[fl] * np.abs(drho[fl]) / rho[fl] ** 2)
    assert abs(net(drho)) > 0.1 * scale and abs(net(gpu)) < 1e-12 * scale


def test_each_cell_gets_its_particles_back_in_their_previous_order():
    """The scatter leaves a cell's particles in the order its atomics came in (the simulator's
    happen to come in order); the per-cell pass puts them back in ascending previous index."""
    from numba import cuda

    from sphcore.gpu.sort import TPB, _order_cells, blocks

    start = np.array([0, 3, 3, 7, 8], np.int64)
    order = cuda.to_device(np.array([2, 0, 1, 6, 4, 5, 3, 7], np.int64))
    _order_cells[blocks(4), TPB](cuda.to_device(start), order)
    assert order.copy_to_host().tolist() == [0, 1, 2, 3, 4, 5, 6, 7]


MDBC = ["boundary.default.method=mdbc"]
NOPEN = "boundary.default.no_penetration=true"
ROCKING = "motion=[{mk: [0], type: rotation, center: [0.2, 0.0], amplitude: 0.05, frequency: 2.0, phase: 1.0}]"
FICKIAN, ADVANCED = "physics.shifting={model: fickian}", "physics.shifting={model: advanced}"
ADVANCED_ALE = "physics.shifting={model: advanced, ale: true}"
# in the default suite one combined run with the terms of a default row of
# tests/integration/test_term_matrix.py (so that its CPU run compiles nothing of its own: the
# default suite stays under 15 minutes), the open channel (DBC, Fickian, Verlet: another default
# row's terms) and the runs of the resume and checkpoint tests (default rows' terms too); the
# rest with -m slow
slow = pytest.mark.slow
# the term matrix's default rows whose terms the default runs here share
MATRIX_MDBC1_ALE = [
    *MDBC, "boundary.default.slip=1", "physics.viscosity.model=artificial", "physics.viscosity.alpha=0.02",
    "physics.density_diffusion.model=fourtakas_full", "sph.kernel=cubic", "sph.tensile_correction=false",
]  # fmt: skip
BOBBING = "motion=[{mk: [0], type: sinusoidal, amplitude: [0.0, 0.002], frequency: 5.0}]"
# (scene, steps, settings) of the runs compared, by what each adds
RUNS = [
    # symplectic, Wendland, artificial viscosity, Fourtakas DDT
    pytest.param("tank_2d", 3, [], id="dbc-2d", marks=slow),
    # periodic x, Verlet with its Euler step, cubic spline, laminar viscosity, Molteni DDT, the
    # tensile correction
    pytest.param("channel_2d", 4, [], id="dbc-periodic-verlet", marks=slow),
    # mDBC slip 2 (gpu/walls.py and the walls' part of the pair kernel) with no-penetration in the
    # symplectic corrector, the tank rocking (gpu/motion.py: its normals turn, its accelerations
    # enter the walls' pressure) and Fickian shifting (gpu/shifting.py) that spares the
    # particles near walls
    pytest.param(
        "tank_2d",
        3,
        [*MDBC, "boundary.default.slip=2", NOPEN, ROCKING, FICKIAN, "physics.shifting.particles=away_from_walls"],
        id="mdbc-moving-fickian",
        marks=slow,
    ),
    # mDBC slip 3: the ghost nodes' neighbours across the periodic edge, Molteni's sum over the
    # walls, no-penetration, the advanced model's shift in the Verlet update and its ALE terms
    # (summed in the pair kernel, walls included, from the shift as sorted there)
    pytest.param(
        "channel_2d", 3, [*MDBC, "boundary.default.slip=3", NOPEN, ADVANCED_ALE], id="mdbc-periodic-verlet-advanced-ale", marks=slow
    ),
    # the default suite's combined run: mDBC slip 1 (the ghost nodes' neighbours across the
    # periodic edge, the walls' integrated density in the Verlet update), the plates bobbing
    # (gpu/motion.py, the walls' accelerations in their pressure), the advanced model's shift and
    # its ALE terms (summed in the pair kernel, walls included, from the shift as sorted there)
    pytest.param("channel_2d", 3, [*MATRIX_MDBC1_ALE, BOBBING, ADVANCED_ALE], id="mdbc-periodic-moving-verlet-advanced-ale"),
    pytest.param("tank_3d", 2, [], id="dbc-3d-fourtakas_full", marks=slow),
    pytest.param("tank_3d", 2, [*MDBC, "boundary.default.slip=11"], id="mdbc-slip11-3d", marks=slow),
    # slip 1 keeps its integrated density in the symplectic corrector
    pytest.param("tank_2d", 3, [*MDBC, "boundary.default.slip=1"], id="mdbc-slip1", marks=slow),
    pytest.param("tank_2d", 3, [*MDBC, "boundary.default.slip=2", NOPEN], id="mdbc-slip2-nopen", marks=slow),
    pytest.param(
        "tank_2d", 3, ["motion=[{mk: [0], type: sinusoidal, amplitude: [0.01, 0.0], frequency: 2.0}]"], id="moving-dbc", marks=slow
    ),
    pytest.param("tank_2d", 3, [FICKIAN], id="fickian", marks=slow),
    pytest.param("channel_2d", 3, [FICKIAN], id="fickian-verlet-periodic", marks=slow),
    # the advanced model's free surface: classes, normals, the umbrella test; the shift sorted
    # with the particles between predictor and corrector
    pytest.param("tank_2d", 3, [ADVANCED], id="advanced", marks=slow),
    # the pass after the shift: Taylor's correction (symplectic, mDBC), the Fickian model's ALE
    # terms (Verlet, periodic)
    pytest.param("tank_2d", 3, [*MDBC, "physics.shifting={model: fickian, correction: taylor}"], id="fickian-taylor", marks=slow),
    pytest.param("channel_2d", 3, ["physics.shifting={model: fickian, ale: true}"], id="fickian-ale-verlet-periodic", marks=slow),
]


@pytest.mark.parametrize("name, n, settings", RUNS)
def test_a_gpu_run_gives_the_cpu_runs_files(tmp_path, name, n, settings):
    """state.nc and monitors.nc of a run on the (simulated) GPU are the CPU run's to rounding:
    positions, densities, pressures, gauges, energies, for each combination in RUNS."""
    tmax = steps(tmp_path, name, n)
    sets = [*settings, f"time.tmax={tmax}", f"time.output_interval={tmax / 2}"]
    cpu = Run(scene(tmp_path, name, sets), tmp_path / "cpu").run()
    gpu = Run(scene(tmp_path, name, sets), tmp_path / "gpu", device="gpu").run()
    assert gpu.steps == cpu.steps >= n
    assert gpu.device.startswith("CUDA simulator") and cpu.device == "cpu"
    assert_same_files(tmp_path / "cpu", tmp_path / "gpu")


# the open channel's default run: Verlet with Fickian shifting (the buffers' shift zeroed), the
# terms of the term matrix's default row verlet-dbc-laminar-molteni-wendland-fickian
MATRIX_DBC_FICKIAN = [
    "time.integrator=verlet", "physics.viscosity.model=laminar", "physics.viscosity.nu=1.0e-4",
    "physics.density_diffusion.model=molteni", "sph.kernel=wendland", "sph.tensile_correction=false", FICKIAN,
]  # fmt: skip
# the resume test's terms: the default row symplectic-mdbc2-laminar-none-cubic_tensile-fickian_walls_stop
MATRIX_MDBC2_FICKIAN = [
    *MDBC, "boundary.default.slip=2", "physics.viscosity.model=laminar", "physics.viscosity.nu=1.0e-4",
    "physics.density_diffusion.model=none", "sph.kernel=cubic", "sph.tensile_correction=true", FICKIAN,
    "physics.shifting.particles=away_from_walls", "time.integrator=symplectic",
]  # fmt: skip


OPEN_RUNS = [
    pytest.param(MATRIX_DBC_FICKIAN, id="verlet-fickian"),
    pytest.param(["time.integrator=symplectic"], id="symplectic", marks=slow),
]


@pytest.mark.parametrize("settings", OPEN_RUNS)
def test_a_gpu_run_with_open_boundaries_gives_the_cpu_runs_files(tmp_path, settings):
    """Open boundaries on the (simulated) GPU, their zone work on the host (gpu/zones.py): the
    files of the CPU run to rounding, over steps in which particles cross both openings (the
    inflow and outflow monitors count them) and the buffers' rows stay out of the update."""
    tmax = steps(tmp_path, "open_2d", 5)
    sets = [*settings, f"time.tmax={tmax}", f"time.output_interval={tmax / 2}"]
    cpu = Run(scene(tmp_path, "open_2d", sets), tmp_path / "cpu").run()
    gpu = Run(scene(tmp_path, "open_2d", sets), tmp_path / "gpu", device="gpu").run()
    assert gpu.steps == cpu.steps >= 5
    assert_same_files(tmp_path / "cpu", tmp_path / "gpu")
    with xr.open_dataset(tmp_path / "gpu" / "monitors.nc") as mon:
        assert mon.inflow_inlet.values[-1] > 0.0 and mon.outflow_outlet.values[-1] > 0.0
        assert mon.created.values[-1] > 0 and mon.removed.values[-1] > 0


def test_the_buffer_rows_of_the_accelerations_are_zero_on_the_gpu(tmp_path):
    """What keeps the buffers' accelerations out of the CFL step (the integrators already move
    them with their zone, so the files above need the largest |a| to be a buffer's to see it):
    after three steps the device's accelerations are zero on the buffer rows, and not on the fluid."""
    from sphcore.prepare.model import fresh_state
    from sphcore.run.stepper import make_stepper

    sc = scene(tmp_path, "open_2d", MATRIX_DBC_FICKIAN)
    gpu = make_stepper(sc, fresh_state(sc), device="gpu")
    for _ in range(3):
        gpu.advance()
    n = gpu.n_active()  # the order of the last pair kernel's: no sort since
    zone, ace = gpu.dev["zone"].copy_to_host()[:n], gpu.rates.ace.copy_to_host()[:n]
    assert (zone >= 0).sum() > 10 and not ace[zone >= 0].any() and ace[zone < 0].any()


def test_a_run_resumes_across_devices(tmp_path):
    """A GPU run's checkpoint continues on the CPU, and a CPU run's on the GPU, to the files of
    one uninterrupted CPU run (to rounding): mDBC slip 2 with Fickian shifting, symplectic."""
    t1 = steps(tmp_path, "tank_2d", 2)
    t2 = 2 * t1
    common = [*MATRIX_MDBC2_FICKIAN, f"time.output_interval={t1}"]
    Run(scene(tmp_path, "tank_2d", [f"time.tmax={t2}", *common]), tmp_path / "whole").run()
    for first, then in (("gpu", "cpu"), ("cpu", "gpu")):
        out = tmp_path / f"{first}_{then}"
        Run(scene(tmp_path, "tank_2d", [f"time.tmax={t1}", *common]), out, device=first).run()
        Run.resume(out, [f"time.tmax={t2}"], device=then).run()
        assert_same_files(tmp_path / "whole", out)


def test_a_checkpoint_between_outputs_continues_on_the_cpu(tmp_path):
    """What a checkpoint between outputs saves of a GPU run (every array copied back, the
    integrator's previous step too, and the clock) continues on the CPU to an uninterrupted CPU
    run, to rounding."""
    from sphcore.core.state import State
    from sphcore.prepare.model import fresh_state
    from sphcore.run.stepper import make_stepper

    # moving at 1 m/s (1.2 mm a step): the column at x = 0.065 m crosses the cell edge at
    # 0.0667 m in the second step, after that step's sort
    sc = scene(tmp_path, "channel_2d", [*MATRIX_DBC_FICKIAN, "geometry[1].velocity=[1.0, 0.0]", "time.cfl=0.9"])
    cpu = make_stepper(sc, fresh_state(sc))
    gpu = make_stepper(sc, fresh_state(sc), device="gpu")
    for _ in range(2):
        cpu.advance()
        gpu.advance()
    gpu.download()
    then = make_stepper(sc, State.from_checkpoint(gpu.state.fields()))
    then.set_clock(gpu.clock())
    for _ in range(2):
        cpu.advance()
        then.advance()
    assert abs(then.t - cpu.t) <= RTOL * cpu.t
    for k in ("pos", "vel", "rho"):
        assert_agree(cpu.state.by_id(getattr(cpu.state, k)), then.state.by_id(getattr(then.state, k)), k)


def test_the_command_line_refuses_a_gpu_run_without_a_gpu(tmp_path):
    """Without the simulator and without a GPU (this machine): exit 2, one line, nothing written."""
    path = tmp_path / "tank.yaml"
    path.write_text(textwrap.dedent(TANK_2D))
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "sphcore", "run", str(path), "--out", str(out), "--device", "gpu", "--quiet"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("error: --device gpu") and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()
