"""Monaghan (1992) artificial viscosity for a pair.

Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij if v_ij . x_ij < 0 else 0,
mu_ij = h v_ij . x_ij / (r^2 + 0.01 h^2), c_ij, rho_ij pair means. Units m^2/s^2 / (kg/m^3).
"""
from __future__ import annotations

from numba import njit

ETA2 = 0.01


@njit(cache=True, inline="always")
def monaghan_pi(vdotx, r2, h, c_mean, rho_mean, alpha, beta):
    if vdotx >= 0.0:
        return 0.0
    # mu (beta mu - alpha c) / rho with mu = h v.x / den, written with one division
    hv = h * vdotx
    den = r2 + ETA2 * h * h
    return hv * (beta * hv - alpha * c_mean * den) / (den * den * rho_mean)
