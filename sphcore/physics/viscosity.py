"""Viscous terms of the momentum equation (notes §1.4); the model's type selects the formula.

Artificial (Monaghan 1992), applied to approaching pairs only (v_ab . r_ab < 0):
    dv_a/dt += -sum_b m_b Pi_ab grad_a W_ab,  Pi_ab = -alpha c0 mu_ab / rhobar_ab,
    mu_ab = h v_ab.r_ab / (r^2 + eta^2)
Laminar (Lo & Shao 2002):
    dv_a/dt += sum_b m_b 4 nu (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab
"""
from collections import namedtuple

from numba import types
from numba.extending import overload

Artificial = namedtuple("Artificial", ["alpha_c0_h"])  # alpha c0 h [m^2/s]
Laminar = namedtuple("Laminar", ["nu4"])  # 4 nu [m^2/s]

MODELS = ("none", "artificial", "laminar")


def make_viscosity(spec: dict, c0: float, h: float):
    """Viscosity term from the scene's `physics.viscosity` block, or None when switched off."""
    model = spec.get("model", "none")
    if model == "none":
        return None
    if model == "artificial":
        return Artificial(float(spec["alpha"]) * c0 * h)
    if model == "laminar":
        return Laminar(4.0 * float(spec["nu"]))
    raise ValueError(f"unknown viscosity model {model!r}")


def viscous_accel(visc, dx, dy, dz, dvx, dvy, dvz, r2, ir, F, rho_a, rho_b):
    """Viscous acceleration of a due to b per unit m_b, ir = 1/(r^2 + eta^2) -> (ax, ay, az)."""


@overload(viscous_accel, inline="always")
def _viscous_accel(visc, dx, dy, dz, dvx, dvy, dvz, r2, ir, F, rho_a, rho_b):
    if isinstance(visc, types.BaseNamedTuple) and visc.instance_class is Artificial:
        def artificial(visc, dx, dy, dz, dvx, dvy, dvz, r2, ir, F, rho_a, rho_b):
            vr = dvx * dx + dvy * dy + dvz * dz
            if vr >= 0.0:
                return 0.0, 0.0, 0.0
            # -Pi_ab F r_ab with Pi_ab = -alpha c0 h vr / ((r^2 + eta^2) rhobar_ab)
            s = 2.0 * visc.alpha_c0_h * vr * F * ir / (rho_a + rho_b)
            return s * dx, s * dy, s * dz
        return artificial
    if isinstance(visc, types.BaseNamedTuple) and visc.instance_class is Laminar:
        def laminar(visc, dx, dy, dz, dvx, dvy, dvz, r2, ir, F, rho_a, rho_b):
            s = visc.nu4 * F * r2 * ir / (rho_a + rho_b)
            return s * dvx, s * dvy, s * dvz
        return laminar
