"""Linear moving-least-squares (MLS) shape functions of the MLS-based SPH (LS-DYNA FORM 12;
Dilts 1999, 2000; Yreux 2018): moment matrix, its quasi-linear regularisation, the direct
("synchronised") shape-function gradient and the zero-energy-mode stabilisation coefficient.

Notation (particle i is the evaluation point, j its neighbours *and i itself*):

    y_j  = x_j - x_i,       p(y) = [1, y_1, y_2, y_3]^T,       w_ij = V_j W(|y_j|, h),
    M_i  = sum_j w_ij p(y_j) p(y_j)^T = [[m0, m1^T], [m1, M2]]     (4 x 4, symmetric),
    m0   = sum_j w_ij,  m1 = sum_j w_ij y_j,  M2 = sum_j w_ij y_j y_j^T,

the self term j = i (y = 0, p = e0) contributing w_ii = V_i W(0) to m0 only.

Block form. With ybar = m1 / m0 (weighted centroid of the neighbourhood, relative to x_i) the
Schur complement of m0 is the weighted covariance

    S = M2 - m1 m1^T / m0 = sum_j w_ij (y_j - ybar)(y_j - ybar)^T,

and M^{-1} = [[1/m0 + ybar^T S^{-1} ybar, -(S^{-1} ybar)^T], [-S^{-1} ybar, S^{-1}]].
The direct gradient of the shape functions is rows 1..3 of M^{-1} p(y_j) w_ij:

    grad psi_j(x_i) = S^{-1} (y_j - ybar) w_ij.

Exact linear consistency: sum_j grad psi_j = S^{-1} sum_j w_ij (y_j - ybar) = 0 and
sum_j grad psi_j (x) y_j = S^{-1} S = I, so sum_j (v_j - v_i) (x) grad psi_j = A for v = a + A x.
The first identity holds for *any* positive definite replacement of S (so linear momentum is
always exact); the second needs the unregularised S.

Plane strain (dim = 2, all z = 0): the 3 x 3 x-y version of M is used, i.e. S is the 2 x 2 x-y
block and the z row and column of M^{-1} are set to zero (grad psi has no z component). This is
the exact restriction of the 3D formulas to the plane; no artificial z regularisation is needed.

QL regularisation (our choice, documented). LS-DYNA's QL ("quasi-linear", Yreux & Chen 2017)
keeps M invertible for degenerate particle sets. The literal form
M_reg = M + QL (tr M2 / dim) diag(0, 1, 1, 1), i.e. S_reg = S + lambda I, would spoil the linear
consistency of *every* particle by O(QL) (sum grad psi (x) y = S (S + lambda I)^{-1} != I), and
with it the patch test and the exact angular momentum. We therefore apply it only where the
neighbourhood is ill-conditioned, measured by the scale-free ratio

    r = lambda_min(S) / (tr S / dim)       (1 for an isotropic neighbourhood, 0 if degenerate),

    lambda = QL * (tr M2 / dim) * (1 - r / R_WELL)^2   if r < R_WELL,   else 0.

R_WELL = 0.1: on a lattice perturbed by +-0.2 spacing the smallest r of any particle - interior,
face, edge or corner, cubic or quartic, 2D or 3D - is about 0.46, so every solid-body
neighbourhood is exact (patch test to round-off); only thin features (a single layer or line of
particles, a few-particle fragment: r -> 0) are regularised. The factor is C^1 at R_WELL (no jump
in the gradient when a neighbourhood crosses the threshold) and tends to the literal LS-DYNA-like
form QL (tr M2 / dim) as r -> 0, where it acts as a Tikhonov pseudo-inverse: the gradient in the
unresolved directions tends to zero, the resolved directions keep a linear fit to O(QL).
In the regularised band linear momentum and the energy identity stay exact; linear consistency
and angular momentum hold only to O(lambda / lambda_min(S)) at those particles.

Fallback: if the (regularised) S is still singular, r_reg = (lambda_min + lambda)/(tr S/dim +
lambda) < R_SINGULAR (an isolated particle: S = 0; or QL = 0 with a degenerate set), the basis
drops to the constant one: M^{-1} = diag(1/m0, 0, 0, 0), psi_j = w_ij / m0 (Shepard), grad psi = 0.
That particle then has L = 0 and exerts no stress force (momenta and energy identity exact).

Status codes returned by ``mls_inverse``: EXACT, REGULARISED, CONSTANT.
"""
from __future__ import annotations

