"""Consistency checks: the patch test (exact velocity gradient of a linear field on an
irregular cloud with free surfaces) and momentum conservation of the internal forces."""
from __future__ import annotations

import numpy as np

from ..model.builder import build
from ..sph.formulations import make_formulation
from ..sph.solver import SPHSolver
from .common import Check, base_case

FREE = {"ice.length": 1.0, "ice.width": 1.0, "structure.diameter": 0.01, "ice.gap": 5.0}


def _block(method, dim, seed=0):
    case = base_case(method, {**FREE, "case.dimension": dim})
    model, state, control, structure = build(case)
    rng = np.random.default_rng(seed)
    pert = rng.uniform(-0.2, 0.2, state.position.shape) * model.spacing
    if dim == 2:
        pert[:, 2] = 0.0
    state.position += pert
    form = make_formulation(method, model)
    solver = SPHSolver(model, form, 0.2, structure)
    return model, state, control, form, solver, rng


def patch_checks(method="symmetric"):
    out = []
    for dim in (2, 3):
        model, state, control, form, solver, rng = _block(method, dim)
        A = rng.normal(size=(3, 3))
        if dim == 2:
            A[2, :] = 0.0
            A[:, 2] = 0.0
        state.velocity[:] = state.position @ A.T
        solver.nlist = solver.search.allocate(state.position)
        form.allocate(state)
        dt = 1e-9
        form.internal_acceleration(state, solver.nlist, dt)
        G, K = model.material.shear_modulus, model.material.bulk_modulus
        D = 0.5 * (A + A.T)
        ref = dt * (2 * G * D + (K - 2 * G / 3) * np.trace(D) * np.eye(3))
        err = float(np.abs(state.stress - ref).max() / np.abs(ref).max())
        out.append(Check(f"patch test ({dim}D)", method, "max rel. stress-rate error", err,
                         0.0, 1e-9, f"{model.num_particles} particles, +-0.2 dx perturbation, "
                                    "free surfaces included"))
    return out


def conservation_checks(method="symmetric"):
    out = []
    for dim in (2, 3):
        model, state, control, form, solver, rng = _block(method, dim, seed=1)
        state.velocity[:] = rng.normal(0.0, 2.0, state.velocity.shape)
        if dim == 2:
            state.velocity[:, 2] = 0.0
        m = model.mass[:, None]
        p0 = (m * state.velocity).sum(axis=0)
        dt = solver.stable_dt(state, 0.3, 10.0)
        solver.initialize(state, control, dt)
        for _ in range(100):
            solver.step(state, control, dt)
        p = (m * state.velocity).sum(axis=0)
        scale = float((m * np.abs(state.velocity)).sum())
        out.append(Check(f"momentum conservation ({dim}D)", method,
                         "|sum m v - p0| / sum m|v|", float(np.abs(p - p0).max()) / scale, 0.0,
                         1e-12, "100 steps, random velocities, plasticity and failure active"))
    return out
