"""VTK output for ParaView (written by pyvista): one .vtp per snapshot and a .pvd time series."""

from pathlib import Path

import numpy as np


def particles_polydata(pos, **fields):
    """Point cloud (positions padded to 3D) with one point-data array per field."""
    pos = np.asarray(pos, float)
    pts = np.zeros((len(pos), 3))
    pts[:, : pos.shape[1]] = pos
    import pyvista as pv  # here, not at import: a run without VTK output needs no VTK

    cloud = pv.PolyData(pts)
    for name, arr in fields.items():
        arr = np.asarray(arr)
        if arr.ndim == 2 and arr.shape[1] < 3:  # vectors padded to 3 for glyphs
            arr = np.hstack([arr, np.zeros((len(arr), 3 - arr.shape[1]))])
        cloud.point_data[name] = arr
    return cloud


def write_particles(path, pos, **fields):
    """Write one particle file (.vtp or .vtk, by suffix), atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    particles_polydata(pos, **fields).save(tmp)
    tmp.replace(path)


class Series:
    """A .pvd collection that lists one .vtp per snapshot (rewritten after each)."""

    def __init__(self, directory, name, entries=()):
        self.dir = Path(directory)
        self.name = name
        self.entries = list(entries)

    def add(self, time, pos, **fields):
        fname = f"{self.name}_{len(self.entries):04d}.vtp"
        write_particles(self.dir / fname, pos, **fields)
        self.entries.append((float(time), fname))
        self._write_pvd()

    def _write_pvd(self):
        rows = "\n".join(f'    <DataSet timestep="{t:.9g}" group="" part="0" file="{f}"/>' for t, f in self.entries)
        text = f'<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n'
        pvd = self.dir / f"{self.name}.pvd"
        tmp = pvd.with_name(pvd.name + ".tmp")
        tmp.write_text(text)
        tmp.replace(pvd)
