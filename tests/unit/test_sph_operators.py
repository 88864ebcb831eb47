"""SPH operators: renormalized velocity gradient, momentum pair term, eqs. (11)-(14).

Expectations: exactness of the renormalized gradient for linear fields (analytic stress of
the hypoelastic update), conservation of linear momentum (antisymmetry), the discrete energy
identity P_stress = -sum V sigma:L with L from an independent numpy reference, and the
lattice sums of the plain approximations.
"""
from __future__ import annotations

import numpy as np
import pytest

import iceload
from iceload.model.builder import build
from iceload.neighbors import build_csr
from iceload.sph.approximations import (derivative, interpolate, summation_density,
                                        symmetric_gradient)
from iceload.sph.formulations import make_formulation
from iceload.sph.kernels import CUBIC, QUARTIC, kernel_dwdr, support_factor
from iceload.sph.solver import SPHSolver
from random_fields import random_matrix, random_stress


def make_block(dim, kernel="cubic", seed=0, extra=None):
    """A 1 x 1 (x 0.5) m block at 0.125 m spacing, positions perturbed by +-0.2 spacing."""
    ov = {"environment.gravity": 0.0, "ice.length": 1.0, "ice.width": 1.0,
          "method.kernel": kernel}
    if dim == 2:
        ov["case.dimension"] = 2
    if extra:
        ov.update(extra)
    case = iceload.load_case("demo", ov)
    model, state, control, structure = build(case)
    rng = np.random.default_rng(seed)
    pert = rng.uniform(-0.2, 0.2, size=state.position.shape) * model.spacing
    if dim == 2:
        pert[:, 2] = 0.0
    state.position += pert
    form = make_formulation("symmetric", model)
    solver = SPHSolver(model, form, 0.2, structure)
    solver.nlist = solver.search.allocate(state.position)
    return model, state, form, solver, rng


def reference_velocity_gradient(model, x, v, rho, nlist):
    """Independent numpy L_i = [sum V_j (v_j - v_i) (x) grad W] [sum V_j (x_j - x_i) (x) grad W]^-1."""
    n = x.shape[0]
    dim = model.dim
    out = np.zeros((n, 3, 3))
    for i in range(n):
        js = nlist.neighbors_of(i)
        d = x[i] - x[js]
        r = np.linalg.norm(d, axis=1)
        dw = np.array([kernel_dwdr(rr, model.sph.h, model.sph.kernel, dim) for rr in r])
        g = (model.mass[js] / rho[js] * dw / r)[:, None] * d
        M = -(d[:, :, None] * g[:, None, :]).sum(axis=0)
        Lr = ((v[js] - v[i])[:, :, None] * g[:, None, :]).sum(axis=0)
        if dim == 2:
            Minv = np.eye(3)
            Minv[:2, :2] = np.linalg.inv(M[:2, :2])
        else:
            Minv = np.linalg.inv(M)
        out[i] = Lr @ Minv
    return out


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kernel", ("cubic", "quartic"))
def test_renormalized_gradient_exact_for_linear_velocity(dim, kernel):
    model, state, form, solver, rng = make_block(dim, kernel, seed=dim)
    A = random_matrix(rng, dim)
    state.velocity[:] = state.position @ A.T
    rho0 = state.density.copy()
    dt = 1e-9
    form.internal_acceleration(state, solver.nlist, dt)
    G = model.material.shear_modulus
    K = model.material.bulk_modulus
    D = 0.5 * (A + A.T)
    expected = dt * (2.0 * G * D + (K - 2.0 * G / 3.0) * np.trace(D) * np.eye(3))
    err = np.abs(state.stress - expected).max(axis=(1, 2)) / np.abs(expected).max()
    assert err.max() < 1e-10            # every particle, free surfaces and corners included
    # the density follows d rho / dt = -rho tr(D) exactly
    np.testing.assert_allclose(state.density, rho0 * np.exp(-np.trace(A) * dt), rtol=1e-13)
    # the renormalization does something at the surface: C differs from I there
    assert np.abs(state.correction - np.eye(3)).max() > 0.05


