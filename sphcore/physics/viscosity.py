"""Viscous terms of the momentum equation (docs/physics.md §3); the model's type selects the formula.

Artificial (Monaghan 1992), applied to approaching pairs only (v_ab . r_ab < 0):
    dv_a/dt += -sum_b m_b Pi_ab grad_a W_ab,  Pi_ab = -alpha c0 mu_ab / rhobar_ab,
    mu_ab = h v_ab.r_ab / (r^2 + eta^2)
Laminar (Lo & Shao 2002):
    dv_a/dt += sum_b m_b 4 nu (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab
"""

from collections import namedtuple

from sphcore.core.jit import by_term, type_flag

Artificial = namedtuple("Artificial", ["alpha_c0_h"])  # alpha c0 h [m^2/s]
Laminar = namedtuple("Laminar", ["nu4"])  # 4 nu [m^2/s]

ETA2 = 0.01  # eta^2 / h^2 in 1/(r^2 + eta^2): keeps the terms finite as r -> 0 (DualSPHysics' value)
MODELS = ("none", "artificial", "laminar")
COEFFICIENT = {"artificial": "alpha", "laminar": "nu"}  # the scene key that scales each model


def make_viscosity(spec: dict, c0: float, h: float):
    """Viscosity term from the scene's `physics.viscosity` block, or None when switched off or
    when its coefficient (alpha, nu) is zero: a term that vanishes costs nothing."""
    model = spec["model"]
    if model == "none" or float(spec[COEFFICIENT[model]]) == 0.0:
        return None
    if model == "artificial":
        return Artificial(float(spec["alpha"]) * c0 * h)
    if model == "laminar":
        return Laminar(4.0 * float(spec["nu"]))
    raise ValueError(f"unknown viscosity model {model!r}")


def artificial(visc, vr, r2, ir, F, rho_a, rho_b):
    """viscous_scalars of the artificial viscosity."""
    # -Pi_ab F with Pi_ab = -alpha c0 h vr / ((r^2 + eta^2) rhobar_ab), approaching pairs
    # only: min() rather than a test that the pair loop would mispredict half the time
    return 2.0 * visc.alpha_c0_h * min(vr, 0.0) * F * ir / (rho_a + rho_b), 0.0


def laminar(visc, vr, r2, ir, F, rho_a, rho_b):
    """viscous_scalars of the laminar viscosity."""
    return 0.0, visc.nu4 * F * r2 * ir / (rho_a + rho_b)


@by_term({Artificial: artificial, Laminar: laminar})
def viscous_scalars(visc, vr, r2, ir, F, rho_a, rho_b):
    """Viscous acceleration of a due to b per unit m_b as (s_r, s_v): s_r r_ab + s_v v_ab, with
    vr = v_ab . r_ab and ir = 1/(r^2 + eta^2). s_r joins the pressure term's scalar, so the
    pair loop accumulates one vector along r_ab."""


@type_flag(lambda cls: cls is Laminar)
def acts_along_velocity(visc):
    """True when the model has an s_v part (in jitted code a compile-time constant)."""
