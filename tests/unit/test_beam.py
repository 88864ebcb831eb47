"""Elastic column (iceload.structure.beam) against closed-form beam theory."""
import math

import numpy as np
import pytest
import scipy.linalg as sla

from iceload.config.schema import BeamSection, StructureSection
from iceload.structure.beam import BeamColumn, BeamProperties, cowper_kappa

P = 1.0e6            # N
EB_ROOT = 1.875104   # first root of cos(x) cosh(x) = -1 (clamped-free)


def tip_load(col, fx=0.0, fy=0.0, fz=0.0, mz=0.0):
    f = np.zeros((col.n_nodes, 6))
    f[-1, [0, 1, 2, 5]] = fx, fy, fz, mz
    return f


def euler_bernoulli_f1(p, length):
    return EB_ROOT ** 2 / (2 * math.pi) * math.sqrt(p.E * p.I / (p.rho * p.A * length ** 4))


@pytest.fixture(scope="module")
def slender():
    """L/Do = 20 column, used for frequencies and time integration (20 elements)."""
    return BeamColumn(BeamProperties.tube(1.0, 0.025), -10.0, 10.0, 20)


def tip_history(col, state, dt, n):
    tip = np.empty(n)
    f = np.zeros((col.n_nodes, 6))
    for i in range(n):
        col.step(state, f, dt)
        tip[i] = state.u[-1, 0]
    return (np.arange(n) + 1) * dt, tip


def zero_crossing_period(t, x):
    s = np.nonzero(np.sign(x[:-1]) != np.sign(x[1:]))[0]
    tc = t[s] - x[s] * (t[s + 1] - t[s]) / (x[s + 1] - x[s])
    return 2.0 * (tc[-1] - tc[0]) / (len(tc) - 1)


# ----------------------------------------------------------------------------- section
def test_section_from_config():
    st = StructureSection(diameter=2.0)
    p = BeamProperties.from_config(st.beam, st.diameter)
    do, di = 2.0, 1.9
    assert p.A == pytest.approx(math.pi / 4 * (do ** 2 - di ** 2), rel=1e-14)
    assert p.I == pytest.approx(math.pi / 64 * (do ** 4 - di ** 4), rel=1e-14)
    assert p.J == pytest.approx(2 * p.I, rel=1e-14)
    assert p.G == pytest.approx(2.06e11 / 2.6, rel=1e-14)
    assert (p.kappa, p.rho, p.added_mass) == (0.5, 7850.0, 0.0)
    p2 = BeamProperties.from_config(BeamSection(outer_diameter=3.0, added_mass=100.0), 2.0)
    assert p2.outer_diameter == 3.0 and p2.mass_per_length == pytest.approx(
        7850.0 * math.pi / 4 * (9.0 - 2.9 ** 2) + 100.0)
    # Cowper: solid circle 6(1+nu)/(7+6nu), thin tube 2(1+nu)/(4+3nu)
    assert cowper_kappa(1.0, 0.5, 0.3) == pytest.approx(7.8 / 8.8)
    assert cowper_kappa(1.0, 1e-6, 0.3) == pytest.approx(2.6 / 4.9, rel=1e-5)
    col = BeamColumn.from_config(st)
    assert col.n_nodes == 41 and col.z[0] == -10.0 and col.z[-1] == pytest.approx(10.0)


# ----------------------------------------------------------------------------- statics
@pytest.mark.parametrize("length, elements", [(20.0, 40), (4.0, 8)])   # slender, stubby
def test_static_tip_load_bending(length, elements):
    p = BeamProperties.tube(2.0, 0.05)
    col = BeamColumn(p, -length / 2, length / 2, elements)
    bending = P * length ** 3 / (3 * p.E * p.I)
    shear = P * length / (p.kappa * p.G * p.A)
    u = col.static_displacement(tip_load(col, fx=P))
    assert u[-1, 0] == pytest.approx(bending + shear, rel=0.02)
    assert u[-1, 4] == pytest.approx(P * length ** 2 / (2 * p.E * p.I), rel=0.02)
    u = col.static_displacement(tip_load(col, fy=P))
    assert u[-1, 1] == pytest.approx(bending + shear, rel=0.02)
    assert u[-1, 3] == pytest.approx(-P * length ** 2 / (2 * p.E * p.I), rel=0.02)
    if length < 5:                       # the shear term matters for the stubby column
        assert abs(u[-1, 1] / bending - 1.0) > 0.3


def test_static_axial_and_torsion():
    p = BeamProperties.tube(2.0, 0.05)
    col = BeamColumn(p, -10.0, 10.0, 40)
    u = col.static_displacement(tip_load(col, fz=-P))
    assert u[-1, 2] == pytest.approx(-P * 20.0 / (p.E * p.A), rel=0.02)
    torque = 3.0e6
    u = col.static_displacement(tip_load(col, mz=torque))
    assert u[-1, 5] == pytest.approx(torque * 20.0 / (p.G * p.J), rel=0.02)
    assert np.all(u[0] == 0.0)