@pytest.mark.parametrize("dim", (2, 3))
def test_renormalized_gradient_exact_spin_for_linear_velocity(dim):
    """The antisymmetric part of L is exact too: with a pre-stress s0 (below yield and
    failure) the step gives s0 + dt (2G D' + K tr D I + W s0 - s0 W), W = skew(A)."""
    model, state, form, solver, rng = make_block(dim, seed=5 + dim)
    n = model.num_particles
    A = random_matrix(rng, dim)
    state.velocity[:] = state.position @ A.T
    s0 = random_stress(rng, 1, dim, scale=0.3e6)[0]
    state.stress[:] = s0
    dt = 1e-6
    form.internal_acceleration(state, solver.nlist, dt)
    G = model.material.shear_modulus
    K = model.material.bulk_modulus
    D = 0.5 * (A + A.T)
    W = 0.5 * (A - A.T)
    rot = W @ s0 - s0 @ W
    rate = 2.0 * G * (D - np.trace(D) / 3.0 * np.eye(3)) + K * np.trace(D) * np.eye(3) + rot
    got = (state.stress - s0) / dt
    assert np.abs(rot).max() > 1e4
    err = np.abs(got - rate).max(axis=(1, 2))
    assert err.max() < 1e-4 * np.abs(rot).max()
    assert n == len(err)


@pytest.mark.parametrize("dim", (2, 3))
def test_velocity_gradient_matches_reference_for_nonlinear_field(dim):
    """With dt ~ 0 (densities unchanged) the code's L, read through the stress, equals a
    numpy re-implementation of the renormalized gradient for a non-linear velocity field."""
    model, state, form, solver, rng = make_block(dim, seed=10 + dim)
    x = state.position
    state.velocity[:] = np.sin(3.0 * x) + x[:, [1, 2, 0]] ** 2
    if dim == 2:
        state.velocity[:, 2] = 0.0
    L = reference_velocity_gradient(model, x, state.velocity, state.density, solver.nlist)
    dt = 1e-12
    form.internal_acceleration(state, solver.nlist, dt)
    G = model.material.shear_modulus
    K = model.material.bulk_modulus
    D = 0.5 * (L + np.transpose(L, (0, 2, 1)))
    W = 0.5 * (L - np.transpose(L, (0, 2, 1)))
    tr = np.trace(D, axis1=1, axis2=2)
    expected = dt * (2.0 * G * D + (K - 2.0 * G / 3.0) * tr[:, None, None] * np.eye(3))
    scale = np.abs(expected).max()
    np.testing.assert_allclose(state.stress, expected, rtol=0, atol=1e-9 * scale)
    assert np.abs(W).max() > 0.1        # the field has spin, which does not enter from s = 0


def test_density_update_uses_start_of_step_volumes():
    """All particles' L must use the densities at the start of the step (one pass, no
    dependence on the order in which particles are processed)."""
    model, state, form, solver, rng = make_block(3, seed=1)
    x = state.position
    state.velocity[:] = 100.0 * np.sin(3.0 * x)
    state.density *= 1.0 + 0.1 * rng.uniform(size=len(x))
    rho0 = state.density.copy()
    L = reference_velocity_gradient(model, x, state.velocity, rho0, solver.nlist)
    dt = 1e-4                                  # |tr D| dt up to ~0.08
    form.internal_acceleration(state, solver.nlist, dt)
    expected = rho0 * np.exp(-np.trace(L, axis1=1, axis2=2) * dt)
    np.testing.assert_allclose(state.density, expected, rtol=1e-10)


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kernel", ("cubic", "quartic"))
def test_momentum_is_conserved(dim, kernel):
    model, state, form, solver, rng = make_block(dim, kernel, seed=20 + dim)
    n = model.num_particles
    state.stress[:] = random_stress(rng, n, dim)
    state.velocity[:] = rng.normal(size=(n, 3)) * 2.0     # viscosity acts on approaching pairs
    if dim == 2:
        state.velocity[:, 2] = 0.0
    state.density *= 1.0 + 0.05 * rng.uniform(-1, 1, size=n)
    form.internal_acceleration(state, solver.nlist, 0.0)
    f = model.mass[:, None] * state.acceleration
    total = f.sum(axis=0)
    assert np.abs(f).sum() > 0.0
    assert np.abs(total).max() < 1e-12 * np.abs(f).sum()
    assert state.visc_power.sum() > 0.0
    if dim == 2:
        assert np.all(state.acceleration[:, 2] == 0.0)


