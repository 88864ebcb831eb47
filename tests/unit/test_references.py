"""Engineering reference loads against the standards' worked numbers and hand calculations."""
import math

import pytest

from iceload.references import (croasdale_breaking, iso19906_crushing, iso19906_range,
                                korzhavin_crushing, ralston_breaking)


def test_iso19906_study_column():
    # ISO 19906 for the study's column, D = 2 m, h = 0.5 m, C_R = 2.8 MPa: 2.96 MN
    assert iso19906_crushing(2.0, 0.5, 2.8e6) == pytest.approx(2.96e6, rel=2e-3)
    r = iso19906_range(2.0, 0.5)
    assert r["C_R=1.8MPa"] < r["C_R=2.4MPa"] < r["C_R=2.8MPa"]
    assert r["C_R=1.8MPa"] == pytest.approx(r["C_R=2.8MPa"] * 1.8 / 2.8, rel=1e-12)


def test_iso19906_thick_wide_by_hand():
    # h = 1.5 m (n = -0.3), w = 10 m, C_R = 2.4 MPa:
    # p_G = 2.4e6 * 1.5^-0.3 * (10/1.5)^-0.16 = 2.4e6 * 0.88547 * 0.73820 = 1.56877 MPa
    # F = p_G * 10 * 1.5 = 23.53 MN
    assert iso19906_crushing(10.0, 1.5, 2.4e6) == pytest.approx(23.53e6, rel=1e-3)


def test_korzhavin_by_hand():
    # k3 = sqrt(1 + 5 * 0.5 / 2) = 1.5; F = 0.9 * 1 * 1.5 * 0.5 * 2 * 2.5e6 = 3.375 MN
    assert korzhavin_crushing(2.0, 0.5, 2.5e6, k1=0.9, k2=1.0) == pytest.approx(3.375e6,
                                                                               rel=1e-12)


def test_croasdale_by_hand():
    # 45 deg, no friction: xi = 1; (rho_w g h^5 / E)^(1/4) = (1025 * 9.81 * 0.5^5 / 5e9)^(1/4)
    # = 0.015833 m; H = 0.68 * 4e6 * 0.015833 * 3 m = 129.2 kN
    f0 = croasdale_breaking(3.0, 0.5, 4.0e6, 5.0e9, 45.0, 0.0, 1025.0)
    assert f0 == pytest.approx(129.2e3, rel=1e-3)
    # at 45 deg, xi = (1 + mu) / (1 - mu): mu = 0.1 gives 11/9
    f1 = croasdale_breaking(3.0, 0.5, 4.0e6, 5.0e9, 45.0, 0.1, 1025.0)
    assert f1 / f0 == pytest.approx(11.0 / 9.0, rel=1e-12)
    # the load grows as h^(5/4) and linearly with width and strength
    f2 = croasdale_breaking(6.0, 1.0, 8.0e6, 5.0e9, 45.0, 0.0, 1025.0)
    assert f2 / f0 == pytest.approx(2 * 2 * 2 ** 1.25, rel=1e-12)


@pytest.mark.parametrize("args", [(3.0, 0.5, 4e6, 5e9, 90.0, 0.0), (3.0, 0.5, 4e6, 5e9, 80.0, 0.5),
                                  (0.0, 0.5, 4e6, 5e9, 45.0, 0.0)])
def test_croasdale_rejects_what_it_cannot_do(args):
    with pytest.raises(ValueError):
        croasdale_breaking(*args)


def test_crushing_rejects_nonpositive():
    with pytest.raises(ValueError):
        iso19906_crushing(0.0, 0.5)
    assert math.isfinite(iso19906_crushing(2.0, 1.2))


# The reference brief's parametric Ralston H_B (MN) for D = 2 m, h = 0.5 m, rho_w = 1025 kg/m3:
# (sigma_f, cone angle, mu) -> value, given to 0.01 MN
RALSTON_BRIEF = {(0.7e6, 45.0, 0.01): 0.29, (0.7e6, 45.0, 0.10): 0.36, (0.7e6, 60.0, 0.01): 0.51,
                 (0.7e6, 60.0, 0.10): 0.64, (4.0e6, 45.0, 0.01): 1.64, (4.0e6, 45.0, 0.10): 2.02,
                 (4.0e6, 60.0, 0.01): 2.85, (4.0e6, 60.0, 0.10): 3.62}


@pytest.mark.parametrize("key", sorted(RALSTON_BRIEF))
def test_ralston_against_the_briefs_table(key):
    sf, angle, mu = key
    assert ralston_breaking(2.0, 0.5, sf, angle, mu) / 1e6 == pytest.approx(
        RALSTON_BRIEF[key], abs=0.005 + 1e-9)


def test_ralston_by_hand_without_friction():
    # mu = 0, 45 deg: H_B = sigma_f h^2 / 3 * [G (x - 1)(x + 2) + (1 + Y x ln x)/(x - 1)];
    # sigma_f = 0.7 MPa, D = 2, h = 0.5: G = 1025 * 9.81 * 4 / (4 * 0.7e6 * 0.5) = 0.0287289,
    # x = 1 + 1/sqrt(3 G + 1.3555) = 1.832845, bracket = 0.091709 + 4.815385 = 4.907094,
    # H_B = 58,333.3 * 4.907094 = 286,247 N
    assert ralston_breaking(2.0, 0.5, 0.7e6, 45.0, 0.0) == pytest.approx(286_247.0, rel=1e-5)


@pytest.mark.parametrize("args", [(2.0, 0.5, 4e6, 90.0, 0.0), (2.0, 0.5, 4e6, 80.0, 0.9),
                                  (0.0, 0.5, 4e6, 45.0, 0.0)])
def test_ralston_rejects_what_it_cannot_do(args):
    with pytest.raises(ValueError):
        ralston_breaking(*args)
