"""The scene's boundary conditions per mkbound, as per-particle arrays for the core.

mode: 0 DBC, else the mDBC slip mode (1, 2, 3, 11); nopen: the particle's wall asks for
no-penetration. A boundary mk takes the condition that names it, else `boundary.default`.
"""

import numpy as np

from sphcore.core.codes import FLUID

MODE_NAMES = {0: "dbc", 1: "mdbc slip 1", 2: "mdbc slip 2", 3: "mdbc slip 3", 11: "mdbc slip 11"}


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


def condition_name(c: dict) -> str:
    """'dbc', 'mdbc slip 2', 'mdbc slip 3 + no-penetration', ... of a condition dict."""
    text = MODE_NAMES[c["slip"] if c["method"] == "mdbc" else 0]
    return text + (" + no-penetration" if c["no_penetration"] else "")


def describe(scene, mk, kind) -> str:
    """'mk 0: mdbc slip 2 + no-penetration; mk 1: dbc' for the boundary mk present."""
    return "; ".join(f"mk {int(m)}: {condition_name(condition_of(scene, int(m)))}" for m in np.unique(mk[kind != FLUID])) or "none"


def uses_mdbc(scene) -> bool:
    return any(c["method"] == "mdbc" for c in scene.boundary.values())
