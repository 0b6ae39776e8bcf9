"""Outputs at the edges: netCDF (state, monitors), VTK for ParaView, HDF5 checkpoints."""

import os
from pathlib import Path

PART = ".part"


def part_name(path) -> Path:
    """The temporary name a file is written under until it is complete."""
    path = Path(path)
    return path.with_name(path.name + PART)


def finish(path):
    """Rename a completed file from its temporary name to its final one (atomic)."""
    os.replace(part_name(path), path)
