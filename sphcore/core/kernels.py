"""Smoothing kernels with support 2h (DualSPHysics' definitions, docs/physics.md §1).

A kernel is a namedtuple of its constants; its *type* selects the formula at compile time, so
the pair loops contain no runtime test of which kernel is in use.

    W(r)  kernel value                      [1/m^dim]
    F(r)  gradient factor, grad_a W_ab = F(r) r_ab, F = (dW/dr)/r < 0   [1/m^(dim+2)]
"""

import math
from collections import namedtuple

import numpy as np
from numba.extending import overload

from sphcore.core.jit import jit, term_class

# W = ad (1 - q/2)^4 (2q + 1),  F = fc (1 - q/2)^3 with fc = -5 ad / h^2
Wendland = namedtuple("Wendland", ["h", "ih", "ad", "fc"])
# W = ad [1 - 1.5 q^2 + 0.75 q^3] (q <= 1), (ad/4)(2 - q)^3 (1 < q <= 2)
CubicSpline = namedtuple("CubicSpline", ["h", "ih", "ad"])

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


def kernel_w(k, r):
    """Kernel value W(r) (jitted code only)."""


def kernel_f(k, r):
    """Gradient factor F(r) = (dW/dr)/r (jitted code only)."""


@overload(kernel_w, inline="always")
def _kernel_w(k, r):
    if term_class(k) is Wendland:

        def w_wendland(k, r):
            q = r * k.ih
            if q >= 2.0:
                return 0.0
            t = 1.0 - 0.5 * q
            return k.ad * t * t * t * t * (2.0 * q + 1.0)

        return w_wendland
    if term_class(k) is CubicSpline:

        def w_cubic(k, r):
            q = r * k.ih
            if q >= 2.0:
                return 0.0
            if q <= 1.0:
                return k.ad * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
            t = 2.0 - q
            return 0.25 * k.ad * t * t * t

        return w_cubic


@overload(kernel_f, inline="always")
def _kernel_f(k, r):
    if term_class(k) is Wendland:

        def f_wendland(k, r):
            q = r * k.ih
            if q >= 2.0:
                return 0.0
            t = 1.0 - 0.5 * q
            return k.fc * t * t * t

        return f_wendland
    if term_class(k) is CubicSpline:

        def f_cubic(k, r):
            q = r * k.ih
            if q >= 2.0:
                return 0.0
            if q <= 1.0:
                return k.ad * k.ih * k.ih * (-3.0 + 2.25 * q)
            t = 2.0 - q
            return -0.75 * k.ad * k.ih * t * t / r

        return f_cubic


@jit
def evaluate(k, r):
    """W(r) and F(r) over an array of distances r [m] (for tests and plots)."""
    w = np.empty_like(r)
    f = np.empty_like(r)
    for i in range(r.size):
        w[i] = kernel_w(k, r[i])
        f[i] = kernel_f(k, r[i])
    return w, f
