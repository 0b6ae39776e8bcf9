"""Only the effects a scene calls for: off terms are None (pruned at compile time), arrays of
unused integrators are not allocated, and a second process starts without recompiling."""

import subprocess
import sys

import numpy as np

from sphcore.config.scene import load_scene
from sphcore.physics.viscosity import Artificial, Laminar
from sphcore.run.loop import Run

from ..conftest import SCENES


def model_of(*overrides):
    sc = load_scene(SCENES / "dambreak_2d.yaml", ["output.vtk=false", *overrides], dp=0.05)
    return Run(sc, "unused")


def test_terms_follow_the_scene():
    r = model_of()
    assert isinstance(r.model.visc, Artificial) and r.model.term_names()["density_diffusion"] == "Fourtakas" and r.model.tensile is None
    r = model_of("physics.viscosity.model=none", "physics.density_diffusion.model=none")
    assert r.model.visc is None and r.model.ddt is None
    r = model_of("physics.viscosity.model=laminar", "physics.density_diffusion.model=molteni")
    assert isinstance(r.model.visc, Laminar) and r.model.term_names()["density_diffusion"] == "MolteniColagrossi"
    r = model_of("sph.kernel=cubic", "sph.tensile_correction=true")
    assert r.model.tensile is not None
    # a coefficient that makes a term vanish prunes it like `none`
    r = model_of("physics.viscosity.alpha=0.0", "physics.density_diffusion.delta=0.0")
    assert r.model.visc is None and r.model.ddt is None
    assert r.model.term_names()["viscosity"] == "none" and r.model.term_names()["density_diffusion"] == "none"
    assert model_of("physics.viscosity.model=laminar", "physics.viscosity.nu=0.0").model.visc is None


def test_integrator_arrays_only_for_the_integrator():
    assert set(model_of().state.aux) == {"pos0", "vel0", "rho_prev"}
    assert set(model_of("time.integrator=verlet").state.aux) == {"vel_m1", "rho_m1"}


CHILD = """
import sys
from sphcore.config.scene import load_scene
from sphcore.run.loop import Run
from sphcore.physics import forces
sc = load_scene(sys.argv[1], ["output.vtk=false", "time.tmax=0.002", "time.output_interval=0.001", "physics.viscosity.model=none"], dp=0.05)
Run(sc, sys.argv[2]).run()
print("hits", sum(forces.pair_loop.stats.cache_hits.values()), "misses", sum(forces.pair_loop.stats.cache_misses.values()))
"""


def test_second_process_does_not_recompile(tmp_path):
    outs = []
    for k in range(2):
        r = subprocess.run(
            [sys.executable, "-c", CHILD, str(SCENES / "dambreak_2d.yaml"), str(tmp_path / f"r{k}")], capture_output=True, text=True
        )
        assert r.returncode == 0, r.stderr
        outs.append(r.stdout.split())
    # the second process loads the specialised pair loop from numba's cache
    assert outs[1][-3:] == ["1", "misses", "0"], outs


def test_the_density_diffusion_models_share_one_pair_loop(tmp_path):
    from sphcore.physics import forces

    seen = []
    for model in ("fourtakas", "molteni", "fourtakas_full"):
        r = model_of("time.tmax=0.002", "time.output_interval=0.001", f"physics.density_diffusion.model={model}")
        r.out = tmp_path / model
        r.run()
        seen.append(len(forces.pair_loop.signatures))
    # the first run adds its combination (or finds it there); the other models add none
    assert seen[1:] == [seen[0], seen[0]], seen


def test_no_ghost_loop_and_no_motion_unless_asked(tmp_path, monkeypatch):
    import sphcore.walls.model as walls
    import sphcore.walls.motion as motion

    def forbidden(*a, **k):
        raise AssertionError("called although the scene does not ask for it")

    monkeypatch.setattr(walls, "mdbc_update", forbidden)
    monkeypatch.setattr(motion, "kinematics", forbidden)
    r = model_of("time.tmax=0.002", "time.output_interval=0.001")
    assert not r.model.mdbc and not r.model.moving and r.stepper.walls is None
    assert not {"normal", "bmode", "pos_ref", "wall_acc"} & set(r.state.aux)
    r.out = tmp_path / "r"
    r.run()
    with_mdbc = model_of("boundary.default.method=mdbc")
    assert with_mdbc.model.mdbc and with_mdbc.stepper.walls.npen is None  # no no-penetration array
    assert with_mdbc.model.term_names()["mdbc"] == "on" and with_mdbc.model.term_names()["moving_boundaries"] == "off"


def cached_signatures(dispatcher):
    """The signatures numba's cache holds for a jitted function of this code (the cache lives in a
    folder per digest of sphcore's sources, core/jit.py), whichever process compiled them."""
    return sorted({str(key[0]) for key in dispatcher._cache._cache_file._load_index()})


def test_a_new_combination_compiles_no_new_zeroing_or_finishing_loop(tmp_path):
    """The pair loop's zeroing and finishing loops (start_sums, finish_rates) take arrays with no
    rows for the terms that are off, so every combination shares one compiled version of each."""
    from sphcore.physics import forces

    runs = [
        ("dambreak_2d", []),
        ("dambreak_2d", ["physics.viscosity.model=none", "physics.density_diffusion.model=none", "physics.shifting.model=fickian"]),
        ("channel_cylinder_2d", ["boundary.plates.no_penetration=true"]),  # mDBC and the no-penetration sums
    ]
    for k, (scene, sets) in enumerate(runs):  # three combinations of terms
        sc = load_scene(SCENES / f"{scene}.yaml", ["output.vtk=false", "time.tmax=0.002", "time.output_interval=0.001", *sets])
        Run(sc, tmp_path / str(k)).run()
    assert len(cached_signatures(forces.start_sums)) == 1, cached_signatures(forces.start_sums)
    assert len(cached_signatures(forces.finish_rates)) == 1, cached_signatures(forces.finish_rates)


def test_a_new_kernel_compiles_no_new_wall_update_or_shepard_sums():
    """Outside the pair loop, the passes take the kernel as an AnyKernel (its form a run-time
    test): the mDBC wall update and the Shepard sums are never compiled for a kernel's own type,
    so a scene with the other kernel compiles neither again."""
    from sphcore.core import sampling
    from sphcore.prepare.model import fresh_state
    from sphcore.run.stepper import make_stepper
    from sphcore.walls import ghosts

    for kernel in ("wendland", "cubic"):  # mDBC walls; a Shepard value at the cylinder
        sc = load_scene(SCENES / "channel_cylinder_2d.yaml", ["output.vtk=false", f"sph.kernel={kernel}"])
        s = make_stepper(sc, fresh_state(sc))
        s.sync()  # the sort and the wall update, no pair loop
        sampling.point_values(np.zeros((1, 3)), s.state, s.cells, s.model.grid, s.model.kernel, 0.5)
    for f in (ghosts.mdbc_update, sampling._shepard_sums):
        signatures = cached_signatures(f)
        assert signatures and not [t for t in signatures if "Wendland" in t or "CubicSpline" in t], signatures
