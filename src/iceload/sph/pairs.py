"""The physics of the symmetric formulation's pair passes, as pure functions of one particle.

Each gather pass is a triple (sph/drivers.py): ``start(i, data)`` gives particle i's
accumulator, a tuple of floats; ``pair(i, j, acc, data)`` adds neighbour j's part and
returns the new tuple; ``finish(i, acc, data)`` writes particle i's results. ``data`` is the
pass's flat tuple of arrays and constants (its layout is written above each triple; the
entry points in sph/loops.py build it). The loops that call them are generated
(sph/_gather.py, from the template in sph/drivers.py), so these functions are the whole of
each pass's physics.
"""
from __future__ import annotations

import math

from numba import njit

from ..constitutive.ice import advance_particle_stress
from ..records import IceFields, Law, Work
from .kernels import shape_dw, shape_w
from .physics.gradient import invert_correction
from .physics.mls import velocity_deviation
from .physics.viscosity import monaghan_pi

# r^2 + CRUSHED_ETA2 h^2 in the crushed stabilisation's coefficient: crushed particles pressed
# closer than h/2 do not raise it further (with the MLS form's 0.01 h^2 its explicit stability
# limit fell below the step where crushed ice was compacted, and a 3D run blew up)
CRUSHED_ETA2 = 0.25

# ------------------------------------------------------------------------ deformation
# data: 0 x, 1 v, 2 vol, 3 1/h, 4 gradient constant, 5 r floor, 6 kernel code, 7 dim,
# 8 C out, 9 L out, 10-14 the IceFields arrays (sigma, eps_p, crush, failed, newly_failed),
# 15 material table, 16 failure mode, 17 dt, 18-20 the Work arrays (stress, plastic, crushed)


@njit(cache=True)
def deformation_start(i, data):
    """(x_i, v_i, M_i, Lraw_i): particle i's position and velocity, the sums at zero."""
    x = data[0]
    v = data[1]
    return (x[i, 0], x[i, 1], x[i, 2], v[i, 0], v[i, 1], v[i, 2],
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def deformation_pair(i, j, acc, data):
    """Neighbour j's part of M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij and of
    Lraw_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij."""
    x = data[0]
    v = data[1]
    vol = data[2]
    inv_h = data[3]
    cg = data[4]
    tiny = data[5]
    kind = data[6]
    (xi0, xi1, xi2, vi0, vi1, vi2, m00, m01, m02, m10, m11, m12, m20, m21, m22,
     l00, l01, l02, l10, l11, l12, l20, l21, l22) = acc
    d0 = xi0 - x[j, 0]
    d1 = xi1 - x[j, 1]
    d2 = xi2 - x[j, 2]
    r = max(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2), tiny)
    gw = cg * shape_dw(r * inv_h, kind) / r
    f = vol[j] * gw
    g0 = f * d0
    g1 = f * d1
    g2 = f * d2
    u0 = v[j, 0] - vi0
    u1 = v[j, 1] - vi1
    u2 = v[j, 2] - vi2
    return (xi0, xi1, xi2, vi0, vi1, vi2,
            m00 - d0 * g0, m01 - d0 * g1, m02 - d0 * g2,
            m10 - d1 * g0, m11 - d1 * g1, m12 - d1 * g2,
            m20 - d2 * g0, m21 - d2 * g1, m22 - d2 * g2,
            l00 + u0 * g0, l01 + u0 * g1, l02 + u0 * g2,
            l10 + u1 * g0, l11 + u1 * g1, l12 + u1 * g2,
            l20 + u2 * g0, l21 + u2 * g1, l22 + u2 * g2)


@njit(cache=True)
def deformation_finish(i, acc, data):
    """C_i = M_i^{-T}, L_i = Lraw_i C_i^T, then particle i's stress update."""
    vol = data[2]
    dim = data[7]
    C_out = data[8]
    L_out = data[9]
    (xi0, xi1, xi2, vi0, vi1, vi2, m00, m01, m02, m10, m11, m12, m20, m21, m22,
     l00, l01, l02, l10, l11, l12, l20, l21, l22) = acc
    C = C_out[i]
    invert_correction(m00, m01, m02, m10, m11, m12, m20, m21, m22, dim, C)
    # L = Lraw C^T  (L_ab = sum_c Lraw_ac C_bc)
    L = L_out[i]
    for b in range(3):
        L[0, b] = l00 * C[b, 0] + l01 * C[b, 1] + l02 * C[b, 2]
        L[1, b] = l10 * C[b, 0] + l11 * C[b, 1] + l12 * C[b, 2]
        L[2, b] = l20 * C[b, 0] + l21 * C[b, 1] + l22 * C[b, 2]
    advance_particle_stress(i, IceFields(data[10], data[11], data[12], data[13], data[14]),
                            L, data[17], vol[i], Law(data[15], data[16]),
                            Work(data[18], data[19], data[20]))


