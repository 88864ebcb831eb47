"""Numba loop kernels of the beam column (structure/beam.py): banded matrix-vector product
and Cholesky solve, the leapfrog step with centred damping, and the point-load distribution
and interpolation along the axis. No physics constants here; beam.py owns the formulas."""
from __future__ import annotations

import math

from numba import njit

# ----------------------------------------------------------------------------- kernels
@njit(cache=True)
def _sym_band_matvec(ab, x, out):
    """out = A x, A symmetric in LAPACK upper band form ab[u + i - j, j] = A[i, j]."""
    u = ab.shape[0] - 1
    n = x.size
    for j in range(n):
        out[j] = ab[u, j] * x[j]
    for j in range(n):
        xj = x[j]
        acc = 0.0
        for r in range(max(0, u - j), u):
            i = j + r - u
            a = ab[r, j]
            out[i] += a * xj
            acc += a * x[i]
        out[j] += acc


@njit(cache=True)
def _band_cho_solve(cb, b):
    """Solve (U^T U) x = b in place, U upper band form (scipy.linalg.cholesky_banded)."""
    u = cb.shape[0] - 1
    n = b.size
    for j in range(n):                      # U^T y = b
        s = b[j]
        for r in range(max(0, u - j), u):
            s -= cb[r, j] * b[j + r - u]
        b[j] = s / cb[u, j]
    for i in range(n - 1, -1, -1):          # U x = y
        s = b[i]
        for j in range(i + 1, min(n, i + u + 1)):
            s -= cb[u + i - j, j] * b[j]
        b[i] = s / cb[u, i]


@njit(cache=True)
def _leapfrog(kb, m, minv, cb, beta, dt, u, v, a, f, w, r):
    """One central-difference step on the free DOFs (flat arrays); see module docstring."""
    n = u.size
    if beta > 0.0:
        for i in range(n):
            w[i] = u[i] + 0.5 * beta * v[i]
        _sym_band_matvec(kb, w, r)                          # r = K (u + beta/2 v)
        for i in range(n):
            r[i] = dt * (f[i] - r[i]) + m[i] * v[i]
        _band_cho_solve(cb, r)                              # r = v[n+1/2]
        for i in range(n):
            a[i] = (r[i] - v[i]) / dt
            v[i] = r[i]
            u[i] += dt * r[i]
    else:
        _sym_band_matvec(kb, u, r)
        for i in range(n):
            vn = v[i] + dt * minv[i] * (f[i] - r[i])
            a[i] = (vn - v[i]) / dt
            v[i] = vn
            u[i] += dt * vn


@njit(cache=True)
def _locate1(z, base_z, h, elements):
    s = (z - base_z) / h
    e = math.floor(s)
    if e < 0:
        e = 0
    elif e > elements - 1:
        e = elements - 1
    xi = s - e
    if xi < 0.0:
        xi = 0.0
    elif xi > 1.0:
        xi = 1.0
    return int(e), xi


@njit(cache=True)
def _distribute_kernel(p, f, base_z, h, elements, out):
    for k in range(p.shape[0]):
        f0, f1, f2 = f[k, 0], f[k, 1], f[k, 2]
        if f0 == 0.0 and f1 == 0.0 and f2 == 0.0:
            continue
        e, xi = _locate1(p[k, 2], base_z, h, elements)
        x, y = p[k, 0], p[k, 1]
        dz = p[k, 2] - (base_z + (e + xi) * h)            # 0 inside the column
        m0 = y * f2 - dz * f1
        m1 = dz * f0 - x * f2
        m2 = x * f1 - y * f0
        wa = 1.0 - xi
        out[e, 0] += wa * f0
        out[e, 1] += wa * f1
        out[e, 2] += wa * f2
        out[e, 3] += wa * m0
        out[e, 4] += wa * m1
        out[e, 5] += wa * m2
        out[e + 1, 0] += xi * f0
        out[e + 1, 1] += xi * f1
        out[e + 1, 2] += xi * f2
        out[e + 1, 3] += xi * m0
        out[e + 1, 4] += xi * m1
        out[e + 1, 5] += xi * m2


@njit(cache=True)
def _interp_kernel(u, z, base_z, h, phi, ux, uy, rz):
    """Timoshenko (interdependent) shape functions: Friedman & Kosmatka (1993)."""
    elements = u.shape[0] - 1
    c = 1.0 / (1.0 + phi)
    for k in range(z.size):
        e, xi = _locate1(z[k], base_z, h, elements)
        x2 = xi * xi
        x3 = x2 * xi
        n1 = c * (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi)
        n2 = c * h * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi)
        n3 = c * (-2.0 * x3 + 3.0 * x2 + phi * xi)
        n4 = c * h * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi)
        ux[k] = n1 * u[e, 0] + n2 * u[e, 4] + n3 * u[e + 1, 0] + n4 * u[e + 1, 4]
        uy[k] = n1 * u[e, 1] - n2 * u[e, 3] + n3 * u[e + 1, 1] - n4 * u[e + 1, 3]
        rz[k] = (1.0 - xi) * u[e, 5] + xi * u[e + 1, 5]
