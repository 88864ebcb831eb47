"""Penalty contact, friction and the support reaction against hand calculations."""
import math

import numpy as np
import pytest

from iceload.contact.loops import ANALYTIC, contact_pass, support_reaction
from iceload.contact.penalty import penalty_force, penalty_stiffness
from iceload.geometry.cylinder import cylinder_sdf
from iceload.geometry.pose import identity_pose
from iceload.records import ContactOut, Penalty, Surface


def test_cylinder_signed_distance():
    d, n0, n1, n2 = cylinder_sdf(-3.0, 4.0, 0.2, 1.0, 3)
    assert d == pytest.approx(4.0)
    assert (n0, n1, n2) == pytest.approx((-0.6, 0.8, 0.0))
    d, *_ = cylinder_sdf(0.5, 0.0, 0.0, 1.0, 3)
    assert d == pytest.approx(-0.5)
    d, n0, _, _ = cylinder_sdf(-1.25, 0.3, 0.0, 1.0, 2)      # 2D: flat wall x = -R
    assert d == pytest.approx(0.25) and n0 == -1.0


def test_penalty_normal_and_friction():
    k, m, dt = 1.0e8, 2.0, 1e-5
    # penetration 1 mm, approaching at 0.1 m/s along -n, sliding 0.5 m/s tangentially
    f = penalty_force(0.004, 1.0, 0.0, 0.0, -0.1, 0.5, 0.0, m, Penalty(k, 0.1, 0.3, 0.2, 0.005), dt)
    fn = k * 0.001 + 2 * 0.1 * math.sqrt(k * m) * 0.1
    assert f[0] == pytest.approx(fn)
    assert f[1] == pytest.approx(-0.2 * fn)            # sliding: dynamic Coulomb, opposing
    assert f[2] == 0.0
    # slow slip: the force that stops it within one step is below mu_s f_n -> it sticks
    f = penalty_force(0.004, 1.0, 0.0, 0.0, 0.0, 1e-6, 0.0, m, Penalty(k, 0.0, 0.5, 0.2, 0.005), dt)
    assert f[1] == pytest.approx(-m * 1e-6 / dt)
    # just above the static limit it slides with the dynamic coefficient
    fn = k * 0.001
    v_slip = 1.01 * 0.5 * fn * dt / m
    f = penalty_force(0.004, 1.0, 0.0, 0.0, 0.0, v_slip, 0.0, m, Penalty(k, 0.0, 0.5, 0.2, 0.005), dt)
    assert f[1] == pytest.approx(-0.2 * fn)
    # clear of the surface: no force
    assert penalty_force(0.006, 1, 0, 0, 0, 0, 0, m, Penalty(k, 0.1, 0.2, 0.2, 0.005), dt) == (0, 0, 0)
    assert penalty_stiffness(1.0, 5e9, 0.1) == pytest.approx(5e8)


def test_support_reaction_moments_about_base():
    force = np.array([[2.0, 0.0, 0.0], [0.0, 3.0, 1.0]])        # on the ice
    point = np.array([[-1.0, 0.0, 0.5], [0.0, -1.0, 0.0]])
    base = np.array([0.0, 0.0, -10.0])
    R = support_reaction(force, point, base)
    F = -force
    r = point - base
    M = np.cross(r, F).sum(axis=0)
    assert R[:3] == pytest.approx(F.sum(axis=0))
    assert R[3:] == pytest.approx(M)
    # hand value: a 2 N push on the ice in +x at 10.5 m above the base -> My = -21 N m
    R1 = support_reaction(force[:1], point[:1], base)
    assert R1[4] == pytest.approx(-2.0 * 10.5)


def test_contact_pass_on_cylinder():
    x = np.array([[-1.02, 0.0, 0.0], [-2.0, 0.0, 0.0], [0.0, 1.01, 0.0]])
    v = np.zeros_like(x)
    m = np.ones(3)
    ignore = np.array([0, 0, 1], dtype=np.uint8)
    force = np.zeros_like(x)
    point = np.zeros_like(x)
    face = np.zeros(3, dtype=np.int32)
    empty = (np.zeros(3), 1.0, np.zeros((0, 0, 0)), np.zeros((0, 0, 0, 3)),
             np.zeros((0, 0, 0), dtype=np.int32))
    contact_pass(x, v, m, ignore, Surface(ANALYTIC, 1.0, 3, *empty, identity_pose()),
                 Penalty(1.0e6, 0.0, 0.0, 0.0, 0.05), 1e-5, ContactOut(force, point, face))
    assert force[0] == pytest.approx([-1.0e6 * 0.03, 0.0, 0.0])
    assert point[0] == pytest.approx([-1.0, 0.0, 0.0])
    assert not force[1].any() and not force[2].any()          # too far / ignored