def test_deflection_line_between_nodes():
    """lateral_offset against the Timoshenko cantilever line w(s) = P/(EI)(L s^2/2 - s^3/6)
    + P s/(kappa G A) (stubby: the shear term is half the bending term), and twist."""
    p = BeamProperties.tube(2.0, 0.05)
    length = 4.0
    col = BeamColumn(p, -2.0, 2.0, 4)
    st = col.static_state(tip_load(col, fx=P, fy=-2 * P, mz=1e6))
    zq = np.linspace(-2.0, 2.0, 57)
    s = zq + 2.0
    w = P / (p.E * p.I) * (length * s ** 2 / 2 - s ** 3 / 6) + P * s / (p.kappa * p.G * p.A)
    ux, uy, rz = col.lateral_offset(st, zq)
    assert np.max(np.abs(ux - w)) < 1e-9 * w[-1]
    assert np.max(np.abs(uy + 2 * w)) < 1e-9 * w[-1]
    assert rz == pytest.approx(1e6 * s / (p.G * p.J), rel=1e-9)
    assert col.lateral_offset(st, 2.0)[0] == pytest.approx(w[-1], rel=1e-12)


# ----------------------------------------------------------------------------- reaction
def test_base_reaction_tip_load():
    p = BeamProperties.tube(2.0, 0.05)
    col = BeamColumn(p, -10.0, 10.0, 40)
    length = 20.0
    r = col.base_reaction(col.static_state(tip_load(col, fx=P)))
    np.testing.assert_allclose(r, [P, 0, 0, 0, P * length, 0], rtol=0, atol=1e-6 * P * length)
    assert r[0] == pytest.approx(P, rel=1e-6) and r[4] == pytest.approx(P * length, rel=1e-6)
    r = col.base_reaction(col.static_state(tip_load(col, fy=P)))
    np.testing.assert_allclose(r, [0, P, 0, -P * length, 0, 0], rtol=0, atol=1e-6 * P * length)


def test_base_reaction_equals_applied_loads_statically():
    """Random surface forces (some in the first element, so part of the load lands on the
    base node): the transmitted load equals the sum of the forces and of their moments
    about the base point, as for a rigid column."""
    rng = np.random.default_rng(1)
    col = BeamColumn(BeamProperties.tube(2.0, 0.05), -10.0, 10.0, 10)
    pts, frc = random_surface_loads(rng, 300, 1.0, -10.0, 10.0)
    st = col.static_state(col.distribute(pts, frc))
    base = np.array([0.0, 0.0, -10.0])
    expect = np.concatenate([frc.sum(0), np.cross(pts - base, frc).sum(0)])
    np.testing.assert_allclose(col.base_reaction(st), expect, rtol=0,
                               atol=1e-9 * np.abs(expect).max())


# ----------------------------------------------------------------------------- distribute
def random_surface_loads(rng, n, radius, z0, z1):
    a = rng.uniform(0, 2 * np.pi, n)
    pts = np.stack([radius * np.cos(a), radius * np.sin(a), rng.uniform(z0, z1, n)], axis=1)
    return pts, rng.normal(scale=1e5, size=(n, 3))


