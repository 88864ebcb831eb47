"""Smoothing kernels W3 (cubic spline) and W4 (Lucy quartic) against the study's formulas.

Every expectation is independent of the code under test: exact integrals (quadrature),
finite differences, and the closed-form kernels re-typed from the study.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from iceload.sph.kernels import (CUBIC, QUARTIC, kernel_dwdr, kernel_gradient, kernel_values,
                                 kernel_w, support_factor)

KINDS = (CUBIC, QUARTIC)
DIMS = (1, 2, 3)
# The study's normalisation constants (per h^dim).
C3 = {1: 2.0 / 3.0, 2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}
C4 = {1: 5.0 / 4.0, 2: 5.0 / math.pi, 3: 105.0 / (16.0 * math.pi)}
H_VALUES = (0.37, 1.0, 2.5)


def reference_w(r, h, kind, dim):
    """Closed-form W3 / W4 typed from the study (independent of the package)."""
    q = r / h
    if kind == CUBIC:
        c = C3[dim] / h ** dim
        if q < 1.0:
            return c * (1.0 - 1.5 * q ** 2 + 0.75 * q ** 3)
        if q < 2.0:
            return c * 0.25 * (2.0 - q) ** 3
        return 0.0
    c = C4[dim] / h ** dim
    if q < 1.0:
        return c * (1.0 + 3.0 * q) * (1.0 - q) ** 3
    return 0.0


def test_kind_constants():
    assert CUBIC == 0
    assert QUARTIC == 1


def test_support_factor():
    assert support_factor(CUBIC) == 2.0
    assert support_factor(QUARTIC) == 1.0


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("h", H_VALUES)
def test_integral_is_one(kind, dim, h):
    """int W dV = 1 over R^dim by radial quadrature (break at q = 1)."""
    rmax = support_factor(kind) * h
    if dim == 1:
        measure = lambda r: 2.0  # noqa: E731
    elif dim == 2:
        measure = lambda r: 2.0 * math.pi * r  # noqa: E731
    else:
        measure = lambda r: 4.0 * math.pi * r * r  # noqa: E731
    pieces = [(0.0, h)] + ([(h, rmax)] if rmax > h else [])
    total = 0.0
    for a, b in pieces:
        val, _ = quad(lambda r: measure(r) * kernel_w(r, h, kind, dim), a, b,
                      epsabs=1e-14, epsrel=1e-13, limit=200)
        total += val
    assert total == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("h", H_VALUES)
def test_normalisation_constants_at_origin(dim, h):
    """W(0) = C / h^dim (both kernels equal 1 at q = 0 before normalisation)."""
    assert kernel_w(0.0, h, CUBIC, dim) == pytest.approx(C3[dim] / h ** dim, rel=1e-14)
    assert kernel_w(0.0, h, QUARTIC, dim) == pytest.approx(C4[dim] / h ** dim, rel=1e-14)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dim", DIMS)
def test_matches_closed_form(kind, dim):
    h = 0.37
    r = np.linspace(0.0, 2.5 * h, 1001)
    expected = np.array([reference_w(v, h, kind, dim) for v in r])
    got = kernel_values(r, h, kind, dim)
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-13 * expected.max())
    # the scalar and vectorised versions agree
    np.testing.assert_array_equal(got, np.array([kernel_w(v, h, kind, dim) for v in r]))


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dim", DIMS)
def test_zero_beyond_support_and_positive_inside(kind, dim):
    h = 0.37
    rs = support_factor(kind) * h
    for r in (rs, rs * (1 + 1e-12), 1.5 * rs, 10.0 * rs, 1e6):
        assert kernel_w(r, h, kind, dim) == 0.0
        assert kernel_dwdr(r, h, kind, dim) == 0.0
    inside = np.linspace(0.0, rs * (1 - 1e-6), 500)
    assert np.all(kernel_values(inside, h, kind, dim) > 0.0)
    # W is non-increasing in r and dW/dr <= 0
    w = kernel_values(inside, h, kind, dim)
    assert np.all(np.diff(w) <= 0.0)
    assert all(kernel_dwdr(r, h, kind, dim) <= 0.0 for r in inside)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dim", DIMS)
def test_continuity_at_breakpoints(kind, dim):
    """W and dW/dr are continuous at q = 1 (cubic) and vanish at the support edge."""
    h = 0.37
    eps = 1e-9 * h
    rs = support_factor(kind) * h
    w0 = kernel_w(0.0, h, kind, dim)
    assert kernel_w(rs - eps, h, kind, dim) == pytest.approx(0.0, abs=1e-12 * w0)
    assert kernel_dwdr(rs - eps, h, kind, dim) == pytest.approx(0.0, abs=1e-6 * w0 / h)
    if kind == CUBIC:
        assert kernel_w(h - eps, h, kind, dim) == pytest.approx(kernel_w(h + eps, h, kind, dim),
                                                                rel=1e-8)
        assert kernel_dwdr(h - eps, h, kind, dim) == pytest.approx(
            kernel_dwdr(h + eps, h, kind, dim), rel=1e-7)
        # W3(q=1) = C/4 h^-d, dW3/dr(q=1) = -3/4 C h^-(d+1)
        assert kernel_w(h, h, kind, dim) == pytest.approx(0.25 * C3[dim] / h ** dim, rel=1e-14)
        assert kernel_dwdr(h, h, kind, dim) == pytest.approx(-0.75 * C3[dim] / h ** (dim + 1),
                                                             rel=1e-14)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("h", (0.37, 2.5))
def test_dwdr_matches_finite_differences(kind, dim, h):
    rs = support_factor(kind) * h
    step = 1e-6 * h
    r = np.linspace(0.013 * h, rs - 0.013 * h, 157)
    fd = (kernel_values(r + step, h, kind, dim) - kernel_values(r - step, h, kind, dim)) / (2 * step)
    got = np.array([kernel_dwdr(v, h, kind, dim) for v in r])
    scale = np.abs(got).max()
    np.testing.assert_allclose(got, fd, rtol=0, atol=1e-6 * scale)


@pytest.mark.parametrize("kind", KINDS)
def test_dwdr_at_origin_is_zero(kind):
    for dim in DIMS:
        assert kernel_dwdr(0.0, 0.37, kind, dim) == 0.0


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dim", DIMS)
def test_gradient_matches_finite_differences(kind, dim):
    """grad_i W(|x_i - x_j|) component by component vs central differences of W(|dx|)."""
    h = 0.37
    rs = support_factor(kind) * h
    rng = np.random.default_rng(42 + 10 * kind + dim)
    n = 200
    direction = rng.normal(size=(n, 3))
    if dim < 3:
        direction[:, dim:] = 0.0
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    radius = rng.uniform(0.02 * rs, 0.98 * rs, n)
    dx = direction * radius[:, None]
    got = kernel_gradient(dx, h, kind, dim)
    step = 1e-6 * h
    fd = np.zeros_like(dx)
    for a in range(3):
        e = np.zeros(3)
        e[a] = step
        plus = kernel_values(np.linalg.norm(dx + e, axis=1), h, kind, dim)
        minus = kernel_values(np.linalg.norm(dx - e, axis=1), h, kind, dim)
        fd[:, a] = (plus - minus) / (2 * step)
    scale = np.abs(fd).max()
    np.testing.assert_allclose(got, fd, rtol=0, atol=1e-6 * scale)
    # radial: the component along dx/r is dW/dr (<= 0), the transverse part vanishes
    along = np.einsum("ij,ij->i", got, direction)
    slope = (kernel_values(radius + step, h, kind, dim)
             - kernel_values(radius - step, h, kind, dim)) / (2 * step)
    np.testing.assert_allclose(along, slope, rtol=0, atol=1e-6 * scale)
    transverse = got - along[:, None] * direction
    np.testing.assert_allclose(transverse, 0.0, atol=1e-12 * scale)
    assert np.all(along <= 0.0)


@pytest.mark.parametrize("kind", KINDS)
def test_gradient_is_antisymmetric_and_zero_at_coincidence(kind):
    rng = np.random.default_rng(7)
    dx = rng.normal(scale=0.2, size=(50, 3))
    dx[0] = 0.0
    g_plus = kernel_gradient(dx, 0.37, kind, 3)
    g_minus = kernel_gradient(-dx, 0.37, kind, 3)
    np.testing.assert_array_equal(g_plus, -g_minus)
    np.testing.assert_array_equal(g_plus[0], np.zeros(3))
    far = np.array([[10.0, 0.0, 0.0], [0.0, 0.0, 2 * 0.37 * support_factor(kind)]])
    np.testing.assert_array_equal(kernel_gradient(far, 0.37, kind, 3), np.zeros((2, 3)))
