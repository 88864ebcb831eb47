import numpy as np
import pytest

import iceload
from iceload.model.builder import build
from iceload.sph.formulations import make_formulation
from iceload.sph.solver import SPHSolver

ELASTIC = {"ice.material.yield_stress": 1.0e12, "ice.failure.max_principal_stress": 1.0e30,
           "ice.failure.max_shear_stress": 1.0e30, "environment.gravity": 0.0,
           "structure.friction": 0.0, "ice.boundary_layers": 0}


def bar_impact(dim=3, length=1.0, width=0.1, spacing=0.025, v0=1.0, wall_radius=100.0,
               t_end=None, overrides=None):
    """Elastic bar (length along x) hitting a flat rigid wall at x = -wall_radius.

    In 3D the wall is the surface of a column of radius ``wall_radius`` (flat to 1e-5 m over
    the bar's width); in 2D the column is a flat wall. Returns (model, state, times, Fx, energy
    balance errors, c_expected).
    """
    ov = dict(ELASTIC)
    ov.update({"case.dimension": dim, "ice.spacing": spacing,
               "structure.diameter": 2.0 * wall_radius, "ice.gap": 0.0})
    ov.update(overrides or {})
    case = iceload.load_case("demo", ov)
    nx = int(round(length / spacing))
    nw = int(round(width / spacing))
    xs = -wall_radius - (np.arange(nx)[::-1] + 0.5) * spacing
    ws = (np.arange(nw) - 0.5 * (nw - 1)) * spacing
    if dim == 3:
        X, Y, Z = np.meshgrid(xs, ws, ws, indexing="ij")
        pos = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    else:
        X, Y = np.meshgrid(xs, ws, indexing="ij")
        pos = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    vel = np.zeros_like(pos)
    vel[:, 0] = v0
    model, state, control, structure = build(case, pos, None, vel)
    form = make_formulation(case.method.name, model)
    solver = SPHSolver(model, form, case.method.neighbor_skin, structure)
    E, nu, rho = 5.0e9, 0.33, 900.0
    c = np.sqrt(E / rho) if dim == 3 else np.sqrt(E / (rho * (1 - nu ** 2)))
    t_end = t_end or 1.6 * length / c * 2
    dt = form.stable_dt(state, case.time.cfl, v0)
    solver.initialize(state, control, dt)
    from iceload.simulation.runner import EnergyAccount
    account = EnergyAccount(model, state, solver)
    times, fx, bal = [], [], []
    while state.t < t_end:
        solver.step(state, control, dt)
        times.append(state.t)
        fx.append(-state.contact_force[:, 0].sum())
        bal.append(account(state)["balance_error"])
    return model, state, np.array(times), np.array(fx), np.array(bal), c


@pytest.fixture(scope="session")
def bar3d():
    return bar_impact(dim=3)
