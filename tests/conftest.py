"""Shared helpers: paths to the shipped scenes and reference data, and a small run helper."""
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "config" / "scenes"
# ../shared/validation_data beside the repository (as laid out for developers and CI)
VALIDATION = ROOT.parent / "shared" / "validation_data"


def reference(name):
    """A validation CSV as a dict of columns (comment lines start with #)."""
    path = VALIDATION / name
    if not path.is_file():
        pytest.skip(f"reference data {path} not available")
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    data = np.genfromtxt(lines[1:], delimiter=",")
    return {k: data[:, i] for i, k in enumerate(names)}


def run_scene(tmp_path, scene, overrides=(), dp=None, name="run"):
    """Run a shipped scene (no VTK) into tmp_path/name; returns (summary, state, monitors)."""
    from sphcore.scene import load_scene
    from sphcore.solver import Run
    sc = load_scene(SCENES / f"{scene}.yaml", ["output.vtk=false", *overrides], dp)
    out = tmp_path / name
    summary = Run(sc, out).run()
    return summary, xr.open_dataset(out / "state.nc"), xr.open_dataset(out / "monitors.nc")
