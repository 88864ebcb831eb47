"""Ice failing in bending on a sloping face (a cone, the ring add-on's faces).

Croasdale (1980), 2D: a semi-infinite ice plate on an elastic (water) foundation pushed onto a
slope breaks when the moment at the contact reaches the flexural strength. The horizontal
breaking force per unit width is

    H_B / w = 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4),
    xi = (sin a + mu cos a) / (cos a - mu sin a),

(a the slope angle from the horizontal, mu the ice-structure friction). Multiplied by the
width w of the face at the waterline it is the first-break load, the dominant term for thin
ice on a narrow cone; the ride-up of broken pieces and the 3D circumferential cracking of the
full ISO 19906 (A.8.2.4.4) model are left out (state so where it is reported).

Ralston (1977), plastic limit analysis of the ice sheet around an upward-breaking cone, in
the form of IEC 61400-3 Annex E (a the cone angle from the horizontal, D the waterline
diameter):

    g_r = (sin a + a / cos a) / (2 mu a cos a + 0.5 pi sin^2 a)
    G = rho_w g D^2 / (4 sigma_f h),  Y = 2.711 (Tresca),  x = 1 + 1 / sqrt(3 G + Y / 2)
    H_B = (sigma_f h^2 / 3) tan a / (1 - g_r mu) [G (x - 1)(x + 2) + (1 + Y x ln x) / (x - 1)]

H_B is the breaking term; the ride-up of the broken ice (Ralston's H_R) is left out, as for
Croasdale above. Inputs in SI units, result in N.
"""
from __future__ import annotations

import math

G = 9.81


def croasdale_breaking(width: float, thickness: float, flexural_strength: float,
                       youngs_modulus: float, slope_deg: float, friction: float = 0.0,
                       water_density: float = 1025.0) -> float:
    """Horizontal force (N) that breaks level ice in bending on a slope of ``slope_deg``."""
    if min(width, thickness, flexural_strength, youngs_modulus, water_density) <= 0.0:
        raise ValueError("width, thickness, strength, modulus and water density must be > 0")
    if not 0.0 < slope_deg < 90.0 or friction < 0.0:
        raise ValueError("slope must be in (0, 90) deg and friction >= 0")
    a = math.radians(slope_deg)
    denom = math.cos(a) - friction * math.sin(a)
    if denom <= 0.0:
        raise ValueError(f"slope {slope_deg} deg with friction {friction}: the ice cannot "
                         "slide up the face (cos a <= mu sin a); the formula does not apply")
    xi = (math.sin(a) + friction * math.cos(a)) / denom
    per_width = 0.68 * xi * flexural_strength * (water_density * G * thickness ** 5
                                                 / youngs_modulus) ** 0.25
    return per_width * width


def ralston_breaking(diameter: float, thickness: float, flexural_strength: float,
                     slope_deg: float, friction: float = 0.0,
                     water_density: float = 1025.0, g: float = G) -> float:
    """Horizontal breaking force H_B (N) of level ice on an upward-breaking cone of waterline
    diameter ``diameter`` and angle ``slope_deg`` from the horizontal (Ralston 1977)."""
    if min(diameter, thickness, flexural_strength, water_density) <= 0.0:
        raise ValueError("diameter, thickness, strength and water density must be > 0")
    if not 0.0 < slope_deg < 90.0 or friction < 0.0:
        raise ValueError("slope must be in (0, 90) deg and friction >= 0")
    a = math.radians(slope_deg)
    g_r = (math.sin(a) + a / math.cos(a)) / (2.0 * friction * a * math.cos(a)
                                             + 0.5 * math.pi * math.sin(a) ** 2)
    if g_r * friction >= 1.0:
        raise ValueError(f"slope {slope_deg} deg with friction {friction}: g_r mu >= 1, the "
                         "ice cannot ride up the cone; the formula does not apply")
    gg = water_density * g * diameter ** 2 / (4.0 * flexural_strength * thickness)
    y = 2.711
    x = 1.0 + 1.0 / math.sqrt(3.0 * gg + 0.5 * y)
    bracket = gg * (x - 1.0) * (x + 2.0) + (1.0 + y * x * math.log(x)) / (x - 1.0)
    return flexural_strength * thickness ** 2 / 3.0 * math.tan(a) / (1.0 - g_r * friction) \
        * bracket
