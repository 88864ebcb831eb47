"""Gray, Monaghan & Swift (2001) artificial stress against the tensile instability.

R_a = rotate_back(diag(-eps s_k / rho_a^2 if s_k > 0 else 0)) in principal axes of sigma_a;
pair term (R_a + R_b) f_ab^n with f_ab = W(r_ab)/W(dp).
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def artificial_stress_tensor(s, rho, eps, out):
    """out <- R (3x3) for a particle with stress s and density rho. R = 0 without a tensile
    principal stress; Gershgorin's bound max_a (s_aa + sum_b!=a |s_ab|) >= lambda_max
    detects most such particles (all of a compressed or unstressed body) without the
    eigen-decomposition."""
    bound = max(s[0, 0] + abs(s[0, 1]) + abs(s[0, 2]), s[1, 1] + abs(s[1, 0]) + abs(s[1, 2]),
                s[2, 2] + abs(s[2, 0]) + abs(s[2, 1]))
    if bound <= 0.0:
        for a in range(3):
            for b in range(3):
                out[a, b] = 0.0
        return
    w, v = np.linalg.eigh(s)
    for a in range(3):
        for b in range(3):
            acc = 0.0
            for k in range(3):
                if w[k] > 0.0:
                    acc += v[a, k] * (-eps * w[k] / (rho * rho)) * v[b, k]
            out[a, b] = acc
