"""Failure criteria and what a failed particle does (the LS-DYNA IEROD-like modes).

A particle fails when its max principal stress (tension positive) reaches
``max_principal_stress`` or its von Mises stress reaches sqrt(3) * ``max_shear_stress``.
The modes are the entries of the registry (iceload/failure_modes.py), whose integer codes the
compiled stress update branches on: KEEP - flagged only; ZERO_STRESS - carries no stress,
stays in the sums; REMOVE - no stress and leaves every SPH sum; PRESSURE_ONLY - keeps a
compressive pressure p = max(0, p - K tr(D) dt) and no deviatoric or tensile stress;
CRUSHED - a granular solid without tension whose strength rises with the pressure
(constitutive/crushed.py; handled in constitutive/ice.py, not here). ``leaving_sums`` is the
one skip mask of the SPH formulations: which failed particles leave the sums, as the
mode's entry says.
"""
from __future__ import annotations

import math

from numba import njit

import numpy as np

from ..failure_modes import BY_CODE, BY_NAME, failure_mode
from .crushed import rubble
from .plasticity import von_mises

# the registry's codes, as the compiled update sees them (module constants Numba freezes)
KEEP = BY_NAME["keep"].code
ZERO_STRESS = BY_NAME["zero_stress"].code
REMOVE = BY_NAME["remove"].code
PRESSURE_ONLY = BY_NAME["pressure_only"].code
CRUSHED = BY_NAME["crushed"].code


def failed_mode_code(mode) -> int:
    return failure_mode(mode).code


def leaving_sums(code: int, failed: np.ndarray, crush: np.ndarray,
                 out: np.ndarray) -> np.ndarray:
    """out[i] = 1 for the particles that leave the SPH sums under failure mode ``code``
    (its registry entry's ``leaves_sums``: never, every failed particle, or the failed
    particles that have loosened into rubble), else 0; returns ``out``."""
    rule = BY_CODE[code].leaves_sums
    if rule == "failed":
        out[:] = failed
    elif rule == "rubble":
        rubble(failed, crush, out)
    else:
        out[:] = 0
    return out


@njit(cache=True, inline="always")
def max_principal(s) -> float:
    """Largest eigenvalue of a symmetric 3x3 tensor (closed form, Smith 1961)."""
    p1 = s[0, 1] ** 2 + s[0, 2] ** 2 + s[1, 2] ** 2
    q = (s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
    if p1 <= 1e-30 * (s[0, 0] ** 2 + s[1, 1] ** 2 + s[2, 2] ** 2 + 1e-300):
        return max(s[0, 0], max(s[1, 1], s[2, 2]))
    a = s[0, 0] - q
    b = s[1, 1] - q
    c = s[2, 2] - q
    p2 = a * a + b * b + c * c + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    if p == 0.0:
        return q
    # det((s - qI)/p) / 2
    det = (a * (b * c - s[1, 2] * s[1, 2]) - s[0, 1] * (s[0, 1] * c - s[1, 2] * s[0, 2])
           + s[0, 2] * (s[0, 1] * s[1, 2] - b * s[0, 2]))
    r = det / (2.0 * p * p * p)
    r = min(1.0, max(-1.0, r))
    phi = math.acos(r) / 3.0
    return q + 2.0 * p * math.cos(phi)


@njit(cache=True, inline="always")
def has_failed(s, max_principal_stress, max_vm_stress) -> bool:
    return max_principal(s) >= max_principal_stress or von_mises(s) >= max_vm_stress


@njit(cache=True, inline="always")
def apply_failed_mode(s, mode, p_old, trd, dt, K):
    """Stress of a failed particle after this step's update (in place); KEEP and CRUSHED
    leave it as it is (the crushed return is constitutive/crushed.crushed_return)."""
    if mode == KEEP or mode == CRUSHED:
        return
    if mode == PRESSURE_ONLY:
        p = max(0.0, p_old - K * trd * dt)
        for a in range(3):
            for b in range(3):
                s[a, b] = -p if a == b else 0.0
        return
    for a in range(3):
        for b in range(3):
            s[a, b] = 0.0
