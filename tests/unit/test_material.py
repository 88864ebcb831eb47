"""Ice material: hypoelastic Jaumann update, J2 radial return, failure and failed modes.

Expectations are hand-derived (Hooke's law, bilinear hardening in uniaxial stress and pure
shear, rotation matrices, closed-form eigenvalues via numpy.linalg.eigvalsh).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

import iceload
from iceload.constitutive import (KEEP, PRESSURE_ONLY, REMOVE, ZERO_STRESS, jaumann_update,
                                  lame_constants, max_principal, plastic_modulus,
                                  radial_return, von_mises)
from iceload.constitutive.failure import failed_mode_code
from iceload.constitutive.ice import update_ice_stress
from iceload.constitutive.materials import (MAT_C, MAT_DENSITY, MAT_EP, MAT_FAIL_P1, MAT_FAIL_VM, MAT_G,
                                     MAT_K, MAT_YIELD, IceMaterial)

E = 5.0e9
NU = 0.33
SY = 2.5e6
ET = 5.0e8
EP = E * ET / (E - ET)
G_HAND = E / (2.0 * (1.0 + NU))
K_HAND = E / (3.0 * (1.0 - 2.0 * NU))
BIG = 1.0e30


@pytest.fixture(scope="module")
def paper_material() -> IceMaterial:
    case = iceload.load_case("paper-smooth")
    return IceMaterial.from_config(case.ice.material, case.ice.failure)


@pytest.fixture(scope="module")
def no_failure(paper_material) -> IceMaterial:
    return dataclasses.replace(paper_material, max_principal_stress=BIG, max_von_mises=BIG)


def dev(a):
    return a - np.trace(a) / 3.0 * np.eye(3)


def rand_sym(rng, scale=1.0):
    a = rng.normal(size=(3, 3))
    return scale * 0.5 * (a + a.T)


def rand_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


# --------------------------------------------------------------------------- elementary
def test_mode_codes():
    assert (KEEP, ZERO_STRESS, REMOVE, PRESSURE_ONLY) == (0, 1, 2, 3)
    assert failed_mode_code("keep") == KEEP
    assert failed_mode_code("zero_stress") == ZERO_STRESS
    assert failed_mode_code("remove") == REMOVE
    assert failed_mode_code("pressure_only") == PRESSURE_ONLY


def test_lame_constants():
    G, K = lame_constants(E, NU)
    assert G == pytest.approx(G_HAND, rel=1e-14)
    assert K == pytest.approx(K_HAND, rel=1e-14)
    # the inverse relations recover E and nu
    assert 9.0 * K * G / (3.0 * K + G) == pytest.approx(E, rel=1e-13)
    assert (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G)) == pytest.approx(NU, rel=1e-13)


def test_plastic_modulus():
    assert plastic_modulus(E, ET) == pytest.approx(5.0e9 * 5.0e8 / 4.5e9, rel=1e-14)
    # springs in series: 1/Et = 1/E + 1/Ep
    assert 1.0 / plastic_modulus(E, ET) + 1.0 / E == pytest.approx(1.0 / ET, rel=1e-13)
    assert plastic_modulus(E, 0.0) == 0.0


def test_von_mises_known_states():
    sigma = 3.7e6
    assert von_mises(np.diag([sigma, 0.0, 0.0])) == pytest.approx(sigma, rel=1e-14)
    assert von_mises(np.diag([0.0, -sigma, 0.0])) == pytest.approx(sigma, rel=1e-14)
    tau = 1.3e6
    shear = np.zeros((3, 3))
    shear[0, 2] = shear[2, 0] = tau
    assert von_mises(shear) == pytest.approx(math.sqrt(3.0) * tau, rel=1e-14)
    assert von_mises(-2.0e6 * np.eye(3)) == pytest.approx(0.0, abs=1e-9)
    rng = np.random.default_rng(0)
    for _ in range(200):
        s = rand_sym(rng, 1e6)
        ref = math.sqrt(0.5 * ((s[0, 0] - s[1, 1]) ** 2 + (s[1, 1] - s[2, 2]) ** 2
                               + (s[2, 2] - s[0, 0]) ** 2)
                        + 3.0 * (s[0, 1] ** 2 + s[0, 2] ** 2 + s[1, 2] ** 2))
        assert von_mises(s) == pytest.approx(ref, rel=1e-12)
        # invariant under rotation and under adding a pressure
        R = rand_rotation(rng)
        assert von_mises(R @ s @ R.T + 5e6 * np.eye(3)) == pytest.approx(ref, rel=1e-9)


def test_max_principal_random_tensors():
    rng = np.random.default_rng(1)
    for k in range(3000):
        s = rand_sym(rng, 10.0 ** rng.uniform(-3, 8))
        ref = np.linalg.eigvalsh(s)
        scale = np.abs(ref).max()
        assert abs(max_principal(s) - ref[-1]) <= 1e-10 * scale


def test_max_principal_diagonal_and_repeated():
    rng = np.random.default_rng(2)
    # diagonal (the shortcut branch), any order
    for _ in range(300):
        d = rng.normal(size=3) * 1e6
        assert max_principal(np.diag(d)) == d.max()
    assert max_principal(np.zeros((3, 3))) == 0.0
    assert max_principal(4.2 * np.eye(3)) == pytest.approx(4.2, rel=1e-15)
    # repeated eigenvalues, rotated so the tensor is full; the trigonometric closed form
    # loses about half the digits when the two largest coincide (acos near -1)
    for k in range(3000):
        lam = np.sort(rng.normal(size=3))
        pattern = k % 4
        if pattern == 0:
            lam[2] = lam[1]          # largest repeated
        elif pattern == 1:
            lam[1] = lam[0]          # smallest repeated
        elif pattern == 2:
            lam[:] = lam[0]          # isotropic
        else:
            lam[1] = lam[0] + 1e-9   # nearly repeated
        R = rand_rotation(rng)
        s = R @ np.diag(lam) @ R.T
        s = 0.5 * (s + s.T)
        ref = np.linalg.eigvalsh(s)
        scale = max(np.abs(ref).max(), 1e-300)
        assert abs(max_principal(s) - ref[-1]) <= 1e-7 * scale, (lam, s)
    # nearly diagonal (off-diagonal terms at round-off level of the diagonal)
    s = np.diag([1e6, 2e6, 3e6]) + 1e-12 * np.ones((3, 3))
    assert max_principal(s) == pytest.approx(np.linalg.eigvalsh(s)[-1], rel=1e-14)
    # pure shear: eigenvalues +-tau, 0
    s = np.zeros((3, 3))
    s[0, 1] = s[1, 0] = 2.0e6
    assert max_principal(s) == pytest.approx(2.0e6, rel=1e-14)


def test_radial_return_hand_calculation():
    G = G_HAND
    rng = np.random.default_rng(3)
    for _ in range(100):
        eps_p = rng.uniform(0.0, 0.01)
        sy = SY + EP * eps_p
        s = rand_sym(rng, 1.0)
        p = np.trace(s) / 3.0
        d = dev(s)
        d *= rng.uniform(1.01, 3.0) * sy / math.sqrt(1.5 * np.sum(d * d))  # beyond yield
        s = d + p * np.eye(3) * 1e6
        vm_trial = math.sqrt(1.5 * np.sum(d * d))
        expected_deps = (vm_trial - sy) / (3.0 * G + EP)
        expected = np.trace(s) / 3.0 * np.eye(3) + d * (1.0 - 3.0 * G * expected_deps / vm_trial)
        trial = s.copy()
        deps = radial_return(s, eps_p, SY, EP, G)
        assert deps == pytest.approx(expected_deps, rel=1e-12)
        np.testing.assert_allclose(s, expected, rtol=0, atol=1e-9 * np.abs(trial).max())
        # on the hardened yield surface, same pressure, same deviatoric direction
        assert von_mises(s) == pytest.approx(SY + EP * (eps_p + deps), rel=1e-12)
        assert np.trace(s) == pytest.approx(np.trace(trial), rel=1e-12, abs=1e-6)
        cosang = np.sum(dev(s) * dev(trial)) / (np.linalg.norm(dev(s)) * np.linalg.norm(dev(trial)))
        assert cosang == pytest.approx(1.0, abs=1e-12)
    # inside the yield surface nothing changes
    s = np.diag([2.0e6, 0.0, 0.0])
    before = s.copy()
    assert radial_return(s, 0.0, SY, EP, G) == 0.0
    np.testing.assert_array_equal(s, before)


# --------------------------------------------------------------------------- Jaumann
def test_jaumann_elastic_increment_symmetric_L():
    rng = np.random.default_rng(4)
    G, K = G_HAND, K_HAND
    for _ in range(50):
        D = rand_sym(rng, 0.3)
        s0 = rand_sym(rng, 1e6)
        s = s0.copy()
        dt = rng.uniform(1e-6, 1e-3)
        trd = jaumann_update(s, D.copy(), dt, G, K)
        expected = s0 + dt * (2.0 * G * dev(D) + K * np.trace(D) * np.eye(3))
        assert trd == pytest.approx(np.trace(D), rel=1e-14, abs=1e-16)
        np.testing.assert_allclose(s, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
        np.testing.assert_array_equal(s, s.T)


def test_jaumann_general_L_matches_formula():
    """sigma <- sigma + dt (2G D' + K tr D I + W sigma - sigma W) for a non-symmetric L."""
    rng = np.random.default_rng(5)
    G, K = G_HAND, K_HAND
    for _ in range(50):
        L = rng.normal(size=(3, 3)) * 0.2
        D = 0.5 * (L + L.T)
        W = 0.5 * (L - L.T)
        s0 = rand_sym(rng, 1e6)
        s = s0.copy()
        dt = 1e-4
        trd = jaumann_update(s, L, dt, G, K)
        expected = s0 + dt * (2 * G * dev(D) + K * np.trace(D) * np.eye(3) + W @ s0 - s0 @ W)
        assert trd == pytest.approx(np.trace(L), rel=1e-13, abs=1e-16)
        np.testing.assert_allclose(s, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


def test_jaumann_rigid_rotation_preserves_invariants():
    rng = np.random.default_rng(6)
    omega = np.array([0.7, -1.1, 0.4])
    Wm = np.array([[0.0, -omega[2], omega[1]], [omega[2], 0.0, -omega[0]],
                   [-omega[1], omega[0], 0.0]])
    s0 = rand_sym(rng, 2e6) - 1e6 * np.eye(3)
    p0 = -np.trace(s0) / 3.0
    vm0 = von_mises(s0)
    s = s0.copy()
    n, dt = 2000, 2.5e-4
    wnorm = np.linalg.norm(omega)
    for k in range(n):
        jaumann_update(s, Wm, dt, G_HAND, K_HAND)
        # the trace of W s - s W vanishes identically: the pressure is exact
        assert -np.trace(s) / 3.0 == pytest.approx(p0, rel=1e-12)
    # forward Euler on a rotation: |s_n|^2 = |s_0|^2 prod (1 + O(dt^2 |[W, s]|^2 / |s|^2)),
    # |[W, s]| <= 2 |W|_2 |s|, so vm grows by at most a factor (1 + 4 w^2 dt^2)^(n/2)
    growth_bound = (1.0 + 4.0 * wnorm ** 2 * dt ** 2) ** (n / 2) - 1.0
    assert 0.0 <= von_mises(s) / vm0 - 1.0 <= growth_bound + 1e-12
    assert growth_bound < 1e-3
    # and s follows R s0 R^T, R = exp(W t) (global error O(dt))
    R = expm(Wm * n * dt)
    expected = R @ s0 @ R.T
    err = np.abs(s - expected).max() / np.abs(s0).max()
    assert err < 2.0 * n * (wnorm * dt) ** 2
    np.testing.assert_allclose(np.linalg.eigvalsh(s), np.linalg.eigvalsh(s0),
                               atol=1e-3 * np.abs(s0).max())


def test_jaumann_single_step_is_rotation_to_second_order():
    rng = np.random.default_rng(7)
    Wm = rng.normal(size=(3, 3))
    Wm = 0.5 * (Wm - Wm.T)
    s0 = rand_sym(rng, 1e6)
    errors = []
    for dt in (1e-2, 5e-3, 2.5e-3):
        s = s0.copy()
        jaumann_update(s, Wm, dt, G_HAND, K_HAND)
        R = expm(Wm * dt)
        errors.append(np.abs(s - R @ s0 @ R.T).max())
    # local error ~ dt^2: halving dt divides it by 4
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)
    # local error -dt^2/2 [W, [W, s]] + O(dt^3), |[W, [W, s]]| <= 4 |W|^2 |s|
    dt = 2.5e-3
    R = expm(Wm * dt)
    assert errors[2] <= 2.0 * (np.linalg.norm(Wm, 2) * dt) ** 2 * np.abs(s0).max() * 3


# --------------------------------------------------------------------------- driving
def _lateral_residual(l, s, eps_p, L_axial, dt, table):
    trial = s.copy()
    L = np.diag([L_axial, l, l])
    update_ice_stress(trial, L, dt, eps_p, 0.0, 0.0, False, table, ZERO_STRESS)
    return trial[1, 1]


def uniaxial_step(s, eps_p, failed, rate, dt, table, mode, solve_table=None):
    """One increment of uniaxial stress along x: the lateral rate is solved so that the
    lateral stresses vanish (with ``solve_table``: failure off for the solve)."""
    solve = table if solve_table is None else solve_table
    lo, hi = sorted((-rate, 0.0))
    l = brentq(_lateral_residual, lo, hi, args=(s, eps_p, rate, dt, solve),
               xtol=1e-14 * abs(rate), rtol=1e-15, maxiter=200)
    L = np.diag([rate, l, l])
    deps, _, _, trd, newly = update_ice_stress(s, L, dt, eps_p, 0.0, 0.0, failed, table, mode)
    return l, deps, trd, newly


def drive_uniaxial(table, strain_end, n, mode=ZERO_STRESS, solve_table=None):
    dt = 1e-3
    rate = strain_end / n / dt
    s = np.zeros((3, 3))
    eps_p = 0.0
    failed = False
    rows = []
    for k in range(n):
        before = s.copy()
        l, deps, trd, newly = uniaxial_step(s, eps_p, failed, rate, dt, table, mode,
                                            solve_table)
        eps_p += deps
        rows.append(dict(strain=(k + 1) * rate * dt, stress=s.copy(), before=before,
                         eps_p=eps_p, deps=deps, lateral=l / rate, trd=trd, newly=newly))
        if newly:
            failed = True
            break
    return rows


@pytest.mark.parametrize("sign", (1.0, -1.0))
def test_uniaxial_bilinear_curve(no_failure, sign):
    table = no_failure.pack()
    rows = drive_uniaxial(table, sign * 2.0e-3, 400)
    eps_y = SY / E
    strain = np.array([abs(r["strain"]) for r in rows])
    sigma = np.array([sign * r["stress"][0, 0] for r in rows])
    for r in rows:
        s = r["stress"]
        # uniaxial: lateral and shear stresses vanish
        assert np.abs(s - np.diag([s[0, 0], 0, 0])).max() <= 1e-6 * max(abs(s[0, 0]), 1.0)
        assert von_mises(s) == pytest.approx(abs(s[0, 0]), rel=1e-9)
    expected = np.where(strain <= eps_y, E * strain, SY + ET * (strain - eps_y))
    np.testing.assert_allclose(sigma, expected, rtol=1e-6)
    # slopes of the two branches within 1 %
    el = strain < 0.9 * eps_y
    pl = strain > 1.2 * eps_y
    assert np.polyfit(strain[el], sigma[el], 1)[0] == pytest.approx(E, rel=0.01)
    assert np.polyfit(strain[pl], sigma[pl], 1)[0] == pytest.approx(ET, rel=0.01)
    # plastic strain (sigma - sy) / Ep after yield, zero before
    eps_p = np.array([r["eps_p"] for r in rows])
    np.testing.assert_allclose(eps_p[el], 0.0, atol=0.0)
    np.testing.assert_allclose(eps_p[pl], (sigma[pl] - SY) / EP, rtol=1e-6)
    # lateral contraction: nu elastically, 1/2 - (1/2 - nu) Et/E incrementally in plasticity
    lateral = np.array([r["lateral"] for r in rows])
    np.testing.assert_allclose(lateral[el], -NU, rtol=1e-8)
    np.testing.assert_allclose(lateral[pl], -(0.5 - (0.5 - NU) * ET / E), rtol=1e-6)


def test_pure_shear_bilinear_curve(no_failure):
    """L = sym shear (no spin): tau = G gamma, then d tau / d gamma = G Ep / (3G + Ep)."""
    table = no_failure.pack()
    G = table[MAT_G]
    n, dt, gamma_end = 300, 1e-3, 2.0e-3
    gdot = gamma_end / n / dt
    L = np.zeros((3, 3))
    L[0, 1] = L[1, 0] = 0.5 * gdot
    s = np.zeros((3, 3))
    eps_p = 0.0
    gamma_y = SY / math.sqrt(3.0) / G
    for k in range(n):
        deps, _, _, trd, newly = update_ice_stress(s, L, dt, eps_p, 0.0, 0.0, False, table, ZERO_STRESS)
        eps_p += deps
        assert not newly
        assert trd == 0.0
        gamma = (k + 1) * gdot * dt
        tau_y = SY / math.sqrt(3.0)
        if gamma <= gamma_y:
            expected = G * gamma
        else:
            expected = tau_y + G * EP / (3.0 * G + EP) * (gamma - gamma_y)
        assert s[0, 1] == pytest.approx(expected, rel=1e-9)
        assert abs(s[0, 0]) + abs(s[1, 1]) + abs(s[2, 2]) + abs(s[0, 2]) < 1e-6
        assert von_mises(s) == pytest.approx(math.sqrt(3.0) * s[0, 1], rel=1e-12)
        if gamma > gamma_y:
            assert eps_p == pytest.approx((math.sqrt(3.0) * s[0, 1] - SY) / EP, rel=1e-9)


# --------------------------------------------------------------------------- failure
def test_paper_material_numbers(paper_material):
    m = paper_material
    assert m.density == 900.0
    assert m.shear_modulus == pytest.approx(G_HAND, rel=1e-14)
    assert m.bulk_modulus == pytest.approx(K_HAND, rel=1e-14)
    assert m.yield_stress == 2.5e6
    assert m.plastic_modulus == pytest.approx(EP, rel=1e-14)
    assert m.max_principal_stress == 4.0e6
    assert m.max_von_mises == pytest.approx(4.0e6, rel=1e-6)
    lam = K_HAND - 2.0 * G_HAND / 3.0
    assert m.sound_speed == pytest.approx(math.sqrt((lam + 2.0 * G_HAND) / 900.0), rel=1e-13)


def test_pack_unpack_round_trip(paper_material):
    table = paper_material.pack()
    assert table.dtype == np.float64
    assert IceMaterial.unpack(table) == paper_material
    assert table[MAT_DENSITY] == paper_material.density
    assert table[MAT_G] == paper_material.shear_modulus
    assert table[MAT_K] == paper_material.bulk_modulus
    assert table[MAT_YIELD] == paper_material.yield_stress
    assert table[MAT_EP] == paper_material.plastic_modulus
    assert table[MAT_FAIL_P1] == paper_material.max_principal_stress
    assert table[MAT_FAIL_VM] == paper_material.max_von_mises
    assert table[MAT_C] == paper_material.sound_speed
    other = dataclasses.replace(paper_material, yield_stress=1.0e30, max_von_mises=math.inf)
    assert IceMaterial.unpack(other.pack()) == other


def test_tension_failure_by_max_principal_stress(paper_material):
    """Elastic-brittle ice (no yield, von Mises limit off) in uniaxial tension fails in the
    step where sigma_1 reaches 4 MPa, i.e. at strain in [4 MPa / E, 4 MPa / E + d eps)."""
    mat = dataclasses.replace(paper_material, yield_stress=BIG, max_von_mises=BIG)
    solve = dataclasses.replace(mat, max_principal_stress=BIG).pack()
    n, strain_end = 500, 1.0e-3
    rows = drive_uniaxial(mat.pack(), strain_end, n, solve_table=solve)
    last = rows[-1]
    assert last["newly"]
    d_eps = strain_end / n
    eps_f = 4.0e6 / E
    assert eps_f <= last["strain"] + 1e-15 < eps_f + d_eps
    assert all(not r["newly"] for r in rows[:-1])
    assert max_principal(last["before"]) < 4.0e6
    np.testing.assert_array_equal(last["stress"], np.zeros((3, 3)))   # zero_stress mode
    # with the paper's table (von Mises limit sqrt(3) * 2.3094 MPa ~ 4 MPa) it fails at ~4 MPa
    mat2 = dataclasses.replace(paper_material, yield_stress=BIG)
    rows = drive_uniaxial(mat2.pack(), strain_end, n,
                          solve_table=dataclasses.replace(mat2, max_principal_stress=BIG,
                                                          max_von_mises=BIG).pack())
    assert rows[-1]["newly"]
    assert E * rows[-1]["strain"] == pytest.approx(4.0e6, abs=E * d_eps)


def test_hydrostatic_tension_fails_by_principal_stress_only(paper_material):
    table = paper_material.pack()   # plasticity on: von Mises stays 0
    dt = 1e-3
    rate = 1e-6 / dt               # volumetric 3e-6 per step -> 3K * 1e-6 = 14.7 kPa
    L = rate * np.eye(3)
    s = np.zeros((3, 3))
    for k in range(10000):
        before = s.copy()
        deps, _, _, trd, newly = update_ice_stress(s, L, dt, 0.0, 0.0, 0.0, False, table, KEEP)
        assert deps == 0.0
        assert trd == pytest.approx(3 * rate, rel=1e-14)
        if newly:
            break
    assert newly
    expected_sigma = 3.0 * K_HAND * (k + 1) * 1e-6
    assert before[0, 0] < 4.0e6 <= s[0, 0]
    assert s[0, 0] == pytest.approx(expected_sigma, rel=1e-9)
    # KEEP: the stress is what the elastic update gives
    np.testing.assert_allclose(s, expected_sigma * np.eye(3), rtol=1e-9)


def test_compression_failure_by_von_mises_after_hardening(paper_material):
    """Uniaxial compression with plasticity: sigma_1 <= 0 never fails in tension; the von
    Mises limit (~4 MPa) is reached at eps_p = (max_vm - 2.5 MPa) / Ep."""
    table = paper_material.pack()
    solve = dataclasses.replace(paper_material, max_principal_stress=BIG,
                                max_von_mises=BIG).pack()
    rows = drive_uniaxial(table, -6.0e-3, 1200, solve_table=solve)
    last = rows[-1]
    assert last["newly"]
    eps_p_fail = (paper_material.max_von_mises - SY) / EP
    assert eps_p_fail == pytest.approx(1.5e6 / EP, rel=1e-5)   # sqrt(3) * 2.3094 MPa ~ 4 MPa
    eps_p_before = last["eps_p"] - last["deps"]
    assert eps_p_before < eps_p_fail <= last["eps_p"] * (1 + 1e-12)
    assert von_mises(last["before"]) < paper_material.max_von_mises
    assert max_principal(last["before"]) <= 1e-6
    np.testing.assert_array_equal(last["stress"], np.zeros((3, 3)))
    # failure strain: eps = eps_y + (max_vm - sy) / Et within one increment
    eps_f = SY / E + (paper_material.max_von_mises - SY) / ET
    assert abs(last["strain"]) == pytest.approx(eps_f, abs=6.0e-3 / 1200)


def test_pure_shear_failure_by_von_mises(paper_material):
    table = paper_material.pack()
    G = table[MAT_G]
    dt, gdot = 1e-3, 5e-6 / 1e-3
    L = np.zeros((3, 3))
    L[0, 2] = L[2, 0] = 0.5 * gdot
    s = np.zeros((3, 3))
    eps_p = 0.0
    for k in range(5000):
        before = s.copy()
        eps_before = eps_p
        deps, _, _, trd, newly = update_ice_stress(s, L, dt, eps_p, 0.0, 0.0, False, table, KEEP)
        eps_p += deps
        if newly:
            break
    assert newly
    eps_p_fail = (table[MAT_FAIL_VM] - SY) / EP
    assert eps_before < eps_p_fail <= eps_p * (1 + 1e-12)
    assert von_mises(before) < table[MAT_FAIL_VM] <= von_mises(s)
    assert max_principal(s) == pytest.approx(s[0, 2], rel=1e-9)   # ~2.3 MPa, below 4 MPa
    assert max_principal(s) < 4.0e6
    # KEEP leaves the (plastic) stress as computed: tau after one more hardening step
    assert s[0, 2] == pytest.approx(von_mises(s) / math.sqrt(3.0), rel=1e-12)
    # the failure shear strain: gamma = tau_y / G + (tau_f - tau_y) (3G + Ep) / (G Ep)
    tau_y, tau_f = SY / math.sqrt(3.0), table[MAT_FAIL_VM] / math.sqrt(3.0)
    gamma_f = tau_y / G + (tau_f - tau_y) * (3.0 * G + EP) / (G * EP)
    assert (k + 1) * gdot * dt == pytest.approx(gamma_f, abs=gdot * dt)


# --------------------------------------------------------------------------- failed modes
@pytest.mark.parametrize("mode", (ZERO_STRESS, REMOVE))
def test_failed_zero_stress_and_remove(paper_material, mode):
    table = paper_material.pack()
    rng = np.random.default_rng(10 + mode)
    for _ in range(50):
        s = rand_sym(rng, 5e6)
        L = rng.normal(size=(3, 3))
        deps, _, _, trd, newly = update_ice_stress(s, L, 1e-4, 0.01, 0.0, 0.0, True, table, mode)
        np.testing.assert_array_equal(s, np.zeros((3, 3)))
        assert deps == 0.0
        assert not newly
        assert trd == pytest.approx(np.trace(L), rel=1e-14, abs=1e-15)


def test_failed_pressure_only(paper_material):
    table = paper_material.pack()
    K = table[MAT_K]
    rng = np.random.default_rng(12)
    dt = 1e-5
    for _ in range(200):
        s = rand_sym(rng, 3e6) + rng.uniform(-6e6, 6e6) * np.eye(3)
        L = rng.normal(size=(3, 3)) * 2.0
        p_old = -np.trace(s) / 3.0
        expected_p = max(0.0, p_old - K * np.trace(L) * dt)
        deps, _, _, trd, newly = update_ice_stress(s, L, dt, 0.0, 0.0, 0.0, True, table, PRESSURE_ONLY)
        assert deps == 0.0 and not newly
        np.testing.assert_allclose(s, -expected_p * np.eye(3), rtol=1e-12, atol=1e-6)
        assert np.all(np.linalg.eigvalsh(s) <= 0.0)            # no tension
        assert np.abs(dev(s)).max() <= 1e-9 * max(expected_p, 1.0)  # no deviator
    # compression under compression: p grows by K |tr D| dt
    s = -2.0e6 * np.eye(3) + np.diag([1e6, -0.5e6, -0.5e6])
    L = np.diag([-1.0, -1.0, -1.0])
    update_ice_stress(s, L, dt, 0.0, 0.0, 0.0, True, table, PRESSURE_ONLY)
    np.testing.assert_allclose(np.diag(s), -(2.0e6 + 3.0 * K * dt), rtol=1e-12)
    # a tensile mean stress becomes zero
    s = 1.0e6 * np.eye(3)
    update_ice_stress(s, np.zeros((3, 3)), dt, 0.0, 0.0, 0.0, True, table, PRESSURE_ONLY)
    np.testing.assert_array_equal(s, np.zeros((3, 3)))


def test_newly_failed_pressure_only_uses_start_pressure(paper_material):
    """At the failing step the particle keeps p = max(0, p_old - K tr(D) dt) only."""
    mat = dataclasses.replace(paper_material, yield_stress=BIG)
    table = mat.pack()
    K = table[MAT_K]
    dt = 1e-3
    # hydrostatic tension just below the principal limit: fails this step, p -> 0
    s = 3.999e6 * np.eye(3)
    L = 1e-3 * np.eye(3)
    deps, _, _, trd, newly = update_ice_stress(s, L, dt, 0.0, 0.0, 0.0, False, table, PRESSURE_ONLY)
    assert newly
    np.testing.assert_array_equal(s, np.zeros((3, 3)))
    # compressive mean stress with a large shear (von Mises failure): pure pressure remains
    s = -1.0e6 * np.eye(3)
    s[0, 1] = s[1, 0] = 2.3e6
    L = np.zeros((3, 3))
    L[0, 1] = L[1, 0] = 1.0
    L += np.diag([-0.1, -0.1, -0.1])
    deps, _, _, trd, newly = update_ice_stress(s, L, dt, 0.0, 0.0, 0.0, False, table, PRESSURE_ONLY)
    assert newly
    np.testing.assert_allclose(s, -(1.0e6 + K * 0.3 * dt) * np.eye(3), rtol=1e-12)


def test_failed_keep_continues_as_intact(paper_material):
    mat = dataclasses.replace(paper_material, yield_stress=BIG)
    table = mat.pack()
    G, K = table[MAT_G], table[MAT_K]
    rng = np.random.default_rng(13)
    for _ in range(50):
        s0 = rand_sym(rng, 8e6)          # well beyond the failure limits
        s = s0.copy()
        deps, _, _, trd, newly = update_ice_stress(s, np.zeros((3, 3)), 1e-3, 0.0, 0.0, 0.0, True, table, KEEP)
        np.testing.assert_array_equal(s, s0)  # no deformation: unchanged
        assert not newly and deps == 0.0
        D = rand_sym(rng, 1.0)
        deps, _, _, trd, newly = update_ice_stress(s, D, 1e-5, 0.0, 0.0, 0.0, True, table, KEEP)
        expected = s0 + 1e-5 * (2 * G * dev(D) + K * np.trace(D) * np.eye(3))
        np.testing.assert_allclose(s, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
        assert not newly                 # already failed: not newly failed again
    # newly failing in KEEP mode leaves the updated stress as it is
    s = 3.99e6 * np.eye(3)
    D = 1e-2 * np.eye(3)
    deps, _, _, trd, newly = update_ice_stress(s, D, 1e-3, 0.0, 0.0, 0.0, False, table, KEEP)
    assert newly
    np.testing.assert_allclose(s, (3.99e6 + 3 * K * 1e-5) * np.eye(3), rtol=1e-12)
