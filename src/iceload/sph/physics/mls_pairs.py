"""The MLS-based SPH (LS-DYNA FORM 12) as pure functions of one particle and one pair: the
moment sums, the velocity gradient, the stabilisation and viscosity pair forces, and the
adjoint (Galerkin) force. sph/passes.py composes them into passes (its docstrings hold the
formulas); the shape-function algebra is physics/mls.py.

Every function is inlined into its pass (``inline="always"``). ``MB_*``: the columns of the
neighbour record that the density pass writes and the stabilisation pass gathers (18
numbers of a pair's far end on two or three cache lines instead of about eight).
"""
from __future__ import annotations

import math

from numba import njit

from ...constitutive.ice import advance_particle_stress
from ...constitutive.materials import max_sound_speed
from ..kernels import kernel_constants, shape_dw, shape_w
from .mls import mls_inverse, shape_gradient, stabilization_eta, velocity_deviation
from .viscosity import monaghan_pi

MB_X = 0          # x (3)
MB_V = 3          # v (3)
MB_L = 6          # L, row-major (9)
MB_VOL = 15
MB_RHO = 16
MB_MASS = 17
MB_WIDTH = 18


@njit(cache=True, inline="always")
def value_constants(h, kind, dim):
    """1/h, the kernel value's constant, and W(0) / that constant."""
    inv_h, _, cw, _ = kernel_constants(h, kind, dim)
    w0 = shape_w(0.0, kind)
    return inv_h, cw, w0


@njit(cache=True, inline="always")
def self_moment(i, vol0, cw, w0):
    """The self term of m0, V_i W(0)."""
    m0 = vol0[i] * (cw * w0)
    return m0


@njit(cache=True, inline="always")
def moment_pair(j, x, v, vol0, xi, vi, kc):
    """With y = x_j - x_i, w = V_j W(|y|), u = w (v_j - v_i): the increments of m0, m1 = sum w y
    (3), M2 = sum w y y^T (6, upper), sum u (3) and sum u y^T (9, row-major)."""
    inv_h, cw, kind = kc
    y0 = x[j, 0] - xi[0]
    y1 = x[j, 1] - xi[1]
    y2 = x[j, 2] - xi[2]
    w = vol0[j] * cw * shape_w(math.sqrt(y0 * y0 + y1 * y1 + y2 * y2) * inv_h, kind)
    u0 = w * (v[j, 0] - vi[0])
    u1 = w * (v[j, 1] - vi[1])
    u2 = w * (v[j, 2] - vi[2])
    wy0 = w * y0
    wy1 = w * y1
    wy2 = w * y2
    return (w, wy0, wy1, wy2, wy0 * y0, wy0 * y1, wy0 * y2, wy1 * y1, wy1 * y2, wy2 * y2,
            u0, u1, u2, u0 * y0, u0 * y1, u0 * y2, u1 * y0, u1 * y1, u1 * y2,
            u2 * y0, u2 * y1, u2 * y2)


@njit(cache=True, inline="always")
def moment_inverse_and_gradient(i, m0, S, dim, ql, Minv_out, status_out, L_out):
    """M_i^{-1} (physics/mls.mls_inverse, its status) and L_i = A S^{-1} with
    A = sum w u (y - ybar)^T, ybar = m1 / m0 (S^{-1} = Minv[1:, 1:]); S the pass's 21 sums
    after m0 (m1, M2, sum u, sum u y^T)."""
    Mi = Minv_out[i]
    status_out[i] = mls_inverse(m0, (S[0], S[1], S[2]), (S[3], S[4], S[5], S[6], S[7], S[8]),
                                dim, ql, Mi)
    yb0 = S[0] / m0
    yb1 = S[1] / m0
    yb2 = S[2] / m0
    a00 = S[12] - S[9] * yb0
    a01 = S[13] - S[9] * yb1
    a02 = S[14] - S[9] * yb2
    a10 = S[15] - S[10] * yb0
    a11 = S[16] - S[10] * yb1
    a12 = S[17] - S[10] * yb2
    a20 = S[18] - S[11] * yb0
    a21 = S[19] - S[11] * yb1
    a22 = S[20] - S[11] * yb2
    L = L_out[i]
    for b in range(3):
        c0 = Mi[1, b + 1]
        c1 = Mi[2, b + 1]
        c2 = Mi[3, b + 1]
        L[0, b] = a00 * c0 + a01 * c1 + a02 * c2
        L[1, b] = a10 * c0 + a11 * c1 + a12 * c2
        L[2, b] = a20 * c0 + a21 * c1 + a22 * c2


