"""Renormalized (Randles-Libersky / Bonet-Lok) kernel gradient.

M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij; the corrected gradient is C_i grad_i W_ij with
C_i = M_i^{-T}, so that sum_j V_j (f_j - f_i) (x) C_i grad_i W_ij is exact for linear f.
In 2D (plane strain, z = 0) only the x-y block is inverted and C_zz = 1.
If M is nearly singular (det below ``DET_MIN`` of its scale, e.g. an isolated fragment) the
correction falls back to the identity (the uncorrected gradient).

Ill-conditioned neighbourhoods. M = sum_j V_j |W'_ij| / r_ij (x_j - x_i) (x) (x_j - x_i) is
symmetric and positive semi-definite; its conditioning is measured, as MLS's is
(physics/mls.py), by the scale-free ratio

    r = lambda_min(M) / (tr M / d)      (1 for an isotropic neighbourhood, 0 if degenerate).

Where r < R_WELL = 0.1 the matrix inverted is M + lambda I with
lambda = (tr M / d) (1 - r / R_WELL)^2 (C^1 at R_WELL; at r -> 0 a Tikhonov pseudo-inverse whose
largest entry is at most d / tr M). Why: the det test alone let through a cluster of 12-14
crushed particles nearly in one plane (the ring at 0.125 m: eigenvalues 0.005 / 0.36 / 0.63,
det 0.0012), whose correction had entries up to 156; its stresses reached 100-157 MPa and two
particles were shot out at 205 m/s (docs/faults.md). Solid ice is never touched: on a block
perturbed by +-0.2 spacing every particle, faces, edges and corners included, has r of 0.4 or
more (0.47 in 2D; tests/unit/test_sph_operators.py), the study's sheet two and four
particles thick 0.6 or more, so linear consistency stays exact there; only thin films, lines
and few-particle fragments lose it, to O(lambda / lambda_min).
"""
from __future__ import annotations

from numba import njit

from .mls import R_WELL, ql_lambda, sym_min_eigenvalue

__all__ = ["DET_MIN", "R_WELL", "conditioning_shift", "invert_correction"]

DET_MIN = 1.0e-3


@njit(cache=True, inline="always")
def conditioning_shift(m00, m01, m02, m10, m11, m12, m20, m21, m22, dim):
    """lambda of the module docstring: 0 for a well-conditioned M, up to tr M / d (MLS's
    conditioning ratio and smooth factor, physics/mls.py, with QL = 1)."""
    tr = m00 + m11 if dim == 2 else m00 + m11 + m22
    if tr <= 0.0:
        return 0.0
    lam_min = sym_min_eigenvalue(m00, 0.5 * (m01 + m10), 0.5 * (m02 + m20), m11,
                                 0.5 * (m12 + m21), m22, dim)
    return ql_lambda(1.0, lam_min / (tr / dim), tr, dim)


@njit(cache=True, inline="always")
def invert_correction(m00, m01, m02, m10, m11, m12, m20, m21, m22, dim, C):
    """C <- M^{-T} for M given by its entries (M + lambda I where M is ill-conditioned, module
    docstring); returns False (and C = I) if M is degenerate."""
    for a in range(3):
        for b in range(3):
            C[a, b] = 1.0 if a == b else 0.0
    lam = conditioning_shift(m00, m01, m02, m10, m11, m12, m20, m21, m22, dim)
    m00 += lam
    m11 += lam
    if dim != 2:
        m22 += lam
    if dim == 2:
        det = m00 * m11 - m01 * m10
        if abs(det) < DET_MIN:
            return False
        inv = 1.0 / det
        # inverse [[m11, -m01], [-m10, m00]] / det, then transpose
        C[0, 0] = m11 * inv
        C[1, 1] = m00 * inv
        C[0, 1] = -m10 * inv
        C[1, 0] = -m01 * inv
        return True
    c00 = m11 * m22 - m12 * m21
    c01 = m12 * m20 - m10 * m22
    c02 = m10 * m21 - m11 * m20
    det = m00 * c00 + m01 * c01 + m02 * c02
    if abs(det) < DET_MIN:
        return False
    inv = 1.0 / det
    # inverse = adj / det with adj[b, a] = cofactor[a, b]; C = inverse^T = cofactor / det
    C[0, 0] = c00 * inv
    C[0, 1] = c01 * inv
    C[0, 2] = c02 * inv
    C[1, 0] = (m02 * m21 - m01 * m22) * inv
    C[1, 1] = (m00 * m22 - m02 * m20) * inv
    C[1, 2] = (m01 * m20 - m00 * m21) * inv
    C[2, 0] = (m01 * m12 - m02 * m11) * inv
    C[2, 1] = (m02 * m10 - m00 * m12) * inv
    C[2, 2] = (m00 * m11 - m01 * m10) * inv
    return True