@pytest.mark.parametrize("dim", (2, 3))
def test_momentum_is_conserved_for_a_scattered_cloud(dim):
    """Also for a scattered cloud (not a perturbed lattice) with isolated particles."""
    model, state, form, solver, rng = make_block(dim, seed=40 + dim)
    n = model.num_particles
    lo, hi = state.position.min(axis=0), state.position.max(axis=0)
    state.position[:] = lo + rng.uniform(size=(n, 3)) * (hi - lo)
    if dim == 2:
        state.position[:, 2] = 0.0
    solver.nlist = solver.search.allocate(state.position)
    state.stress[:] = random_stress(rng, n, dim)
    state.velocity[:] = rng.normal(size=(n, 3))
    if dim == 2:
        state.velocity[:, 2] = 0.0
    form.internal_acceleration(state, solver.nlist, 0.0)
    f = model.mass[:, None] * state.acceleration
    assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).sum()


@pytest.mark.parametrize("dim", (2, 3))
def test_stress_power_is_adjoint_of_velocity_gradient(dim):
    """sum_i m_i v_i . a_i = -sum_i V_i sigma_i : L_i (viscosity off, dt = 0)."""
    model, state, form, solver, rng = make_block(
        dim, seed=30 + dim, extra={"method.viscosity_alpha": 0.0, "method.viscosity_beta": 0.0})
    n = model.num_particles
    state.stress[:] = random_stress(rng, n, dim)
    state.velocity[:] = rng.normal(size=(n, 3))
    if dim == 2:
        state.velocity[:, 2] = 0.0
    L = reference_velocity_gradient(model, state.position, state.velocity, state.density,
                                    solver.nlist)
    form.internal_acceleration(state, solver.nlist, 0.0)
    power = np.sum(model.mass[:, None] * state.velocity * state.acceleration)
    vol = model.mass / state.density
    stress_power = np.einsum("i,iab,iab->", vol, state.stress, L)
    scale = np.sum(np.abs(model.mass[:, None] * state.velocity * state.acceleration))
    assert power == pytest.approx(-stress_power, abs=1e-10 * scale)
    np.testing.assert_array_equal(state.visc_power, 0.0)


@pytest.mark.parametrize("dim", (2, 3))
def test_viscous_power_is_a_dissipation(dim):
    model, state, form, solver, rng = make_block(dim, seed=50 + dim)
    n = model.num_particles
    state.stress[:] = 0.0
    state.velocity[:] = rng.normal(size=(n, 3))
    if dim == 2:
        state.velocity[:, 2] = 0.0
    form.internal_acceleration(state, solver.nlist, 0.0)
    power = np.sum(model.mass[:, None] * state.velocity * state.acceleration)
    assert np.all(state.visc_power >= 0.0)
    assert state.visc_power.sum() > 0.0
    assert power == pytest.approx(-state.visc_power.sum(), rel=1e-10)


