"""Smoothing kernels with support 2h (DualSPHysics' definitions, docs/physics.md §1).

A kernel is a namedtuple of its constants; its *type* selects the formula at compile time, so
the pair loops contain no runtime test of which kernel is in use. `AnyKernel` holds either
kernel's constants with its form as data: the neighbour passes other than the pair loop (the
mDBC wall update, the shifting passes, the open boundaries' extrapolation, the force gauge, the
Shepard sums) take it, where the test costs nothing measurable (bench/README.md), so that a new
kernel compiles the pair loop alone, not those passes as well.

    W(r)  kernel value                      [1/m^dim]
    F(r)  gradient factor, grad_a W_ab = F(r) r_ab, F = (dW/dr)/r < 0   [1/m^(dim+2)]
"""

import math
from collections import namedtuple

import numpy as np

from sphcore.core.jit import by_term, jit, shared

# W = ad (1 - q/2)^4 (2q + 1),  F = fc (1 - q/2)^3 with fc = -5 ad / h^2
Wendland = namedtuple("Wendland", ["h", "ih", "ad", "fc"])
# W = ad [1 - 1.5 q^2 + 0.75 q^3] (q <= 1), (ad/4)(2 - q)^3 (1 < q <= 2)
CubicSpline = namedtuple("CubicSpline", ["h", "ih", "ad"])

# either of the two, its form as data: 0 Wendland, 1 cubic spline (fc 0)
AnyKernel = namedtuple("AnyKernel", ["form", "h", "ih", "ad", "fc"])

KERNELS = ("wendland", "cubic")


def make_kernel(name: str, h: float, dim: int):
    """Kernel constants for smoothing length h [m] in dim = 2 or 3 dimensions."""
    if name == "wendland":
        ad = 7.0 / (4.0 * math.pi * h**2) if dim == 2 else 21.0 / (16.0 * math.pi * h**3)
        return Wendland(float(h), 1.0 / h, ad, -5.0 * ad / h**2)
    if name == "cubic":
        ad = 10.0 / (7.0 * math.pi * h**2) if dim == 2 else 1.0 / (math.pi * h**3)
        return CubicSpline(float(h), 1.0 / h, ad)
    raise ValueError(f"unknown kernel {name!r}; expected one of {KERNELS}")


def name_of(kernel) -> str:
    """The name make_kernel() knows a kernel's constants by."""
    return "wendland" if isinstance(kernel, Wendland) else "cubic"


def as_any(kernel) -> AnyKernel:
    """The same kernel as an AnyKernel (one compiled type for both forms)."""
    if isinstance(kernel, Wendland):
        return AnyKernel(0, kernel.h, kernel.ih, kernel.ad, kernel.fc)
    return AnyKernel(1, kernel.h, kernel.ih, kernel.ad, 0.0)


@shared(inline=True)
def w_wendland(k, r):
    """W(r) of the Wendland kernel."""
    q = r * k.ih
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return k.ad * t * t * t * t * (2.0 * q + 1.0)


@shared(inline=True)
def f_wendland(k, r):
    """F(r) of the Wendland kernel."""
    q = r * k.ih
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return k.fc * t * t * t


@shared(inline=True)
def w_cubic(k, r):
    """W(r) of the cubic spline."""
    q = r * k.ih
    if q >= 2.0:
        return 0.0
    if q <= 1.0:
        return k.ad * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    t = 2.0 - q
    return 0.25 * k.ad * t * t * t


@shared(inline=True)
def f_cubic(k, r):
    """F(r) of the cubic spline."""
    q = r * k.ih
    if q >= 2.0:
        return 0.0
    if q <= 1.0:
        return k.ad * k.ih * k.ih * (-3.0 + 2.25 * q)
    t = 2.0 - q
    return -0.75 * k.ad * k.ih * t * t / r


def w_any(k, r):
    """W(r) of an AnyKernel: its form picked at run time (the four formulas are @shared, so
    that jitted code calls them from here)."""
    return w_wendland(k, r) if k.form == 0 else w_cubic(k, r)


def f_any(k, r):
    """F(r) of an AnyKernel: its form picked at run time."""
    return f_wendland(k, r) if k.form == 0 else f_cubic(k, r)


@by_term({Wendland: w_wendland, CubicSpline: w_cubic, AnyKernel: w_any})
def kernel_w(k, r):
    """Kernel value W(r) [1/m^dim] of kernel k at distance r [m]."""


@by_term({Wendland: f_wendland, CubicSpline: f_cubic, AnyKernel: f_any})
def kernel_f(k, r):
    """Gradient factor F(r) = (dW/dr)/r [1/m^(dim+2)] of kernel k at distance r [m]."""


@jit
def evaluate(k, r):
    """W(r) and F(r) over an array of distances r [m] (for tests and plots)."""
    w = np.empty_like(r)
    f = np.empty_like(r)
    for i in range(r.size):
        w[i] = kernel_w(k, r[i])
        f[i] = kernel_f(k, r[i])
    return w, f
