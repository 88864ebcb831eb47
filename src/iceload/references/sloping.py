"""Full sloping-structure (cone) ice loads: ISO 19906 A.8.2.4.4 after Croasdale & Cammaert
(1994), and Ralston (1977) in the form of IEC 61400-3 Annex E, with ride-up and rubble.

Symbols (SI units): D waterline diameter of the cone, h ice thickness, sigma_f flexural
strength, E Young's modulus and nu Poisson's ratio of the ice, a cone angle from the
horizontal, mu ice-structure friction, rho_i, rho_w ice and water densities, g gravity.

**ISO 19906 / Croasdale & Cammaert** (K.R. Croasdale and A.B. Cammaert, "An improved method
for the calculation of ice loads on sloping structures", Hydrotechnical Construction 28(3),
1994; the method of ISO 19906:2019 A.8.2.4.4). The horizontal load is

    H = (H_B + H_P + H_R + H_L + H_T) / (1 - H_B / (sigma_f l_c h))

with the crack length l_c = D + (pi^2 / 4) L_c, L_c = (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4)
the ice sheet's characteristic length (l_c = D when the circumferential crack is left out),
xi = (sin a + mu cos a) / (cos a - mu sin a), and the rubble of height h_r, porosity e,
slope angle theta, internal friction angle phi, cohesion c and ice-ice friction mu_i;
gamma = rho_i g (1 - e), t = 1 - tan theta / tan a:

- breaking  H_B = 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4) l_c;
- pile-up (pushing the sheet through the rubble)  H_P = D h_r^2 mu_i gamma t^2 / (2 tan theta);
- ride-up (pushing blocks up the slope through the rubble)  H_R = D P / (cos a - mu sin a),
  P = 1/2 mu_i (mu_i + mu) gamma h_r^2 sin a (cot theta - cot a) t
      + 1/2 (mu_i + mu) gamma h_r^2 cos a cot a t
      + h_r h rho_i g (sin a + mu cos a) / sin a;
- lifting the rubble above the sheet  H_L = D h_r xi t [1/2 h_r gamma (cot theta - cot a
  + tan phi t) + c];
- turning the blocks at the top of the cone  H_T = 1.5 D h^2 rho_i g cos a / (sin a - mu cos a).

**Ralston / IEC 61400-3** (T.D. Ralston, "Ice force design considerations for conical
offshore structures", POAC 1977; IEC 61400-3:2009 Annex E). With g_r = (sin a + a / cos a) /
(2 mu a cos a + pi/2 sin^2 a), the breaking term of references.bending.ralston_breaking
(its foundation parameter G = rho g D^2 / (4 sigma_f h), see ralston_sloping on which
density) and the ride-up of ice of thickness
h_ru onto a cone from D to its top diameter D_T,

    W = rho_i g h_ru (D^2 - D_T^2) / (4 cos a),
    H_R = W [tan a + mu (E_2 - f g_r cos a)] / (1 - g_r mu),  f = mu K_1 cos a + sin a,

K_1, E_2 the complete elliptic integrals of the first and second kind of modulus sin a
(Hastings' polynomial approximations, Abramowitz & Stegun 17.3.34 and 17.3.36); H = H_B + H_R.

Both are checked in the tests against the worked example that OpenFAST's IceFloe module
ships with its results (a 5 m, 60 degree cone in 1 m ice: ISO 2.660 MN, IEC/Ralston
3.745 MN). Where iceload reports them: summary.json ``sloping_references`` for a structure
with a cone or ring, and the study report beside every add-on result.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from .bending import ralston_breaking

GRAVITY = 9.80665


def _check(**values):
    bad = [k for k, v in values.items() if not (v > 0.0 and math.isfinite(v))]
    if bad:
        raise ValueError(f"{', '.join(bad)} must be finite and > 0")


def _xi(a: float, mu: float) -> float:
    denom = math.cos(a) - mu * math.sin(a)
    if denom <= 0.0:
        raise ValueError(f"cone angle {math.degrees(a):g} deg with friction {mu}: the ice "
                         "cannot slide up the face (cos a <= mu sin a)")
    return (math.sin(a) + mu * math.cos(a)) / denom


def characteristic_length(thickness, youngs_modulus, poisson_ratio=0.3, water_density=1025.0,
                          g=GRAVITY) -> float:
    """L_c = (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4) of a floating ice sheet (m)."""
    return (youngs_modulus * thickness ** 3
            / (12.0 * water_density * g * (1.0 - poisson_ratio ** 2))) ** 0.25


@dataclass(frozen=True)
class SlopingLoad:
    """A sloping-structure load and its terms (N); the terms a method has not are 0."""
    method: str
    horizontal: float
    breaking: float
    pile_up: float = 0.0
    ride_up: float = 0.0
    lifting: float = 0.0
    turning: float = 0.0
    crack_length: float = 0.0

    def as_dict(self) -> dict:
        return asdict(self)


def iso19906_sloping(diameter, thickness, flexural_strength, youngs_modulus, cone_angle_deg,
                     friction, rubble_height, *, ice_density=916.0, water_density=1025.0,
                     poisson_ratio=0.3, rubble_porosity=0.3, rubble_angle_deg=40.0,
                     rubble_friction_angle_deg=45.0, ice_ice_friction=0.05,
                     rubble_cohesion=0.0, circumferential_crack=True,
                     g=GRAVITY) -> SlopingLoad:
    """ISO 19906 A.8.2.4.4 (Croasdale & Cammaert 1994) horizontal load on an upward-breaking
    cone, with its five terms (module docstring). ``rubble_height`` 0 leaves the rubble out."""
    _check(diameter=diameter, thickness=thickness, flexural_strength=flexural_strength,
           youngs_modulus=youngs_modulus, ice_density=ice_density,
           water_density=water_density)
    if not 0.0 < cone_angle_deg < 90.0 or friction < 0.0 or rubble_height < 0.0:
        raise ValueError("cone angle must be in (0, 90) deg, friction and rubble height >= 0")
    if rubble_height > 0.0 and not 0.0 < rubble_angle_deg <= cone_angle_deg:
        raise ValueError("the rubble slope angle must be in (0, cone angle]")
    if not 0.0 <= rubble_porosity < 1.0:
        raise ValueError("rubble porosity must be in [0, 1)")
    a = math.radians(cone_angle_deg)
    xi = _xi(a, friction)
    l_c = diameter + (0.25 * math.pi ** 2 * characteristic_length(
        thickness, youngs_modulus, poisson_ratio, water_density, g)
        if circumferential_crack else 0.0)
    h_b = 0.68 * xi * flexural_strength * (water_density * g * thickness ** 5
                                           / youngs_modulus) ** 0.25 * l_c
    d = diameter
    h_p = h_r = h_l = 0.0
    h_t = 1.5 * d * thickness ** 2 * ice_density * g * math.cos(a) \
        / (math.sin(a) - friction * math.cos(a))
    if rubble_height > 0.0:
        hr = rubble_height
        th = math.radians(rubble_angle_deg)
        gamma = ice_density * g * (1.0 - rubble_porosity)
        t = 1.0 - math.tan(th) / math.tan(a)
        cot_th, cot_a = 1.0 / math.tan(th), 1.0 / math.tan(a)
        mu_i = ice_ice_friction
        h_p = d * hr ** 2 * mu_i * gamma * t ** 2 / (2.0 * math.tan(th))
        p = (0.5 * mu_i * (mu_i + friction) * gamma * hr ** 2 * math.sin(a) * (cot_th - cot_a) * t
             + 0.5 * (mu_i + friction) * gamma * hr ** 2 * math.cos(a) * cot_a * t
             + hr * thickness * ice_density * g * (math.sin(a) + friction * math.cos(a))
             / math.sin(a))
        h_r = d * p / (math.cos(a) - friction * math.sin(a))
        h_l = d * hr * xi * t * (0.5 * hr * gamma * (
            cot_th - cot_a + math.tan(math.radians(rubble_friction_angle_deg)) * t)
            + rubble_cohesion)
    denom = 1.0 - h_b / (flexural_strength * l_c * thickness)
    if denom <= 0.0:
        raise ValueError("H_B >= sigma_f l_c h: the breaking term exceeds the crushing of the "
                         "sheet's section; ISO's cone formula does not apply")
    total = (h_b + h_p + h_r + h_l + h_t) / denom
    return SlopingLoad("ISO 19906 A.8.2.4.4 (Croasdale & Cammaert 1994)", total, h_b, h_p,
                       h_r, h_l, h_t, l_c)


def _elliptic_k(k: float) -> float:
    """K(k), first kind, Hastings' approximation in m1 = 1 - k^2 (error < 3e-5)."""
    m1 = 1.0 - k * k
    if m1 <= 0.0:
        return math.inf
    return (1.3862944 + 0.1119723 * m1 + 0.0725296 * m1 ** 2
            + math.log(1.0 / m1) * (0.5 + 0.1213478 * m1 + 0.0288729 * m1 ** 2))