# ------------------------------------------------------------------------ stabilisation
# reach: data 0 weight, 1 skip, 2 inactive out: whether a particle's support holds any weight


@njit(cache=True)
def reach_start(i, data):
    return data[0][i]


@njit(cache=True)
def reach_pair(i, j, acc, data):
    return max(acc, data[0][j])


@njit(cache=True)
def reach_finish(i, acc, data):
    """inactive[i] = 1 where particle i is out of the sums or nothing in its support is
    weighted (its stabilisation is zero)."""
    data[2][i] = 1 if data[1][i] or not acc > 0.0 else 0


# stabilisation: data 0 x, 1 v, 2 mass, 3 vol, 4 weight, 5 L (N, 9), 6 1/h, 7 value constant,
# 8 kernel code, 9 coef, 10 h, 11 T out, 12 force out, 13 power out


@njit(cache=True)
def stabilization_start(i, data):
    """(x_i, v_i, V_i, w_i, f_i, T_i, power_i) with the sums at zero."""
    x = data[0]
    v = data[1]
    return (x[i, 0], x[i, 1], x[i, 2], v[i, 0], v[i, 1], v[i, 2], data[3][i], data[4][i],
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def stabilization_pair(i, j, acc, data):
    """eta_ij delta_ij and its tensor and dissipation (sph/loops.stabilization_pass)."""
    x = data[0]
    v = data[1]
    vol = data[3]
    weight = data[4]
    L9 = data[5]
    inv_h = data[6]
    cw = data[7]
    kind = data[8]
    coef = data[9]
    h = data[10]
    (xi0, xi1, xi2, vi0, vi1, vi2, voli, wi, f0, f1, f2,
     t00, t01, t02, t10, t11, t12, t20, t21, t22, p_stab) = acc
    d0 = x[j, 0] - xi0
    d1 = x[j, 1] - xi1
    d2 = x[j, 2] - xi2
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    q = math.sqrt(r2) * inv_h
    eta = max(wi, weight[j]) * coef * voli * vol[j] * cw * shape_w(q, kind) / (
        r2 + CRUSHED_ETA2 * h * h)
    e0, e1, e2 = velocity_deviation(v[j, 0] - vi0, v[j, 1] - vi1, v[j, 2] - vi2,
                                    d0, d1, d2, L9[i], L9[j], 0)
    g0 = eta * e0
    g1 = eta * e1
    g2 = eta * e2
    return (xi0, xi1, xi2, vi0, vi1, vi2, voli, wi, f0 + g0, f1 + g1, f2 + g2,
            t00 + g0 * d0, t01 + g0 * d1, t02 + g0 * d2,
            t10 + g1 * d0, t11 + g1 * d1, t12 + g1 * d2,
            t20 + g2 * d0, t21 + g2 * d1, t22 + g2 * d2,
            p_stab + g0 * e0 + g1 * e1 + g2 * e2)


@njit(cache=True)
def stabilization_finish(i, acc, data):
    mass = data[2]
    T = data[11][i]
    a_out = data[12]
    power = data[13]
    (xi0, xi1, xi2, vi0, vi1, vi2, voli, wi, f0, f1, f2,
     t00, t01, t02, t10, t11, t12, t20, t21, t22, p_stab) = acc
    T[0, 0] = t00
    T[0, 1] = t01
    T[0, 2] = t02
    T[1, 0] = t10
    T[1, 1] = t11
    T[1, 2] = t12
    T[2, 0] = t20
    T[2, 1] = t21
    T[2, 2] = t22
    a_out[i, 0] = f0 / mass[i]
    a_out[i, 1] = f1 / mass[i]
    a_out[i, 2] = f2 / mass[i]
    power[i] = 0.5 * p_stab


# ------------------------------------------------------------------------ momentum
# the neighbour record of momentum_pass: one row per particle, what a pair reads of its far
# end side by side (written by corrected_stress_pass)
SB_X = 0          # x (3)
SB_V = 3          # v (3)
SB_MASS = 6
SB_RHO = 7
SB_VOL = 8
SB_P = 9          # P = V Q, row-major (9)
SB_WIDTH = 18


@njit(cache=True, inline="always")
def _momentum_pair(pi, rj, c):
    """One pair of momentum_pass: (d, r, e = grad_i W_ij, V_j e, P_j e, -m_j Pi_ij e, the
    viscous power m_j Pi_ij v_ij . e), branch-free but for monaghan_pi's receding-pair select.
    pi = (x_i, v_i, rho_i) as 7 floats; rj the neighbour record of j (corrected_stress_pass);
    c = (h, 1/h, kernel gradient constant, kernel code, sound speed, alpha, beta, r floor),
    the pass's constants."""
    xi0, xi1, xi2, vi0, vi1, vi2, rhoi = pi
    h, inv_h, cg, kind, c0, alpha, beta, tiny = c
    d0 = xi0 - rj[SB_X]
    d1 = xi1 - rj[SB_X + 1]
    d2 = xi2 - rj[SB_X + 2]
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    r = max(math.sqrt(r2), tiny)
    fw = cg * shape_dw(r * inv_h, kind) / r
    e0 = fw * d0
    e1 = fw * d1
    e2 = fw * d2
    vj = rj[SB_VOL]
    u0 = vi0 - rj[SB_V]
    u1 = vi1 - rj[SB_V + 1]
    u2 = vi2 - rj[SB_V + 2]
    vdx = u0 * d0 + u1 * d1 + u2 * d2
    f = rj[SB_MASS] * monaghan_pi(vdx, r2, h, c0, 0.5 * (rhoi + rj[SB_RHO]), alpha,
                                  beta)  # 0: receding
    return (r, e0, e1, e2, vj * e0, vj * e1, vj * e2,
            rj[SB_P] * e0 + rj[SB_P + 1] * e1 + rj[SB_P + 2] * e2,
            rj[SB_P + 3] * e0 + rj[SB_P + 4] * e1 + rj[SB_P + 5] * e2,
            rj[SB_P + 6] * e0 + rj[SB_P + 7] * e1 + rj[SB_P + 8] * e2,
            -f * e0, -f * e1, -f * e2, f * (u0 * e0 + u1 * e1 + u2 * e2))


@njit(cache=True, inline="always")
def _power(x, bits):
    """x ** n for an integer n in 0..31 given as its 5 binary digits ``bits`` (floats 0 or 1):
    prod_k (bits_k x^(2^k) + 1 - bits_k), each factor exactly x^(2^k) or 1; float arithmetic
    only (no library call, no branch, no integer test: the pair loop stays vectorisable)."""
    y = 1.0
    b = x
    for k in range(5):
        y *= bits[k] * b + (1.0 - bits[k])
        b *= b
    return y


# data: 0 nb (the neighbour records), 1 Q, 2 acceleration out, 3 viscous power out, 4 h,
# 5 1/h, 6 gradient constant, 7 kernel code, 8 sound speed, 9 alpha, 10 beta, 11 r floor,
# 12 value constant, 13 1 / W(dp), 14-18 the binary digits of Gray's exponent, 19 R


@njit(cache=True)
def momentum_start(i, data):
    """(x_i, v_i, rho_i, sum V_j e, sum P_j e, the viscous force sum, its power)."""
    ri = data[0][i]
    return (ri[SB_X], ri[SB_X + 1], ri[SB_X + 2], ri[SB_V], ri[SB_V + 1], ri[SB_V + 2],
            ri[SB_RHO], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def momentum_pair(i, j, acc, data):
    """Neighbour j's stress and viscosity terms (_momentum_pair)."""
    nb = data[0]
    c = (data[4], data[5], data[6], data[7], data[8], data[9], data[10], data[11])
    xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0, s1, s2, t0, t1, t2, b0, b1, b2, pv = acc
    (r, e0, e1, e2, ds0, ds1, ds2, dt0, dt1, dt2, db0, db1, db2,
     dpv) = _momentum_pair((xi0, xi1, xi2, vi0, vi1, vi2, rhoi), nb[j], c)
    return (xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0 + ds0, s1 + ds1, s2 + ds2,
            t0 + dt0, t1 + dt1, t2 + dt2, b0 + db0, b1 + db1, b2 + db2, pv + dpv)


@njit(cache=True)
def momentum_finish(i, acc, data):
    """a_i = (Q_i sum_j V_j e_ij + sum_j P_j e_ij) / rho_i + the viscous term; the power."""
    nb = data[0]
    Q = data[1]
    out = data[2]
    power = data[3]
    xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0, s1, s2, t0, t1, t2, b0, b1, b2, pv = acc
    inv_rhoi = 1.0 / rhoi
    out[i, 0] = (Q[i, 0, 0] * s0 + Q[i, 0, 1] * s1 + Q[i, 0, 2] * s2 + t0) * inv_rhoi + b0
    out[i, 1] = (Q[i, 1, 0] * s0 + Q[i, 1, 1] * s1 + Q[i, 1, 2] * s2 + t1) * inv_rhoi + b1
    out[i, 2] = (Q[i, 2, 0] * s0 + Q[i, 2, 1] * s1 + Q[i, 2, 2] * s2 + t2) * inv_rhoi + b2
    power[i] = 0.5 * nb[i][SB_MASS] * pv


@njit(cache=True)
def momentum_art_start(i, data):
    """momentum_start's, and sum_j f_ij e_ij for Gray's R_i term."""
    return momentum_start(i, data) + (0.0, 0.0, 0.0)


@njit(cache=True)
def momentum_art_pair(i, j, acc, data):
    """momentum_pair's terms and Gray's artificial stress m_j (R_i + R_j) f_ij^n e_ij (its R_i
    part summed as sum_j f_ij e_ij, applied in momentum_art_finish)."""
    nb = data[0]
    R = data[19]
    inv_h = data[5]
    kind = data[7]
    cw = data[12]
    inv_wdp = data[13]
    bits = (data[14], data[15], data[16], data[17], data[18])
    c = (data[4], inv_h, data[6], kind, data[8], data[9], data[10], data[11])
    (xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0, s1, s2, t0, t1, t2, b0, b1, b2, pv,
     f0, f1, f2) = acc
    rj = nb[j]
    (r, e0, e1, e2, ds0, ds1, ds2, dt0, dt1, dt2, db0, db1, db2,
     dpv) = _momentum_pair((xi0, xi1, xi2, vi0, vi1, vi2, rhoi), rj, c)
    f = rj[SB_MASS] * _power(cw * shape_w(r * inv_h, kind) * inv_wdp, bits)
    fe0 = f * e0
    fe1 = f * e1
    fe2 = f * e2
    return (xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0 + ds0, s1 + ds1, s2 + ds2,
            t0 + dt0, t1 + dt1, t2 + dt2,
            b0 + db0 + R[j, 0, 0] * fe0 + R[j, 0, 1] * fe1 + R[j, 0, 2] * fe2,
            b1 + db1 + R[j, 1, 0] * fe0 + R[j, 1, 1] * fe1 + R[j, 1, 2] * fe2,
            b2 + db2 + R[j, 2, 0] * fe0 + R[j, 2, 1] * fe1 + R[j, 2, 2] * fe2,
            pv + dpv, f0 + fe0, f1 + fe1, f2 + fe2)


@njit(cache=True)
def momentum_art_finish(i, acc, data):
    """momentum_finish with R_i sum_j f_ij e_ij added to the force."""
    R = data[19]
    (xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0, s1, s2, t0, t1, t2, b0, b1, b2, pv,
     f0, f1, f2) = acc
    b0 += R[i, 0, 0] * f0 + R[i, 0, 1] * f1 + R[i, 0, 2] * f2
    b1 += R[i, 1, 0] * f0 + R[i, 1, 1] * f1 + R[i, 1, 2] * f2
    b2 += R[i, 2, 0] * f0 + R[i, 2, 1] * f1 + R[i, 2, 2] * f2
    momentum_finish(i, (xi0, xi1, xi2, vi0, vi1, vi2, rhoi, s0, s1, s2, t0, t1, t2, b0, b1,
                        b2, pv), data)
