"""Tait equation of state (docs/physics.md §2): p = B [(rho/rho0)^gamma - 1], B = c0^2 rho0 / gamma."""

from collections import namedtuple

import numpy as np
from numba import prange

from sphcore.core.jit import pjit, shared

# rho0 [kg/m^3], B [Pa], gamma [-]
Tait = namedtuple("Tait", ["rho0", "B", "gamma"])


def make_tait(rho0: float, c0: float, gamma: float) -> Tait:
    """Tait EOS with reference density rho0 [kg/m^3] and speed of sound c0 [m/s]."""
    return Tait(float(rho0), float(c0) ** 2 * rho0 / gamma, float(gamma))


@shared
def pressure_of(eos, rho):
    """p [Pa] of one density rho [kg/m^3]. gamma = 7 (water) by four products, where pow costs
    as much as the rest of the sort's pass over the particles."""
    x = rho / eos.rho0
    if eos.gamma == 7.0:
        x2 = x * x
        return eos.B * (x2 * x2 * x2 * x - 1.0)
    return eos.B * (x**eos.gamma - 1.0)


@shared
def density_of(eos, p):
    """rho [kg/m^3] of one pressure p [Pa] (inverse Tait)."""
    return eos.rho0 * (1.0 + p / eos.B) ** (1.0 / eos.gamma)


@pjit
def pressure(eos, rho, out):
    """p [Pa] of every density in rho, into out."""
    for i in prange(rho.size):
        out[i] = pressure_of(eos, rho[i])
    return out


@pjit
def density(eos, p):
    """rho [kg/m^3] of every pressure in p [Pa]."""
    out = np.empty_like(p)
    for i in prange(p.size):
        out[i] = density_of(eos, p[i])
    return out


def hydrostatic_density(eos: Tait, g: float, depth):
    """rho(depth) of a still column under gravity |g| [m/s^2]: p = rho0 g depth through the EOS."""
    return density(eos, eos.rho0 * g * np.asarray(depth, dtype=np.float64))