@njit(cache=True, inline="always")
def mls_stress_update(i, L_out, dt, vol0, ice, law, work):
    """The constitutive update of particle i from its L_i, at its start-of-step volume."""
    advance_particle_stress(i, ice, L_out[i], dt, vol0[i], law, work)


@njit(cache=True, inline="always")
def density_and_record(i, L, x, v, mass, rho, dt, vol, nb):
    """rho_i <- rho_i exp(-tr(L_i) dt), V_i = m_i / rho_i, and the neighbour record nb[i]
    (the MB_* columns: x_i, v_i, L_i, V_i, rho_i, m_i)."""
    rho[i] *= math.exp(-(L[i, 0, 0] + L[i, 1, 1] + L[i, 2, 2]) * dt)
    vol[i] = mass[i] / rho[i]
    row = nb[i]
    for a in range(3):
        row[MB_X + a] = x[i, a]
        row[MB_V + a] = v[i, a]
        for b in range(3):
            row[MB_L + 3 * a + b] = L[i, a, b]
    row[MB_VOL] = vol[i]
    row[MB_RHO] = rho[i]
    row[MB_MASS] = mass[i]


@njit(cache=True, inline="always")
def pair_constants(h, kind, dim, mat):
    """1/h, the kernel's gradient and value constants, the fastest material's sound speed and
    the r floor 1e-12 h."""
    inv_h, cg, cw, _ = kernel_constants(h, kind, dim)
    c0 = max_sound_speed(mat)
    tiny = 1e-12 * h
    return inv_h, cg, cw, c0, tiny


@njit(cache=True, inline="always")
def record_start(i, nb):
    """x_i, v_i, rho_i, V_i, m_i from the neighbour record."""
    xi0 = nb[i, MB_X]
    xi1 = nb[i, MB_X + 1]
    xi2 = nb[i, MB_X + 2]
    vi0 = nb[i, MB_V]
    vi1 = nb[i, MB_V + 1]
    vi2 = nb[i, MB_V + 2]
    rhoi = nb[i, MB_RHO]
    voli = nb[i, MB_VOL]
    mi = nb[i, MB_MASS]
    return xi0, xi1, xi2, vi0, vi1, vi2, rhoi, voli, mi


@njit(cache=True, inline="always")
def stabilization_viscosity_pair(j, nb, i, pi, c, stab_coef):
    """One pair of the stabilisation and the viscosity: the increments of the stabilisation's
    force (3), T (9), its dissipation sum, then the viscous force (3) and power sum. pi =
    (x_i, v_i, rho_i, V_i, m_i); c = (h, 1/h, cg, cw, kind, c0, tiny, alpha, beta)."""
    xi0, xi1, xi2, vi0, vi1, vi2, rhoi, voli, mi = pi
    h, inv_h, cg, cw, kind, c0, tiny, alpha, beta = c
    ri = nb[i]
    rj = nb[j]
    d0 = rj[MB_X] - xi0
    d1 = rj[MB_X + 1] - xi1
    d2 = rj[MB_X + 2] - xi2
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    r = math.sqrt(r2)
    q = r * inv_h
    u0 = rj[MB_V] - vi0
    u1 = rj[MB_V + 1] - vi1
    u2 = rj[MB_V + 2] - vi2
    # stabilisation (eta = 0 when stab_coef = 0)
    eta = stabilization_eta(stab_coef, voli, rj[MB_VOL], cw * shape_w(q, kind), r2, h)
    e0, e1, e2 = velocity_deviation(u0, u1, u2, d0, d1, d2, ri, rj, MB_L)
    g0 = eta * e0
    g1 = eta * e1
    g2 = eta * e2
    # Monaghan: x_i - x_j = -d, v_i - v_j = -u, grad_i W = fw (x_i - x_j); Pi = 0 for
    # receding pairs, r floored for a coincident pair (d = 0: no force)
    vdx = u0 * d0 + u1 * d1 + u2 * d2
    pi_ij = monaghan_pi(vdx, r2, h, c0, 0.5 * (rhoi + rj[MB_RHO]), alpha, beta)
    rr = max(r, tiny)
    mpi = rj[MB_MASS] * pi_ij * cg * shape_dw(q, kind) / rr
    return (g0, g1, g2, g0 * d0, g0 * d1, g0 * d2, g1 * d0, g1 * d1, g1 * d2,
            g2 * d0, g2 * d1, g2 * d2, g0 * e0 + g1 * e1 + g2 * e2,
            mi * mpi * d0, mi * mpi * d1, mi * mpi * d2, mpi * vdx)