def test_uniform_stress_on_lattice_interior_gives_no_force():
    """A uniform stress is in equilibrium: particles of the regular lattice whose neighbours
    all have complete (symmetric) neighbourhoods (2 supports from the surface) feel no
    force; the total force vanishes."""
    ov = {"environment.gravity": 0.0, "ice.length": 2.0, "ice.width": 2.0,
          "ice.thickness": 1.5, "method.viscosity_alpha": 0.0, "method.viscosity_beta": 0.0}
    model, state, _, structure = build(iceload.load_case("demo", ov))
    form = make_formulation("symmetric", model)
    solver = SPHSolver(model, form, 0.2, structure)
    nl = solver.search.allocate(state.position)
    state.velocity[:] = 0.0
    s = np.array([[1.0, 0.3, -0.2], [0.3, -2.0, 0.5], [-0.2, 0.5, 0.7]]) * 1e6
    state.stress[:] = s
    form.internal_acceleration(state, nl, 0.0)
    x = state.position
    lo, hi = x.min(axis=0), x.max(axis=0)
    margin = 2.0 * model.sph.support + 1e-9
    inner = np.all((x > lo + margin) & (x < hi - margin), axis=1)
    assert inner.sum() > 0
    a_scale = np.abs(s).max() / (model.density0 * model.spacing)
    assert np.abs(state.acceleration[inner]).max() < 1e-9 * a_scale
    assert np.abs(state.acceleration[~inner]).max() > 1e-3 * a_scale   # the surface is loaded
    f = model.mass[:, None] * state.acceleration
    assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).sum()


# --------------------------------------------------------------------------- eqs. (11)-(14)
def lattice(dim, n=13, dx=0.1, offset=0.05):
    k = np.arange(n) * dx + offset
    if dim == 3:
        X, Y, Z = np.meshgrid(k, k, k, indexing="ij")
        return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    X, Y = np.meshgrid(k, k, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)


KERNEL_H = ((CUBIC, 1.2), (QUARTIC, 2.4))   # h / dx: both supports 2.4 dx


def _setup(dim, kind, factor, dx=0.1):
    x = lattice(dim, dx=dx)
    h = factor * dx
    support = support_factor(kind) * h
    offsets, indices = build_csr(x, support)
    lo, hi = x.min(axis=0), x.max(axis=0)
    inner = np.all((x[:, :dim] > lo[:dim] + support) & (x[:, :dim] < hi[:dim] - support), axis=1)
    return x, h, offsets, indices, inner


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kind,factor", KERNEL_H)
def test_summation_density_interior(dim, kind, factor):
    dx = 0.1
    x, h, offsets, indices, inner = _setup(dim, kind, factor, dx)
    rho = 917.0
    mass = np.full(len(x), rho * dx ** dim)
    dens = summation_density(x, mass, h, offsets, indices, kind, dim)
    assert inner.sum() >= 49
    np.testing.assert_allclose(dens[inner], rho, rtol=0.02)
    # all interior particles see the same neighbourhood: identical density
    assert np.ptp(dens[inner]) < 1e-10 * rho
    # a surface (corner) particle misses part of its support
    corner = np.argmin(x.sum(axis=1))
    assert dens[corner] < 0.8 * rho


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kind,factor", KERNEL_H)
def test_interpolate_constant_and_linear(dim, kind, factor):
    dx = 0.1
    x, h, offsets, indices, inner = _setup(dim, kind, factor, dx)
    vol = np.full(len(x), dx ** dim)
    one = interpolate(x, vol, np.ones(len(x)), h, offsets, indices, kind, dim)
    np.testing.assert_allclose(one[inner], 1.0, rtol=0.02)
    g = np.array([0.3, -1.2, 0.7])
    f = x @ g + 2.0
    fi = interpolate(x, vol, f, h, offsets, indices, kind, dim)
    # symmetric neighbourhood: the first moment vanishes, <f>_i = f_i * <1>_i
    np.testing.assert_allclose(fi[inner], f[inner] * one[inner], rtol=1e-12)


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kind,factor", KERNEL_H)
def test_symmetric_gradient_constant_is_exactly_zero(dim, kind, factor):
    x, h, offsets, indices, inner = _setup(dim, kind, factor)
    rng = np.random.default_rng(dim)
    y = x + rng.uniform(-0.03, 0.03, size=x.shape) * np.array([1, 1, dim == 3])
    offsets, indices = build_csr(y, support_factor(kind) * h)
    vol = rng.uniform(0.5, 1.5, size=len(x)) * 0.1 ** dim
    grad = symmetric_gradient(y, vol, np.full(len(x), 3.7), h, offsets, indices, kind, dim)
    assert np.all(grad == 0.0)          # surface particles too


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kind,factor", KERNEL_H)
def test_gradients_of_linear_field_interior(dim, kind, factor):
    dx = 0.1
    x, h, offsets, indices, inner = _setup(dim, kind, factor, dx)
    vol = np.full(len(x), dx ** dim)
    g = np.array([0.3, -1.2, 0.7])
    if dim == 2:
        g[2] = 0.0
    f = x @ g + 2.0
    sg = symmetric_gradient(x, vol, f, h, offsets, indices, kind, dim)
    err = np.linalg.norm(sg[inner] - g, axis=1).max() / np.linalg.norm(g)
    assert err < 0.05
    if dim == 2:
        assert np.all(sg[:, 2] == 0.0)
    # eq. (12) differs by f_i sum_j V_j grad W_ij, which vanishes on a symmetric neighbourhood
    dg = derivative(x, vol, f, h, offsets, indices, kind, dim)
    np.testing.assert_allclose(dg[inner], sg[inner], rtol=0, atol=1e-9 * np.linalg.norm(g))
    # of a constant, eq. (12) is 0 inside but not at the free surface
    dc = derivative(x, vol, np.ones(len(x)), h, offsets, indices, kind, dim)
    assert np.abs(dc[inner]).max() < 1e-9 / dx
    assert np.abs(dc[~inner]).max() > 0.1 / dx


