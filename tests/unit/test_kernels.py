"""Kernels: normalisation, gradient factor against finite differences, DualSPHysics constants."""

import math

import numpy as np
import pytest

from sphcore.core.kernels import AnyKernel, CubicSpline, Wendland, as_any, evaluate, kernel_f, kernel_w, make_kernel


@pytest.mark.parametrize("name", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_normalised(name, dim):
    h = 0.013
    k = make_kernel(name, h, dim)
    r = np.linspace(0.0, 2 * h, 200001)
    w, _ = evaluate(k, r)
    shell = 2 * math.pi * r if dim == 2 else 4 * math.pi * r**2
    f = w * shell
    integral = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r)))  # the trapezoidal rule (numpy 1.26 has no trapezoid)
    assert abs(integral - 1.0) < 1e-8, integral


@pytest.mark.parametrize("name", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_gradient_factor_is_dwdr_over_r(name, dim):
    h = 0.5
    k = make_kernel(name, h, dim)
    r = np.linspace(0.01, 1.99, 397) * h
    eps = 1e-7 * h
    wp, _ = evaluate(k, r + eps)
    wm, _ = evaluate(k, r - eps)
    _, f = evaluate(k, r)
    dwdr = (wp - wm) / (2 * eps)
    np.testing.assert_allclose(f * r, dwdr, rtol=1e-6, atol=1e-9 * abs(dwdr).max())
    assert (f <= 0).all()


def test_wendland_constants_match_dualsphysics():
    # docs/physics.md §1: alpha_D = 7/(4 pi h^2) (2D), 21/(16 pi h^3) (3D); F = -5 alpha_D (1-q/2)^3 / h^2
    h = 1.0
    k2, k3 = make_kernel("wendland", h, 2), make_kernel("wendland", h, 3)
    assert isinstance(k2, Wendland)
    assert k2.ad == pytest.approx(0.557, abs=1e-3) and k3.ad == pytest.approx(0.41778, abs=1e-5)
    assert k2.fc == pytest.approx(-2.7852, abs=1e-3) and k3.fc == pytest.approx(-2.08891, abs=1e-5)
    w, f = evaluate(k2, np.array([0.0, 2.0, 2.5]))
    assert w[0] == pytest.approx(k2.ad) and w[1] == 0 and w[2] == 0 and f[2] == 0


def test_cubic_is_continuous_at_q1():
    k = make_kernel("cubic", 1.0, 2)
    assert isinstance(k, CubicSpline)
    w, f = evaluate(k, np.array([1 - 1e-12, 1 + 1e-12]))
    assert w[0] == pytest.approx(w[1], rel=1e-9) and f[0] == pytest.approx(f[1], rel=1e-9)


def test_unknown_kernel():
    with pytest.raises(ValueError, match="unknown kernel"):
        make_kernel("gauss", 1.0, 2)


@pytest.mark.parametrize("name", ["wendland", "cubic"])
def test_a_kernel_reads_the_same_in_plain_python_as_jitted(name):
    """kernel_w and kernel_f pick the formula by the kernel's class in plain Python (what the
    CUDA simulator runs) as the jitted code does at compile time: the same values, bit for bit."""
    k = make_kernel(name, 0.013, 2)
    r = np.linspace(1e-4, 2.1 * 0.013, 57)
    w, f = evaluate(k, r)
    assert [kernel_w(k, float(x)) for x in r] == w.tolist()
    assert [kernel_f(k, float(x)) for x in r] == f.tolist()


@pytest.mark.parametrize("name", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_any_kernel_is_the_same_kernel(name, dim):
    """as_any(k) picks k's formula at run time (the passes outside the pair loop take it): the
    same W and F as k, bit for bit, jitted and in plain Python, across the cubic's two pieces."""
    k = make_kernel(name, 0.013, dim)
    a = as_any(k)
    assert isinstance(a, AnyKernel) and a.h == k.h
    r = np.linspace(1e-4, 2.1 * 0.013, 57)
    w, f = evaluate(k, r)
    wa, fa = evaluate(a, r)
    assert wa.tolist() == w.tolist() and fa.tolist() == f.tolist()
    assert [kernel_w(a, float(x)) for x in r] == w.tolist()
    assert [kernel_f(a, float(x)) for x in r] == f.tolist()
