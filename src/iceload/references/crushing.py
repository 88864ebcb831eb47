"""Global crushing loads on a vertical structure.

ISO 19906 (A.8.2.4.3): F = p_G w h, p_G = C_R (h/h1)^n (w/h)^m, h1 = 1 m, m = -0.16,
n = -0.5 + h/5 for h < 1 m, -0.3 otherwise. C_R = 1.8 / 2.4 / 2.8 MPa (regional values).
Korzhavin (IEC 61400-3 form): F = k1 k2 k3 h D sigma_c, k3 = sqrt(1 + 5h/D).
Inputs in m and Pa, results in N.
"""
from __future__ import annotations

import math

ISO_CR = (1.8e6, 2.4e6, 2.8e6)


def iso19906_crushing(width: float, thickness: float, c_r: float = 2.8e6) -> float:
    if width <= 0 or thickness <= 0 or c_r <= 0:
        raise ValueError("width, thickness and C_R must be positive")
    n = -0.5 + thickness / 5.0 if thickness < 1.0 else -0.3
    m = -0.16
    p_g = c_r * (thickness / 1.0) ** n * (width / thickness) ** m
    return p_g * width * thickness


def iso19906_range(width: float, thickness: float) -> dict[str, float]:
    """The ISO 19906 load for each regional C_R (keys 'C_R=1.8MPa', ...)."""
    return {f"C_R={c / 1e6:.1f}MPa": iso19906_crushing(width, thickness, c) for c in ISO_CR}


def korzhavin_crushing(width: float, thickness: float, sigma_c: float,
                       k1: float = 1.0, k2: float = 1.0) -> float:
    """k1 shape factor (1 for a circular section in IEC's table is 0.9; pass it), k2 contact."""
    k3 = math.sqrt(1.0 + 5.0 * thickness / width)
    return k1 * k2 * k3 * thickness * width * sigma_c
