"""The scene's boundary conditions per mkbound, as per-particle arrays for the core.

mode: 0 DBC, else the mDBC slip mode (1, 2, 3, 11); nopen: the particle's wall asks for
no-penetration. A boundary mk takes the condition that names it, else `boundary.default`.
"""
import numpy as np

from .constants import FLUID


def condition_of(scene, mk: int) -> dict:
    """The condition dict that applies to boundary mk."""
    for name, c in scene.boundary.items():
        if name != "default" and mk in c["mk"]:
            return c
    return scene.boundary["default"]


def boundary_arrays(scene, mk, kind):
    """(mode (N,) int32, nopen (N,) bool) of particles with these mk and kinds."""
    mode = np.zeros(len(mk), np.int32)
    nopen = np.zeros(len(mk), bool)
    for m in np.unique(mk[kind != FLUID]):
        c = condition_of(scene, int(m))
        sel = (mk == m) & (kind != FLUID)
        if c["method"] == "mdbc":
            mode[sel] = c["slip"]
            nopen[sel] = c["no_penetration"]
    return mode, nopen


def describe(scene, mk, kind) -> str:
    """'mk 0: mdbc slip 2 + no-penetration; mk 1: dbc' for the boundary mk present."""
    out = []
    for m in np.unique(mk[kind != FLUID]):
        c = condition_of(scene, int(m))
        text = "dbc" if c["method"] == "dbc" else f"mdbc slip {c['slip']}"
        if c["no_penetration"]:
            text += " + no-penetration"
        out.append(f"mk {int(m)}: {text}")
    return "; ".join(out) or "none"


def uses_mdbc(scene) -> bool:
    return any(c["method"] == "mdbc" for c in scene.boundary.values())