import math

from numba import njit

EXACT = 0
REGULARISED = 1
CONSTANT = 2

R_WELL = 0.1          # r below which the QL regularisation switches on
R_SINGULAR = 1.0e-6   # r of the regularised S below which the basis drops to the constant one
STAB_ETA2 = 0.01      # r^2 + STAB_ETA2 h^2 in the stabilisation coefficient


@njit(cache=True, inline="always")
def sym_min_eigenvalue(a00, a01, a02, a11, a12, a22, dim):
    """Smallest eigenvalue of the symmetric 2 x 2 (dim = 2: a00, a01, a11) or 3 x 3 matrix.

    2D: (a00 + a11)/2 - sqrt(((a00 - a11)/2)^2 + a01^2).
    3D: closed form (Smith 1961): q = tr/3, p = sqrt(|A - qI|_F^2 / 6),
    lambda_min = q + 2 p cos(acos(det((A - qI)/p)/2)/3 + 2 pi/3).
    """
    if dim == 2:
        m = 0.5 * (a00 + a11)
        d = 0.5 * (a00 - a11)
        return m - math.sqrt(d * d + a01 * a01)
    q = (a00 + a11 + a22) / 3.0
    b00 = a00 - q
    b11 = a11 - q
    b22 = a22 - q
    p2 = b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (a01 * a01 + a02 * a02 + a12 * a12)
    if p2 <= 1.0e-30 * q * q:
        return q
    p = math.sqrt(p2 / 6.0)
    det = (b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02)
           + a02 * (a01 * a12 - b11 * a02))
    rr = det / (2.0 * p * p * p)
    rr = min(1.0, max(-1.0, rr))
    phi = math.acos(rr) / 3.0
    return q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)


@njit(cache=True, inline="always")
def ql_lambda(ql, r, tr_m2, dim):
    """QL regularisation lambda = QL (tr M2/dim) (1 - r/R_WELL)^2 for r < R_WELL, else 0."""
    if ql <= 0.0 or r >= R_WELL:
        return 0.0
    t = 1.0 - max(r, 0.0) / R_WELL
    return ql * tr_m2 / dim * t * t


@njit(cache=True, inline="always")
def mls_inverse(m0, m1, m2, dim, ql, Minv):
    """Minv (4 x 4, written in place) <- M_reg^{-1} of the linear MLS moment matrix.

    Inputs: m0 = sum w, m1 = sum w y = (m1x, m1y, m1z), M2 = sum w y y^T given by its upper
    entries m2 = (q00, q01, q02, q11, q12, q22) (see the module docstring for the block
    inverse, the QL rule and the fallback). Returns the status
    (EXACT, REGULARISED, CONSTANT). In 2D only the x-y block is used; row/column 3 are zero.
    """
    m1x, m1y, m1z = m1
    q00, q01, q02, q11, q12, q22 = m2
    for a in range(4):
        for b in range(4):
            Minv[a, b] = 0.0
    if not m0 > 0.0:
        return CONSTANT
    inv_m0 = 1.0 / m0
    Minv[0, 0] = inv_m0
    yx = m1x * inv_m0
    yy = m1y * inv_m0
    yz = m1z * inv_m0 if dim == 3 else 0.0
    s00 = q00 - m1x * yx
    s01 = q01 - m1x * yy
    s11 = q11 - m1y * yy
    if dim == 3:
        s02 = q02 - m1x * yz
        s12 = q12 - m1y * yz
        s22 = q22 - m1z * yz
        tr_s = s00 + s11 + s22
        tr_m2 = q00 + q11 + q22
    else:
        s02 = 0.0
        s12 = 0.0
        s22 = 0.0
        tr_s = s00 + s11
        tr_m2 = q00 + q11
    if not tr_s > 0.0:
        return CONSTANT
    sbar = tr_s / dim
    lmin = sym_min_eigenvalue(s00, s01, s02, s11, s12, s22, dim)
    r = lmin / sbar
    lam = ql_lambda(ql, r, tr_m2, dim)
    if (lmin + lam) / (sbar + lam) < R_SINGULAR:
        return CONSTANT
    status = EXACT
    if lam > 0.0:
        status = REGULARISED
        s00 += lam
        s11 += lam
        if dim == 3:
            s22 += lam
    if dim == 2:
        det = s00 * s11 - s01 * s01
        inv = 1.0 / det
        i00 = s11 * inv
        i11 = s00 * inv
        i01 = -s01 * inv
        i02 = 0.0
        i12 = 0.0
        i22 = 0.0
    else:
        c00 = s11 * s22 - s12 * s12
        c01 = s12 * s02 - s01 * s22
        c02 = s01 * s12 - s11 * s02
        det = s00 * c00 + s01 * c01 + s02 * c02
        inv = 1.0 / det
        i00 = c00 * inv
        i01 = c01 * inv
        i02 = c02 * inv
        i11 = (s00 * s22 - s02 * s02) * inv
        i12 = (s01 * s02 - s00 * s12) * inv
        i22 = (s00 * s11 - s01 * s01) * inv
    # g = S^{-1} ybar
    g0 = i00 * yx + i01 * yy + i02 * yz
    g1 = i01 * yx + i11 * yy + i12 * yz
    g2 = i02 * yx + i12 * yy + i22 * yz
    Minv[0, 0] = inv_m0 + yx * g0 + yy * g1 + yz * g2
    Minv[0, 1] = -g0
    Minv[0, 2] = -g1
    Minv[0, 3] = -g2
    Minv[1, 0] = -g0
    Minv[2, 0] = -g1
    Minv[3, 0] = -g2
    Minv[1, 1] = i00
    Minv[1, 2] = i01
    Minv[1, 3] = i02
    Minv[2, 1] = i01
    Minv[2, 2] = i11
    Minv[2, 3] = i12
    Minv[3, 1] = i02
    Minv[3, 2] = i12
    Minv[3, 3] = i22
    return status


