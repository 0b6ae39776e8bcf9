"""Shapes from surface meshes (STL, OBJ, VTK, ... read by pyvista): a closed surface is the
fluid/wall interface, as a box outline is for boxes.

Lattice points (i + 1/2) dp are kept by their signed distance s to the surface (negative
inside): a solid body takes -(layers + 1/2) dp < s <= -dp/2, walls around fluid inside the
surface take dp/2 <= s < (layers + 1/2) dp, fluid takes s <= -dp/2. The interface therefore lies
at least dp/2 beyond the outer layer, and normals project onto the surface itself.
"""

from functools import lru_cache
from pathlib import Path

import numpy as np

from sphcore.geometry import shapes

TOL = 1e-3  # [dp]


def mesh_path(scene, s) -> Path:
    """The mesh file of shape s, relative to the scene file."""
    p = Path(s["file"])
    return p if p.is_absolute() else Path(scene.source).parent / p


def load_surface(path):
    """A triangulated, outward-oriented closed surface; ValueError if it is not closed. Read once
    per file version (the scene check, the particles and the normals all need it)."""
    p = Path(path)
    return _load_surface(str(p.resolve()), p.stat().st_mtime_ns)


@lru_cache(maxsize=16)
def _load_surface(path, mtime_ns):
    import pyvista as pv

    data = pv.read(str(path))
    surf = (data if isinstance(data, pv.PolyData) else data.extract_surface(algorithm="dataset_surface")).triangulate().clean()
    open_edges = surf.extract_feature_edges(
        boundary_edges=True, feature_edges=False, manifold_edges=False, non_manifold_edges=False
    ).n_cells
    if surf.n_cells == 0 or open_edges:
        raise ValueError(f"{path}: not a closed surface ({surf.n_cells} faces, {open_edges} open edges)")
    return surf.compute_normals(cell_normals=True, point_normals=False, auto_orient_normals=True, consistent_normals=True)


def signed_distance(surf, points):
    """Signed distance [m] of points (n, 3) to the surface, negative inside."""
    import pyvista as pv

    cloud = pv.PolyData(np.ascontiguousarray(points, float))
    return np.asarray(cloud.compute_implicit_distance(surf)["implicit_distance"])


def mesh_points(surf, dp, role, layers=None, inside=False):
    """Lattice points of a mesh shape (see the module docstring)."""
    lo, hi = np.array(surf.bounds[0::2]), np.array(surf.bounds[1::2])
    reach = ((layers or 0) + 1) * dp
    pts = shapes.box_solid(lo - reach, hi + reach, dp, 3)
    sd = signed_distance(surf, pts)
    # lattice points lie (k + 1/2) dp from a lattice-aligned surface; mesh files often hold float32
    # coordinates, so compare with a tolerance of TOL dp
    half = (0.5 - TOL) * dp
    band = ((layers or 0) + 0.5 - TOL) * dp
    if role == "fluid":
        keep = sd <= -half
    elif inside:
        keep = (sd >= half) & (sd < band)
    else:
        keep = (sd <= -half) & (sd > -band)
    return pts[keep]


def projector(surf):
    """x (n, 3) -> the nearest point of the surface to each x."""

    def project(x):
        return np.asarray(surf.find_closest_cell(np.ascontiguousarray(x, float), return_closest_point=True)[1])

    return project
