"""Shared helpers: paths to the shipped scenes and reference data, and run helpers."""

import math
from pathlib import Path

import pytest
import xarray as xr

# the reference tables shipped with the package (sources in sphcore/data/README.md)
from sphcore.analysis.references import columns as reference  # noqa: F401

from .figures import _figures_changed, figures, pytest_addoption  # noqa: F401 (fixtures and the option)

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "config" / "scenes"


def scene_run(tmp_path, scene, overrides=(), dp=None, name="run"):
    """Run a shipped scene (no VTK) into tmp_path/name; returns (the Run, whose model the
    analyses take, summary, state, monitors)."""
    from sphcore.config.scene import load_scene
    from sphcore.run.loop import Run

    sc = load_scene(SCENES / f"{scene}.yaml", ["output.vtk=false", *overrides], dp)
    out = tmp_path / name
    run = Run(sc, out)
    summary = run.run()
    return run, summary, xr.open_dataset(out / "state.nc"), xr.open_dataset(out / "monitors.nc")


def run_scene(tmp_path, scene, overrides=(), dp=None, name="run"):
    """scene_run without the Run: (summary, state, monitors)."""
    return scene_run(tmp_path, scene, overrides, dp, name)[1:]


@pytest.fixture(scope="session")
def shared_runs(tmp_path_factory):
    """run(scene, overrides, dp) -> (summary, state, monitors), each distinct run made once per
    test session: heavy reference runs (the DBC tank, the stepped bed) serve every test that
    compares against them."""
    done = {}

    def run(scene, overrides=(), dp=None):
        key = (scene, tuple(overrides), dp)
        if key not in done:
            done[key] = run_scene(tmp_path_factory.mktemp(scene), scene, overrides, dp)
        return done[key]

    return run


def still_tank(shared_runs, overrides=(), dp=0.045, H=0.9):
    """The still tank (hydrostatic_tank_2d, 20 layers at dp = 0.045) run for 5 sqrt(H/g)."""
    return shared_runs("hydrostatic_tank_2d", [f"time.tmax={5 * math.sqrt(H / 9.81)}", "time.output_interval=0.01", *overrides], dp)


# the start-up Poiseuille channel at L/40 as the validation tests run it (DBC; mDBC no-slip)
POISEUILLE = {
    "dbc": ["time.output_interval=0.02"],
    "mdbc": ["time.output_interval=0.0225", "boundary.default.method=mdbc", "boundary.default.slip=2"],
}
