"""Renormalized (Randles-Libersky / Bonet-Lok) kernel gradient.

M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij; the corrected gradient is C_i grad_i W_ij with
C_i = M_i^{-T}, so that sum_j V_j (f_j - f_i) (x) C_i grad_i W_ij is exact for linear f.
In 2D (plane strain, z = 0) only the x-y block is inverted and C_zz = 1.
If M is nearly singular (det below ``DET_MIN`` of its scale, e.g. an isolated fragment) the
correction falls back to the identity (the uncorrected gradient).
"""
from __future__ import annotations

from numba import njit

DET_MIN = 1.0e-3


@njit(cache=True, inline="always")
def invert_correction(m00, m01, m02, m10, m11, m12, m20, m21, m22, dim, C):
    """C <- M^{-T} for M given by its entries; returns False (and C = I) if M is degenerate."""
    for a in range(3):
        for b in range(3):
            C[a, b] = 1.0 if a == b else 0.0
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