def test_artificial_stress_force_conserves_momentum_and_acts():
    """Gray's artificial stress (its own pair pass over the support list): the extra force is
    non-zero for a stressed cloud and still sums to zero."""
    extra = {"method.artificial_stress": 0.3}
    model, state, form, solver, rng = make_block(3, seed=7, extra=extra)
    n = model.num_particles
    state.stress[:] = random_stress(rng, n, 3)
    state.velocity[:] = rng.normal(size=(n, 3))
    form.internal_acceleration(state, solver.nlist, 0.0)
    with_art = state.acceleration.copy()
    f = model.mass[:, None] * with_art
    assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).sum()
    model0, state0, form0, solver0, _ = make_block(3, seed=7)
    state0.stress[:] = state.stress
    state0.velocity[:] = state.velocity
    form0.internal_acceleration(state0, solver0.nlist, 0.0)
    assert np.abs(with_art - state0.acceleration).max() > 1e-6 * np.abs(with_art).max()


@pytest.mark.parametrize("name", ("symmetric", "mls"))
def test_support_list_kept_between_steps_gives_the_fresh_sums(name):
    """The support list (sph/support.py) is kept while every particle moved less than half its
    skin: the accelerations from the kept list equal those from a list built on the spot
    (the pairs it holds beyond the support add zero); a larger move or a removed particle
    rebuilds it."""
    from iceload.sph.formulations import make_formulation
    model, state, form, solver, rng = make_block(
        3, "cubic" if name == "symmetric" else "quartic", seed=11,
        extra={"method.failed_particles": "remove"})
    form = make_formulation(name, model)
    form.allocate(state)
    n = model.num_particles
    state.stress[:] = random_stress(rng, n, 3)
    state.velocity[:] = rng.normal(size=(n, 3))
    form.internal_acceleration(state, solver.nlist, 0.0)
    builds = form.support.builds
    half = 0.5 * form.support.skin
    step = rng.normal(size=(n, 3))
    state.position += 0.8 * half * step / np.linalg.norm(step, axis=1).max()
    form.internal_acceleration(state, solver.nlist, 0.0)
    assert form.support.builds == builds                   # kept
    kept = state.acceleration.copy()
    fresh = make_formulation(name, model)
    fresh.allocate(state)
    fresh.internal_acceleration(state, solver.nlist, 0.0)
    np.testing.assert_allclose(kept, state.acceleration, rtol=0,
                               atol=1e-12 * np.abs(kept).max())
    state.position[0] += 1.5 * half                          # one particle moves far enough
    form.internal_acceleration(state, solver.nlist, 0.0)
    assert form.support.builds == builds + 1
    state.failed[5] = 1                                       # removed from the sums
    form.internal_acceleration(state, solver.nlist, 0.0)
    assert form.support.builds == builds + 2
    assert form.support.pair_n[5] == 0
    j5 = [form.support.pair_j[solver.nlist.offsets[i]:solver.nlist.offsets[i]
                              + form.support.pair_n[i]] for i in range(n)]
    assert not any((js == 5).any() for js in j5)


