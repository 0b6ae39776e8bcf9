"""The smoothing length of a scene: its one definition, shared by the scene, its checks, the
zones' checks and the lattice analysis (docs/physics.md §1)."""

import math


def smoothing_length(coefh: float, dim: int, dp: float) -> float:
    """h [m] = coefh sqrt(dim) dp (DualSPHysics' definition; coefh 0.866025 by default), for a
    particle spacing dp [m] in dim dimensions."""
    return coefh * math.sqrt(dim) * dp
