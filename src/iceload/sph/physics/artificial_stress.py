"""Gray, Monaghan & Swift (2001) artificial stress against the tensile instability.

R_a = rotate_back(diag(-eps s_k / rho_a^2 if s_k > 0 else 0)) in principal axes of sigma_a;
pair term (R_a + R_b) f_ab^n with f_ab = W(r_ab)/W(dp).
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def artificial_stress_tensor(s, rho, eps, out):
    """out <- R (3x3) for a particle with stress s and density rho."""
    w, v = np.linalg.eigh(s)
    for a in range(3):
        for b in range(3):
            acc = 0.0
            for k in range(3):
                if w[k] > 0.0:
                    acc += v[a, k] * (-eps * w[k] / (rho * rho)) * v[b, k]
            out[a, b] = acc
