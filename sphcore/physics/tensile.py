"""Monaghan's (2000) tensile correction for the cubic spline (docs/physics.md §1 and §3): a
repulsion (R_a + R_b) (W(r) / W(dp'))^4 added to a pair's pressure term, against the clumping of
particles under tension."""

from collections import namedtuple

from sphcore.core.jit import shared
from sphcore.core.kernels import kernel_w

# the term of a run that has it: inv_wdp = 1 / W(h / 1.5) [m^dim]
Tensile = namedtuple("Tensile", ["inv_wdp"])


@shared
def tensile_r(p, irho):
    """Monaghan's R of a particle at pressure p [Pa] and 1/rho [m^3/kg]: 0.01 p/rho^2 under
    compression, -0.2 p/rho^2 under tension."""
    return (0.01 if p > 0.0 else -0.2) * p * irho * irho


@shared
def tensile_pair(tensile, kernel, r, R_i, R_j):
    """The tensile correction of a pair at distance r [m], (R_i + R_j) (W(r) / W(dp'))^4, added
    to (p_i + p_j)/(rho_i rho_j)."""
    fab = kernel_w(kernel, r) * tensile.inv_wdp
    fab2 = fab * fab
    return (R_i + R_j) * fab2 * fab2
