"""Crushing against a wall (docs/crushing.md): a plane-strain ice strip of thickness h
driven at the study's drift speed onto a rigid frictionless wall, free above and below.

- Failure off, perfectly plastic J2 ice: the strip carries F/h = 2 sigma_y / sqrt(3) (the
  plane-strain strength of a Mises material: s_zz = 0, p = sigma/2, q = sqrt(3) sigma / 2).
- Crushed model: the ice fails at once (failure stresses of 1 kPa) and is crushed ice
  throughout; steady isochoric flow against the wall is the same homogeneous state with the
  crushed envelope q = q_r + M p, so the strip carries the plateau
  F/h = 2 q_r / (sqrt(3) - M) (constitutive.crushed.plane_strain_plateau), and must keep it:
  the mean over the second 0.1 s within 10 % of the mean over the first (no decay as the
  crushed layer extrudes), over the 0.2 s that start 0.05 s after the ramp's end.

F is the wall's reaction per metre of width (the 2D loads), h the initial thickness; the
plateau is the mean of the per-step reaction over its window (the drive reaches the drift
speed over ``time.ramp``).
"""
from __future__ import annotations

import math

import numpy as np

from ..constitutive.crushed import plane_strain_plateau
from ..constitutive.crushed_parameters import drucker_prager_slope
from .common import Check, base_case, make_solver

THICKNESS = 0.5
SIGMA_Y = 2.5e6


def _strip(method, dx, overrides, t_end, sample=1.0e-3):
    case = base_case(method, {"case.dimension": 2, "ice.spacing": dx, "ice.length": 2.0,
                              "ice.thickness": THICKNESS, "ice.boundary_layers": 2,
                              "time.ramp": 0.1, "time.end": t_end,
                              "structure.friction": 0.0, **overrides})
    model, state, control, solver, dt = make_solver(case, None)
    t, f = [], []
    impulse, t_last = 0.0, 0.0
    structure = solver.structure
    while state.t < t_end:
        dts = solver.stable_dt(state, case.time.cfl, float(np.abs(state.velocity).max()))
        solver.step(state, control, dts)
        impulse += structure.reaction(state)[0] * dts
        if state.t - t_last >= sample:
            t.append(state.t)
            f.append(impulse / (state.t - t_last))
            impulse, t_last = 0.0, state.t
    return case, np.array(t), np.array(f), state


def _window_mean(t, f, a, b):
    sel = (t > a) & (t <= b)
    return float(f[sel].mean()) if sel.any() else math.nan


def indentation_checks(method="symmetric", dx=0.05, plastic_end=0.5, crushed_end=0.35):
    """The perfectly plastic strip (mean over its last 0.2 s, once the pile-up at the wall has
    settled), and the crushed strip's plateau and its decay over the 0.2 s that start 0.05 s
    after the ramp (later the pile of crushed ice at the wall changes the geometry that the
    homogeneous solution assumes)."""
    plastic = {"ice.material.yield_stress": SIGMA_Y, "ice.material.tangent_modulus": 0.0,
               "ice.failure.max_principal_stress": 1.0e12,
               "ice.failure.max_shear_stress": 1.0e12}
    case, t, f, _ = _strip(method, dx, plastic, plastic_end)
    a, b = plastic_end - 0.2, plastic_end
    ph = _window_mean(t, f, a, b) / THICKNESS
    out = [Check("indentation, plastic strip (2D)", method, "F/h (Pa)", ph,
                 2.0 * SIGMA_Y / math.sqrt(3.0), 0.05,
                 f"dx = {dx} m, perfectly plastic sigma_y = {SIGMA_Y:g} Pa, failure off; mean "
                 f"over t = {a:g}-{b:g} s", {"time": t, "F_per_h": f / THICKNESS})]
    crushed = {"ice.material.yield_stress": SIGMA_Y, "ice.material.tangent_modulus": 0.0,
               "ice.failure.max_principal_stress": 1.0e3,
               "ice.failure.max_shear_stress": 1.0e3, "method.failed_particles": "crushed"}
    case, t, f, state = _strip(method, dx, crushed, crushed_end)
    c = case.ice.crushed
    expected = plane_strain_plateau(c.residual_strength, drucker_prager_slope(c.friction_angle))
    a, b = crushed_end - 0.2, crushed_end
    early = _window_mean(t, f, a, a + 0.1) / THICKNESS
    late = _window_mean(t, f, a + 0.1, b) / THICKNESS
    plateau = 0.5 * (early + late)
    out.append(Check("indentation, crushed strip (2D)", method, "F/h (Pa)", plateau, expected,
                     0.10, f"dx = {dx} m, q_r = {c.residual_strength:g} Pa, phi = "
                     f"{c.friction_angle:g} deg, all ice crushed ({state.failed.mean():.0%} "
                     f"failed); mean over t = {a:g}-{b:g} s",
                     {"time": t, "F_per_h": f / THICKNESS}))
    out.append(Check("indentation, crushed strip (2D)", method, "late/early plateau - 1",
                     late / early - 1.0 if early else math.nan, 0.0, 0.10,
                     f"means over t = {a + 0.1:g}-{b:g} s ({late:.4g} Pa) and "
                     f"{a:g}-{a + 0.1:g} s ({early:.4g} Pa): the plateau does not decay"))
    return out