@njit(cache=True, inline="always")
def shape_gradient(Minv, y0, y1, y2, w):
    """grad psi_j(x_k) = rows 1..3 of M_k^{-1} p(y) w, y = x_j - x_k, w = V_j W(|y|)
    (= w S_k^{-1} (y - ybar_k)). Returns the three components."""
    g0 = w * (Minv[1, 0] + Minv[1, 1] * y0 + Minv[1, 2] * y1 + Minv[1, 3] * y2)
    g1 = w * (Minv[2, 0] + Minv[2, 1] * y0 + Minv[2, 2] * y1 + Minv[2, 3] * y2)
    g2 = w * (Minv[3, 0] + Minv[3, 1] * y0 + Minv[3, 2] * y1 + Minv[3, 3] * y2)
    return g0, g1, g2


@njit(cache=True, inline="always")
def stabilization_eta(coef, vol_i, vol_j, w_ij, r2, h):
    """Pair coefficient of the zero-energy-mode stabilisation (N s / m):

    eta_ij = coef * V_i V_j W_ij / (r_ij^2 + STAB_ETA2 h^2),  coef = c_stab E tau
    (E Young's modulus, tau = l / c_p a wave-transit time over the kernel length l)."""
    return coef * vol_i * vol_j * w_ij / (r2 + STAB_ETA2 * h * h)


@njit(cache=True, inline="always")
def velocity_deviation(u0, u1, u2, d0, d1, d2, li, lj, o):
    """delta_ij = u - 0.5 (L_i + L_j) d: the pair's relative velocity u = v_j - v_i that the
    mean linear field of its two ends does not explain, d = x_j - x_i (the stabilisation's
    measure of a zero-energy mode; zero for every linear velocity field). li, lj: 1-D rows
    that hold L_i and L_j row-major at o .. o + 8 (a particle's neighbour record, or a row
    of L reshaped to (N, 9))."""
    e0 = u0 - 0.5 * ((li[o] + lj[o]) * d0 + (li[o + 1] + lj[o + 1]) * d1
                     + (li[o + 2] + lj[o + 2]) * d2)
    e1 = u1 - 0.5 * ((li[o + 3] + lj[o + 3]) * d0 + (li[o + 4] + lj[o + 4]) * d1
                     + (li[o + 5] + lj[o + 5]) * d2)
    e2 = u2 - 0.5 * ((li[o + 6] + lj[o + 6]) * d0 + (li[o + 7] + lj[o + 7]) * d1
                     + (li[o + 8] + lj[o + 8]) * d2)
    return e0, e1, e2


def youngs_modulus(K: float, G: float) -> float:
    """E = 9 K G / (3 K + G)."""
    return 9.0 * K * G / (3.0 * K + G)