def test_integer_power_of_the_artificial_stress_matches_pow():
    """momentum_pass applies Gray's (W/W(dp))^n by products over the binary digits of n (no
    pow in the pair loop): equal to x ** n for every allowed n."""
    from numba import njit
    from iceload.sph.physics.renormalized import _power

    @njit
    def power(x, n):
        bits = (float(n & 1), float((n >> 1) & 1), float((n >> 2) & 1), float((n >> 3) & 1),
                float((n >> 4) & 1))
        return _power(x, bits)

    for n in range(1, 32):
        for x in (0.0, 0.3, 0.999, 1.0, 1.7):
            assert power(x, n) == pytest.approx(x ** n, rel=1e-12, abs=1e-300)


def _stabilization(seed, linear):
    """The crushed ice's zero-energy control (sph.generated.symmetric.stabilization_pass) on a perturbed
    cloud: random weights, random (or linear) velocities and a random L."""
    from iceload.records import Kernel, Pairs, Particles, Stabilization
    from iceload.sph.generated.symmetric import stabilization_pass
    rng = np.random.default_rng(seed)
    dx, h = 0.1, 0.12
    g = np.arange(6) * dx
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    x = x + rng.uniform(-0.2, 0.2, x.shape) * dx
    n = len(x)
    offsets, indices = build_csr(x, 2.0 * h)
    pair_n = np.diff(offsets).astype(np.int32)
    mass = rng.uniform(0.8, 1.2, n)
    vol = mass / 900.0
    A = random_matrix(rng, 3, 2.0)
    if linear:
        v = x @ A.T + 0.3
        L = np.broadcast_to(A, (n, 3, 3)).copy()
    else:
        v = rng.normal(size=(n, 3))
        L = rng.normal(size=(n, 3, 3))
    weight = (rng.uniform(size=n) < 0.4).astype(float)
    T, a, p = np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros(n)
    pts = Particles(x, v, mass, mass / vol, vol, np.zeros(n, dtype=np.uint8))
    stabilization_pass(pts, L, Pairs(offsets, indices, pair_n), Kernel(h, CUBIC, 3), weight,
                       1.0e6, Stabilization(T, a, p))
    return mass, v, L, weight, T, a, p


def test_crushed_stabilization_conserves_momentum_and_dissipates():
    """Pair forces antisymmetric (sum m a = 0), the power identity of the dissipation function
    sum f.v + 1/2 sum T:L = -sum power <= 0, and nothing on intact-only neighbourhoods."""
    mass, v, L, weight, T, a, p = _stabilization(3, linear=False)
    f = mass[:, None] * a
    assert np.abs(f.sum(axis=0)).max() < 1e-9 * np.abs(f).max()
    power = (f * v).sum() + 0.5 * np.einsum("nab,nab->", T, L)
    assert power == pytest.approx(-p.sum(), rel=1e-9)
    assert (p >= 0.0).all() and p.sum() > 0.0