def test_distribute_preserves_force_and_moment():
    rng = np.random.default_rng(0)
    col = BeamColumn(BeamProperties.tube(2.0, 0.05), -10.0, 10.0, 40)
    pts, frc = random_surface_loads(rng, 2000, 1.0, -10.5, 10.5)   # a few beyond the ends
    pts[0, 2], pts[1, 2] = -10.0, 10.0                              # exactly at the ends
    nodal = col.distribute(pts, frc)
    base = np.array([0.0, 0.0, -10.0])
    arm = np.zeros((col.n_nodes, 3))
    arm[:, 2] = col.z - base[2]
    total_f = nodal[:, :3].sum(0)
    total_m = nodal[:, 3:].sum(0) + np.cross(arm, nodal[:, :3]).sum(0)
    scale = np.abs(frc).sum() * 21.0
    np.testing.assert_allclose(total_f, frc.sum(0), rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(total_m, np.cross(pts - base, frc).sum(0), rtol=0,
                               atol=1e-13 * scale)
    # a tangential force gives pure torsion + shear, a vertical one at the radius bending
    one = col.distribute([[1.0, 0.0, 0.0]], [[0.0, 5.0, 0.0]])
    assert one[:, 5].sum() == pytest.approx(5.0) and np.all(one[:, 3:5] == 0.0)
    one = col.distribute([[1.0, 0.0, 0.0]], [[0.0, 0.0, 5.0]])
    assert one[:, 4].sum() == pytest.approx(-5.0)


# ----------------------------------------------------------------------------- dynamics
def test_first_frequency_vs_euler_bernoulli():
    p = BeamProperties.tube(1.0, 0.025)                  # L / Do = 20
    col = BeamColumn(p, -10.0, 10.0, 40)
    f, modes = col.natural_frequencies(6, modes=True)
    assert f[0] == pytest.approx(euler_bernoulli_f1(p, 20.0), rel=0.02)
    assert f[1] == pytest.approx(f[0], rel=1e-8)          # the two bending planes
    planes = sorted(int(np.argmax(np.abs(m[:, :2]).sum(0))) for m in modes[:2])
    assert planes == [0, 1]                               # one ux mode, one uy mode
    # independent dense generalised eigen-solution of the constrained K, M
    k, m = col.stiffness()[6:, 6:], col.mass()[6:]
    lam = sla.eigh(k, np.diag(m), eigvals_only=True, subset_by_index=(0, 5))
    np.testing.assert_allclose(f, np.sqrt(lam) / (2 * np.pi), rtol=1e-9)


def test_frequency_by_time_integration(slender):
    col = slender
    f1 = col.natural_frequencies(1)[0]
    st = col.static_state(tip_load(col, fx=P))
    dt = col.stable_dt()
    n = int(4.2 / f1 / dt)
    t, tip = tip_history(col, st, dt, n)
    assert 1.0 / zero_crossing_period(t, tip) == pytest.approx(f1, rel=0.02)
    assert np.all(np.isfinite(tip)) and np.abs(tip).max() < 1.01 * abs(tip[0])


def test_stable_dt_limit():
    col = BeamColumn(BeamProperties.tube(1.0, 0.025), -10.0, 10.0, 10)
    rng = np.random.default_rng(2)
    u0 = rng.normal(scale=1e-3, size=(col.n_nodes, 6))
    u0[0] = 0.0
    k, m = col.stiffness(), col.mass()

    def run(dt, steps):
        st = col.initial_state()
        st.u[:] = u0
        inv = []
        with np.errstate(all="ignore"):
            for _ in range(steps):
                u_old = st.u.reshape(-1).copy()
                col.step(st, np.zeros((col.n_nodes, 6)), dt)
                v = st.v.reshape(-1)
                # leapfrog invariant: 1/2 v' M v + 1/2 u_n' K u_{n+1}
                inv.append(0.5 * v @ (m * v) + 0.5 * u_old @ (k @ st.u.reshape(-1)))
        return st, np.array(inv)

    dt = col.stable_dt()
    st, inv = run(dt, 1500)
    assert np.all(np.isfinite(st.u))
    assert np.abs(inv / inv[0] - 1.0).max() < 1e-8           # energy neither grows nor decays
    assert np.abs(st.u).max() < 50 * np.abs(u0).max()
    st, inv = run(1.05 * dt / 0.9, 300)                      # beyond 2 / omega_max
    assert not np.all(np.isfinite(st.u)) or np.abs(st.u).max() > 1e6 * np.abs(u0).max()
    # centred damping keeps the undamped limit, and energy then only decays
    colz = BeamColumn(col.props, -10.0, 10.0, 10, damping_ratio=0.05)
    st = colz.initial_state()
    st.u[:] = u0
    e0 = sum(colz.energy(st))
    for _ in range(1500):
        colz.step(st, np.zeros((col.n_nodes, 6)), colz.stable_dt())
    assert np.all(np.isfinite(st.u)) and sum(colz.energy(st)) < e0


def test_damping_log_decrement():
    zeta = 0.05
    p = BeamProperties.tube(1.0, 0.025)
    col = BeamColumn(p, -10.0, 10.0, 20, damping_ratio=zeta)
    f1 = col.natural_frequencies(1)[0]
    assert col.beta == pytest.approx(2 * zeta / (2 * np.pi * f1))
    st = col.static_state(tip_load(col, fx=P))
    dt = col.stable_dt()
    t, tip = tip_history(col, st, dt, int(4.3 / f1 / dt))
    i = np.nonzero((tip[1:-1] > tip[:-2]) & (tip[1:-1] >= tip[2:]))[0] + 1
    peaks = tip[i][tip[i] > 0]
    assert len(peaks) >= 3
    decrement = np.log(peaks[:-1] / peaks[1:])
    expect = 2 * np.pi * zeta / math.sqrt(1 - zeta ** 2)
    assert decrement == pytest.approx(expect, rel=0.05)
    # base reaction (with the damping force) stays bounded by the static one
    assert abs(col.base_reaction(st)[4]) < P * 20.0
