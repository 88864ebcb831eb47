"""Helpers for the verification cases: build a solver on a given particle set and record."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config.loader import load_case
from ..model.builder import build
from ..sph.formulations import make_formulation
from ..sph.solver import sph_solver

ELASTIC = {"ice.material.yield_stress": 1.0e12, "ice.failure.max_principal_stress": 1.0e30,
           "ice.failure.max_shear_stress": 1.0e30, "environment.gravity": 0.0,
           "structure.friction": 0.0, "ice.boundary_layers": 0, "time.ramp": 0.0}


@dataclass
class Check:
    """One verified quantity: computed against expected with a relative tolerance."""
    case: str
    method: str
    quantity: str
    computed: float
    expected: float
    tolerance: float
    note: str = ""
    series: dict = field(default_factory=dict)    # time series for plots

    @property
    def error(self) -> float:
        """Relative error; for an expected 0 the computed value itself (an absolute bound)."""
        return (self.computed - self.expected) / self.expected if self.expected else self.computed

    @property
    def passed(self) -> bool:
        return bool(np.isfinite(self.computed) and abs(self.error) <= self.tolerance)


def make_solver(case, position, boundary=None, velocity=None):
    model, state, control, structure = build(case, position, boundary, velocity)
    solver = sph_solver(model, state, structure,
                        lambda m: make_formulation(case.method.name, m, case.method),
                        case.method.neighbor_skin)
    dt = solver.stable_dt(state, case.time.cfl, float(np.abs(state.velocity).max()) + 1e-3)
    solver.initialize(state, control, dt)
    return model, state, control, solver, dt


def lattice(n, spacing, origin=(0.0, 0.0, 0.0)):
    """Cell-centred lattice of n = (nx, ny, nz) particles (nz = 1 and z = 0 for 2D)."""
    axes = [origin[a] + (np.arange(n[a]) + 0.5) * spacing for a in range(3)]
    if n[2] == 1 and origin[2] == 0.0:
        axes[2] = np.zeros(1)
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)


def run_recording(solver, state, control, dt, t_end, record):
    """Step until the state's time reaches t_end, recording ``record(state)`` after each
    step; returns the times and the records as arrays."""
    t, y = [], []
    while state.t < t_end:
        solver.step(state, control, dt)
        t.append(state.t)
        y.append(record(state))
    return np.array(t), np.array(y)


def recent_mean(values, dt, span=1.0e-3) -> float:
    """The mean of a per-step history over its last ``span`` seconds (a load at failure read
    through the rattle of penalty contact, as the runner filters loads)."""
    return float(np.mean(values[-max(1, int(round(span / dt))):]))


def period_from_crossings(t, y):
    """Mean period from the upward and downward zero crossings of y(t) - mean(y)."""
    y = y - 0.5 * (y.max() + y.min())
    s = np.sign(y)
    idx = np.nonzero(s[1:] != s[:-1])[0]
    if len(idx) < 3:
        return np.nan
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return 2.0 * float(np.mean(np.diff(tc)))


def base_case(method, overrides):
    return load_case("demo", {**ELASTIC, "method.name": method, **overrides})