def _elliptic_e(k: float) -> float:
    """E(k), second kind, Hastings' approximation in m1 = 1 - k^2 (error < 4e-5)."""
    m1 = 1.0 - k * k
    if m1 <= 0.0:
        return 1.0
    return (1.0 + 0.4630151 * m1 + 0.1077812 * m1 ** 2
            + math.log(1.0 / m1) * (0.2452727 * m1 + 0.0412496 * m1 ** 2))


def ralston_sloping(diameter, thickness, flexural_strength, cone_angle_deg, friction,
                    ride_up_thickness, top_diameter, *, ice_density=916.0, water_density=1025.0,
                    foundation_density=None, g=GRAVITY) -> SlopingLoad:
    """Ralston (1977) / IEC 61400-3 horizontal load on an upward-breaking cone: breaking plus
    ride-up (module docstring). ``foundation_density``: the density in the breaking term's
    G parameter; None = ``water_density``, the floating sheet's foundation in Ralston's
    analysis. IceFloe's implementation of IEC 61400-3 puts the ice's density there: its worked
    example (3.745 MN) is reproduced with ``foundation_density = ice_density`` (with the
    water's, 3.759 MN: +0.4 %)."""
    _check(diameter=diameter, thickness=thickness, flexural_strength=flexural_strength,
           ice_density=ice_density, water_density=water_density)
    if not 0.0 <= top_diameter < diameter or ride_up_thickness < 0.0:
        raise ValueError("the cone's top diameter must be in [0, D) and the ride-up "
                         "thickness >= 0")
    rho_f = water_density if foundation_density is None else foundation_density
    h_b = ralston_breaking(diameter, thickness, flexural_strength, cone_angle_deg, friction,
                           rho_f, g)
    a = math.radians(cone_angle_deg)
    g_r = (math.sin(a) + a / math.cos(a)) / (2.0 * friction * a * math.cos(a)
                                             + 0.5 * math.pi * math.sin(a) ** 2)
    w = ice_density * g * ride_up_thickness * (diameter ** 2 - top_diameter ** 2) \
        / (4.0 * math.cos(a))
    f = friction * _elliptic_k(math.sin(a)) * math.cos(a) + math.sin(a)
    h_r = w * (math.tan(a) + friction * (_elliptic_e(math.sin(a)) - f * g_r * math.cos(a))) \
        / (1.0 - g_r * friction)
    return SlopingLoad("Ralston 1977 / IEC 61400-3 Annex E", h_b + h_r, h_b, ride_up=h_r)
