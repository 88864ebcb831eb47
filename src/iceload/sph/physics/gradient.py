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
def invert_correction(M, dim, C):
    """C <- M^{-T}; returns False (and C = I) if M is degenerate."""
    for a in range(3):
        for b in range(3):
            C[a, b] = 1.0 if a == b else 0.0
    if dim == 2:
        det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        if abs(det) < DET_MIN:
            return False
        inv = 1.0 / det
        # inverse [[m11, -m01], [-m10, m00]] / det, then transpose
        C[0, 0] = M[1, 1] * inv
        C[1, 1] = M[0, 0] * inv
        C[0, 1] = -M[1, 0] * inv
        C[1, 0] = -M[0, 1] * inv
        return True
    c00 = M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]
    c01 = M[1, 2] * M[2, 0] - M[1, 0] * M[2, 2]
    c02 = M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]
    det = M[0, 0] * c00 + M[0, 1] * c01 + M[0, 2] * c02
    if abs(det) < DET_MIN:
        return False
    inv = 1.0 / det
    # inverse = adj / det with adj[b, a] = cofactor[a, b]; C = inverse^T = cofactor / det
    C[0, 0] = c00 * inv
    C[0, 1] = c01 * inv
    C[0, 2] = c02 * inv
    C[1, 0] = (M[0, 2] * M[2, 1] - M[0, 1] * M[2, 2]) * inv
    C[1, 1] = (M[0, 0] * M[2, 2] - M[0, 2] * M[2, 0]) * inv
    C[1, 2] = (M[0, 1] * M[2, 0] - M[0, 0] * M[2, 1]) * inv
    C[2, 0] = (M[0, 1] * M[1, 2] - M[0, 2] * M[1, 1]) * inv
    C[2, 1] = (M[0, 2] * M[1, 0] - M[0, 0] * M[1, 2]) * inv
    C[2, 2] = (M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]) * inv
    return True