def test_crushed_stabilization_is_zero_for_a_linear_field():
    mass, v, L, weight, T, a, p = _stabilization(5, linear=True)
    assert np.abs(a).max() < 1e-9 and np.abs(T).max() < 1e-9 and np.abs(p).max() < 1e-12


def test_smallest_eigenvalue_of_a_symmetric_3x3_matches_numpy():
    from iceload.sph.physics.mls import sym_min_eigenvalue
    rng = np.random.default_rng(7)
    cases = [np.diag([2.0, 2.0, 2.0]), np.diag([0.005, 0.364, 0.63]), np.diag([1.0, 1.0, 3.0])]
    for _ in range(200):
        a = rng.normal(size=(3, 3))
        cases.append(a @ a.T * rng.uniform(1e-3, 1e3))
    for m in cases:
        got = sym_min_eigenvalue(m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2], 3)
        want = np.linalg.eigvalsh(m)[0]
        # near a double eigenvalue the closed form keeps about half the digits: ample for
        # comparing the ratio with R_WELL
        assert got == pytest.approx(want, abs=1e-7 * np.abs(m).max())


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("kernel", ("cubic", "quartic"))
def test_solid_ice_is_well_conditioned_and_a_near_planar_cluster_is_regularised(dim, kernel):
    """The conditioning ratio r = lambda_min(M) / (tr M / d) of every particle of a block
    perturbed by +-0.2 spacing, faces, edges and corners included, is far above R_WELL (so
    the correction of solid ice is M^-T exactly: the test above); the near-planar cluster
    of the ring at 0.125 m (eigenvalues 0.005 / 0.364 / 0.63, det 0.0012 passes DET_MIN)
    gets a correction whose entries are at most d / tr M instead of 1 / 0.005; and the
    correction is continuous where the regularisation starts (r = R_WELL)."""
    from iceload.sph.physics.gradient import DET_MIN, R_WELL, invert_correction
    model, state, form, solver, rng = make_block(dim, kernel, seed=11)
    form.internal_acceleration(state, solver.nlist, 1e-9)
    M = np.linalg.inv(np.transpose(state.correction, (0, 2, 1)))
    if dim == 2:
        M = M[:, :2, :2]
    ev = np.linalg.eigvalsh(0.5 * (M + np.transpose(M, (0, 2, 1))))
    r = ev[:, 0] / ev.mean(axis=1)
    assert r.min() > 3.0 * R_WELL
    if dim == 2:
        return
    rot = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    planar = rot @ np.diag([0.005, 0.364, 0.63]) @ rot.T
    assert np.linalg.det(planar) > DET_MIN
    C = np.zeros((3, 3))
    invert_correction(*planar.ravel(), 3, C)
    mean = np.trace(planar) / 3.0
    shift = mean * (1.0 - 0.005 / mean / R_WELL) ** 2
    assert np.abs(np.linalg.eigvalsh(C)).max() == pytest.approx(1.0 / (0.005 + shift), rel=1e-9)
    assert np.abs(C).max() < 5.0
    assert np.abs(np.linalg.inv(planar)).max() > 100.0      # what it was
    # continuity at r = R_WELL: just above, M^-T; just below, within O(eps) of it
    for eps in (1e-6, -1e-6):
        ratio = R_WELL + eps
        a = 2.0 * ratio / (3.0 - ratio)         # eigenvalues (a, 1, 1): r = 3 a / (a + 2)
        m = rot @ np.diag([a, 1.0, 1.0]) @ rot.T
        invert_correction(*m.ravel(), 3, C)
        np.testing.assert_allclose(C, np.linalg.inv(m).T, rtol=0, atol=1e-6)
