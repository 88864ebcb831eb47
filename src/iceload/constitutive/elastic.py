"""Hypoelastic ice with the Jaumann (co-rotational) stress rate.

sigma_dot = 2 G D' + K tr(D) I + W sigma - sigma W, D = sym(L), W = skew(L), D' = dev(D).
Stress positive in tension; the update is explicit (forward Euler over dt).
"""
from __future__ import annotations

from numba import njit


def lame_constants(E: float, nu: float) -> tuple[float, float]:
    """(G, K) from Young's modulus and Poisson's ratio."""
    return E / (2.0 * (1.0 + nu)), E / (3.0 * (1.0 - 2.0 * nu))


def p_wave_speed(E: float, nu: float, rho: float) -> float:
    """sqrt((lambda + 2G)/rho) in m/s."""
    return (E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho)) ** 0.5


@njit(cache=True, inline="always")
def jaumann_update(s, L, dt, G, K):
    """In place: s <- s + dt * (2G D' + K tr(D) I + W s - s W). Returns tr(D) (1/s).

    s is symmetric, so R = W s - s W is symmetric with R_ab = (W s)_ab + (W s)_ba.
    """
    trd = L[0, 0] + L[1, 1] + L[2, 2]
    w01 = 0.5 * (L[0, 1] - L[1, 0])
    w02 = 0.5 * (L[0, 2] - L[2, 0])
    w12 = 0.5 * (L[1, 2] - L[2, 1])
    s00 = s[0, 0]
    s11 = s[1, 1]
    s22 = s[2, 2]
    s01 = s[0, 1]
    s02 = s[0, 2]
    s12 = s[1, 2]
    ws00 = w01 * s01 + w02 * s02
    ws01 = w01 * s11 + w02 * s12
    ws02 = w01 * s12 + w02 * s22
    ws10 = -w01 * s00 + w12 * s02
    ws11 = -w01 * s01 + w12 * s12
    ws12 = -w01 * s02 + w12 * s22
    ws20 = -w02 * s00 - w12 * s01
    ws21 = -w02 * s01 - w12 * s11
    ws22 = -w02 * s02 - w12 * s12
    lam = K - 2.0 * G / 3.0
    n00 = s00 + dt * (2.0 * G * L[0, 0] + lam * trd + 2.0 * ws00)
    n11 = s11 + dt * (2.0 * G * L[1, 1] + lam * trd + 2.0 * ws11)
    n22 = s22 + dt * (2.0 * G * L[2, 2] + lam * trd + 2.0 * ws22)
    n01 = s01 + dt * (G * (L[0, 1] + L[1, 0]) + ws01 + ws10)
    n02 = s02 + dt * (G * (L[0, 2] + L[2, 0]) + ws02 + ws20)
    n12 = s12 + dt * (G * (L[1, 2] + L[2, 1]) + ws12 + ws21)
    s[0, 0] = n00
    s[1, 1] = n11
    s[2, 2] = n22
    s[0, 1] = n01
    s[1, 0] = n01
    s[0, 2] = n02
    s[2, 0] = n02
    s[1, 2] = n12
    s[2, 1] = n12
    return trd