@njit(cache=True, inline="always")
def stabilization_viscosity_out(i, FT, pi, skip, sigma, Q_out, f_out, visc_power):
    """Q_i = V_i sigma_i - T_i / 2 (zero for a skipped particle), the pair force f_i (N) and
    the dissipation 1/2 sum eta |delta|^2 + 1/2 m_i sum m_j Pi_ij v_ij . e_ij (W)."""
    voli = pi[7]
    mi = pi[8]
    if not skip[i]:
        s = sigma[i]
        Q = Q_out[i]
        Q[0, 0] = voli * s[0, 0] - 0.5 * FT[3]
        Q[0, 1] = voli * s[0, 1] - 0.5 * FT[4]
        Q[0, 2] = voli * s[0, 2] - 0.5 * FT[5]
        Q[1, 0] = voli * s[1, 0] - 0.5 * FT[6]
        Q[1, 1] = voli * s[1, 1] - 0.5 * FT[7]
        Q[1, 2] = voli * s[1, 2] - 0.5 * FT[8]
        Q[2, 0] = voli * s[2, 0] - 0.5 * FT[9]
        Q[2, 1] = voli * s[2, 1] - 0.5 * FT[10]
        Q[2, 2] = voli * s[2, 2] - 0.5 * FT[11]
    else:
        for a in range(3):
            for b in range(3):
                Q_out[i, a, b] = 0.0
    f_out[i, 0] = FT[0]
    f_out[i, 1] = FT[1]
    f_out[i, 2] = FT[2]
    visc_power[i] = 0.5 * FT[12] + 0.5 * mi * FT[13]


@njit(cache=True, inline="always")
def force_start(i, x, vol0, Minv, Q, acc, cw, w0):
    """x_i, V_i W's constant, and f_i's start: the pair forces already in acc minus the self
    term Q_i grad psi_i(x_i)."""
    xi0 = x[i, 0]
    xi1 = x[i, 1]
    xi2 = x[i, 2]
    wi = vol0[i] * cw
    g0, g1, g2 = shape_gradient(Minv[i], 0.0, 0.0, 0.0, wi * w0)
    Qi = Q[i]
    f0 = acc[i, 0] - (Qi[0, 0] * g0 + Qi[0, 1] * g1 + Qi[0, 2] * g2)
    f1 = acc[i, 1] - (Qi[1, 0] * g0 + Qi[1, 1] * g1 + Qi[1, 2] * g2)
    f2 = acc[i, 2] - (Qi[2, 0] * g0 + Qi[2, 1] * g1 + Qi[2, 2] * g2)
    return xi0, xi1, xi2, wi, f0, f1, f2


@njit(cache=True, inline="always")
def force_pair(j, x, Minv, Q, xi, wi, inv_h, kind):
    """-Q_k grad psi_i(x_k) for the neighbour k = j: grad psi_i(x_k) = rows 1..3 of
    M_k^{-1} p(x_i - x_k) V_i W(|x_i - x_k|)."""
    y0 = xi[0] - x[j, 0]
    y1 = xi[1] - x[j, 1]
    y2 = xi[2] - x[j, 2]
    w = wi * shape_w(math.sqrt(y0 * y0 + y1 * y1 + y2 * y2) * inv_h, kind)
    g0, g1, g2 = shape_gradient(Minv[j], y0, y1, y2, w)
    Qk = Q[j]
    return (-(Qk[0, 0] * g0 + Qk[0, 1] * g1 + Qk[0, 2] * g2),
            -(Qk[1, 0] * g0 + Qk[1, 1] * g1 + Qk[1, 2] * g2),
            -(Qk[2, 0] * g0 + Qk[2, 1] * g1 + Qk[2, 2] * g2))


@njit(cache=True, inline="always")
def force_out(i, f0, f1, f2, skip, mass, acc):
    """a_i = f_i / m_i (zero for a skipped particle)."""
    if skip[i]:
        acc[i, 0] = 0.0
        acc[i, 1] = 0.0
        acc[i, 2] = 0.0
    else:
        inv_m = 1.0 / mass[i]
        acc[i, 0] = f0 * inv_m
        acc[i, 1] = f1 * inv_m
        acc[i, 2] = f2 * inv_m
