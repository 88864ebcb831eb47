"""Blow-up detection: NaN/inf, particles escaping the domain, runaway speed or energy."""
from __future__ import annotations

import numpy as np

from ..errors import SimulationBlowup


def check_state(model, state, energy: dict) -> None:
    """Raise SimulationBlowup with a message naming what went wrong and when."""
    where = f"at t = {state.t:.6g} s (step {state.step})"
    if not (np.isfinite(state.position).all() and np.isfinite(state.velocity).all()
            and np.isfinite(state.stress).all()):
        bad = int((~np.isfinite(state.velocity).all(axis=1)).sum())
        raise SimulationBlowup(f"non-finite positions/velocities/stresses {where} "
                               f"({bad} particles with non-finite velocity)")
    lo, hi = model.bounds
    out = ((state.position < lo) | (state.position > hi)).any(axis=1)
    if out.any():
        raise SimulationBlowup(f"{int(out.sum())} particles escaped the domain {where}")
    speed = np.sqrt((state.velocity ** 2).sum(axis=1)).max()
    limit = 0.5 * model.material.sound_speed
    if speed > limit:
        raise SimulationBlowup(f"particle speed {speed:.3g} m/s exceeds half the P-wave speed "
                               f"({limit:.3g} m/s) {where}")
    supplied = energy["kinetic0"] + abs(energy["external_work"]) + abs(energy["contact_work"])
    total = energy["kinetic"] + abs(energy["internal"])
    if total > 10.0 * supplied + 1.0:
        raise SimulationBlowup(f"energy grows without bound {where}: kinetic + internal = "
                               f"{total:.4g} J against {supplied:.4g} J supplied")
