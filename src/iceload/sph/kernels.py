"""Smoothing kernels of the study: cubic spline W3 and Lucy's quartic W4.

W3(q) = C3/h^d * {1 - 1.5 q^2 + 0.75 q^3 (0 <= q < 1); 0.25 (2 - q)^3 (1 <= q < 2); 0},
        C3 = 2/3, 10/(7 pi), 1/pi in 1D/2D/3D; support 2h.
W4(q) = C4/h^d * (1 + 3q)(1 - q)^3 (0 <= q < 1), C4 = 5/4, 5/pi, 105/(16 pi); support h.
q = r/h. ``dwdr`` is dW/dr (1/m^(d+1)); the gradient with respect to x_i of W(|x_i - x_j|)
is dwdr * (x_i - x_j)/r.

The kernel is chosen by an integer code fixed when the solver is built (CUBIC, QUARTIC);
the case file names it by string (KernelName).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

CUBIC = 0
QUARTIC = 1

_C3 = (2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi)
_C4 = (5.0 / 4.0, 5.0 / math.pi, 105.0 / (16.0 * math.pi))


def kernel_code(name) -> int:
    """KernelName (or its string) -> the integer code used inside compiled loops."""
    value = getattr(name, "value", name)
    return {"cubic": CUBIC, "quartic": QUARTIC}[value]


@njit(cache=True, inline="always")
def support_factor(kind: int) -> float:
    """Support radius in units of h: 2 for W3, 1 for W4."""
    return 2.0 if kind == CUBIC else 1.0


@njit(cache=True, inline="always")
def norm_constant(kind: int, dim: int) -> float:
    if kind == CUBIC:
        if dim == 1:
            return 2.0 / 3.0
        if dim == 2:
            return 10.0 / (7.0 * math.pi)
        return 1.0 / math.pi
    if dim == 1:
        return 5.0 / 4.0
    if dim == 2:
        return 5.0 / math.pi
    return 105.0 / (16.0 * math.pi)


@njit(cache=True, inline="always")
def shape_w(q: float, kind: int) -> float:
    """Dimensionless kernel shape: W = C/h^d * shape_w(r/h)."""
    if kind == CUBIC:
        if q < 1.0:
            return 1.0 - 1.5 * q * q + 0.75 * q * q * q
        if q < 2.0:
            t = 2.0 - q
            return 0.25 * t * t * t
        return 0.0
    if q < 1.0:
        t = 1.0 - q
        return (1.0 + 3.0 * q) * t * t * t
    return 0.0


@njit(cache=True, inline="always")
def shape_dw(q: float, kind: int) -> float:
    """d shape_w / dq: dW/dr = C/h^(d+1) * shape_dw(r/h)."""
    if kind == CUBIC:
        if q < 1.0:
            return -3.0 * q + 2.25 * q * q
        if q < 2.0:
            t = 2.0 - q
            return -0.75 * t * t
        return 0.0
    if q < 1.0:
        t = 1.0 - q
        return -12.0 * q * t * t
    return 0.0


@njit(cache=True, inline="always")
def value_factor(h: float, kind: int, dim: int) -> float:
    """C/h^d (loop drivers hoist it out of the pair loop)."""
    return norm_constant(kind, dim) / h ** dim


@njit(cache=True, inline="always")
def gradient_factor(h: float, kind: int, dim: int) -> float:
    """C/h^(d+1)."""
    return norm_constant(kind, dim) / h ** (dim + 1)


@njit(cache=True, inline="always")
def kernel_constants(h: float, kind: int, dim: int):
    """(1/h, C/h^(d+1), C/h^d, support^2): what the pair loops hoist out of the pair loop."""
    return (1.0 / h, gradient_factor(h, kind, dim), value_factor(h, kind, dim),
            (support_factor(kind) * h) ** 2)


@njit(cache=True, inline="always")
def kernel_w(r: float, h: float, kind: int, dim: int) -> float:
    """W(r, h) in 1/m^dim."""
    return value_factor(h, kind, dim) * shape_w(r / h, kind)


@njit(cache=True, inline="always")
def kernel_dwdr(r: float, h: float, kind: int, dim: int) -> float:
    """dW/dr in 1/m^(dim+1) (non-positive)."""
    return gradient_factor(h, kind, dim) * shape_dw(r / h, kind)


@njit(cache=True)
def kernel_values(r, h, kind, dim):
    """Vectorised W over an array of distances (for tests and post-processing)."""
    out = np.empty(r.shape[0])
    for k in range(r.shape[0]):
        out[k] = kernel_w(r[k], h, kind, dim)
    return out


@njit(cache=True)
def kernel_gradient(dx, h, kind, dim):
    """grad_i W(|dx|) for dx = x_i - x_j, shape (n, 3) -> (n, 3)."""
    out = np.zeros_like(dx)
    for k in range(dx.shape[0]):
        r = math.sqrt(dx[k, 0] ** 2 + dx[k, 1] ** 2 + dx[k, 2] ** 2)
        if r > 0.0:
            f = kernel_dwdr(r, h, kind, dim) / r
            for a in range(3):
                out[k, a] = f * dx[k, a]
    return out
