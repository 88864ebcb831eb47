"""Conservation and objectivity of the symmetric renormalized SPH step."""
import numpy as np
import pytest

import iceload
from iceload.model.builder import build
from iceload.sph.formulations import make_formulation
from iceload.sph.solver import SPHSolver

FREE = {"environment.gravity": 0.0, "ice.boundary_layers": 0, "ice.length": 1.0,
        "ice.width": 1.0, "structure.diameter": 0.01, "ice.gap": 5.0}


def _solver(dim, overrides=None):
    ov = dict(FREE, **{"case.dimension": dim})
    ov.update(overrides or {})
    case = iceload.load_case("demo", ov)
    model, state, control, structure = build(case)
    form = make_formulation("symmetric", model)
    return case, model, state, control, form, SPHSolver(model, form, 0.2, structure)


@pytest.mark.parametrize("dim", [2, 3])
def test_momentum_conserved_over_steps(dim):
    case, model, state, control, form, solver = _solver(dim)
    rng = np.random.default_rng(1)
    state.velocity[:] = rng.normal(0.0, 2.0, state.velocity.shape)
    if dim == 2:
        state.velocity[:, 2] = 0.0
    p0 = (model.mass[:, None] * state.velocity).sum(axis=0)
    dt = form.stable_dt(state, 0.3, 10.0)
    solver.initialize(state, control, dt)
    for _ in range(200):
        solver.step(state, control, dt)
    assert state.failed.any()          # stresses, plasticity and failure were all active
    p = (model.mass[:, None] * state.velocity).sum(axis=0)
    scale = (model.mass[:, None] * np.abs(state.velocity)).sum()
    assert np.abs(p - p0).max() < 1e-12 * scale


@pytest.mark.parametrize("dim", [2, 3])
def test_rigid_rotation_develops_no_stress(dim):
    """Prescribed rigid rotation of a pre-stressed block: the renormalized gradient gives
    D = 0 exactly and the Jaumann rate rotates the stress, sigma = R sigma0 R^T."""
    case, model, state, control, form, solver = _solver(dim)
    sigma0 = np.array([[1.0e6, 3.0e5, 0.0], [3.0e5, -5.0e5, 0.0], [0.0, 0.0, 2.0e5]])
    if dim == 3:
        sigma0[0, 2] = sigma0[2, 0] = 1.0e5
    state.stress[:] = sigma0
    omega, steps = 20.0, 400
    x0 = state.position.copy()
    c = x0.mean(axis=0)
    dt = 0.3 / (omega * steps)                      # total rotation 0.3 rad
    nlist = solver.search.allocate(state.position)
    for k in range(steps):
        th = omega * (k + 0.5) * dt                 # kinematics at mid-step
        rot = np.array([[np.cos(th), -np.sin(th), 0.0], [np.sin(th), np.cos(th), 0.0],
                        [0.0, 0.0, 1.0]])
        r = (x0 - c) @ rot.T
        state.position[:] = c + r
        state.velocity[:] = np.stack([-omega * r[:, 1], omega * r[:, 0], np.zeros(len(r))], 1)
        nlist = solver.search.update(state.position, nlist)
        form.internal_acceleration(state, nlist, dt)
    th = omega * steps * dt
    rot = np.array([[np.cos(th), -np.sin(th), 0.0], [np.sin(th), np.cos(th), 0.0],
                    [0.0, 0.0, 1.0]])
    expected = rot @ sigma0 @ rot.T
    # explicit Jaumann integration error is O(omega dt) ~ 1e-3 relative to |sigma0|
    assert np.abs(state.stress - expected).max() < 2e-3 * np.abs(sigma0).max()
    assert not state.failed.any()


def test_elastic_energy_balance(bar3d):
    *_, bal, c = bar3d
    assert np.abs(bal).max() < 0.01
