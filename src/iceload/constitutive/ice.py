"""One particle's (or element's) stress update for the study's ice: the constitutive recipe.

Jaumann hypoelastic trial -> J2 radial return with linear hardening -> failure check ->
failed-particle mode (the crushed mode returns to the crushed envelope,
constitutive/crushed.py). Shared by every formulation (SPH and FEM).
"""
from __future__ import annotations

from numba import njit

from .materials import MAT_EP, MAT_FAIL_P1, MAT_FAIL_VM, MAT_G, MAT_K, MAT_YIELD
from .crushed import crushed_return
from .elastic import jaumann_update
from .failure import CRUSHED, KEEP, apply_failed_mode, has_failed
from .plasticity import radial_return


@njit(cache=True, inline="always")
def update_ice_stress(s, L, dt, eps_p, kappa, ev, failed, mat, mode):
    """Advance the Cauchy stress s (3x3, in place) over dt with velocity gradient L.

    Returns (plastic strain increment, crushed strain increment, crushed dissipation per
    unit volume (J/m^3), tr(D), newly_failed). ``failed`` is the flag at the start of the
    step; a failed particle follows ``mode`` (failure.apply_failed_mode, or the crushed
    return with ``kappa``, its equivalent plastic strain since failure, and ``ev``, its
    volumetric strain int tr(D) dt up to the end of this step).
    """
    G = mat[MAT_G]
    K = mat[MAT_K]
    p_old = -(s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
    if failed and mode == CRUSHED:
        trd = jaumann_update(s, L, dt, G, K)
        dk, dw = crushed_return(s, kappa, ev, eps_p, mat)
        return 0.0, dk, dw, trd, False
    if failed and mode != KEEP:
        trd = L[0, 0] + L[1, 1] + L[2, 2]
        apply_failed_mode(s, mode, p_old, trd, dt, K)
        return 0.0, 0.0, 0.0, trd, False
    trd = jaumann_update(s, L, dt, G, K)
    deps = radial_return(s, eps_p, mat[MAT_YIELD], mat[MAT_EP], G)
    newly = False
    if not failed and has_failed(s, mat[MAT_FAIL_P1], mat[MAT_FAIL_VM]):
        newly = True
        apply_failed_mode(s, mode, p_old, trd, dt, K)
    return deps, 0.0, 0.0, trd, newly


@njit(cache=True, inline="always")
def _contract(s, L):
    acc = 0.0
    for a in range(3):
        for b in range(3):
            acc += s[a, b] * L[a, b]
    return acc


@njit(cache=True)   # not inline="always": see the note below
def advance_particle_stress(i, ice, L, dt, vol, law, work):
    """update_ice_stress for particle i of ``ice`` (records.IceFields) with its bookkeeping in
    ``work`` (records.Work): stress work += dt V (sigma_old + sigma_new)/2 : L, plastic work
    += V sigma_y d eps_p (mid-increment yield stress), crushed-layer work += V sigma : d eps_p
    (crushed mode), plastic strain, the crushed state ``ice.crush`` (N, 2: [i, 0] the
    equivalent plastic strain since failure, [i, 1] the volumetric strain int tr(D) dt, kept
    for every particle) and the failure flags. ``law`` (records.Law): material table and
    failed-particle mode. Returns tr(D).

    It is called inside the passes' ``prange`` loops and writes through the records' fields.
    Numba's parallel transform drops such writes when they are visible to it (numba issues
    5872, 7135: a store into an array reached through a namedtuple inside a prange body, or
    inside a function inlined into it at Numba's level, is lost); a compiled call keeps them.
    """
    mat = law.table
    eps_p = ice.eps_p
    crush = ice.crush
    s = ice.sigma[i]
    work0 = _contract(s, L)
    y0 = mat[MAT_YIELD] + mat[MAT_EP] * eps_p[i]
    crush[i, 1] += dt * (L[0, 0] + L[1, 1] + L[2, 2])
    deps, dk, dw, trd, newly = update_ice_stress(s, L, dt, eps_p[i], crush[i, 0], crush[i, 1],
                                                 ice.failed[i] != 0, mat, law.mode)
    work.stress[i] += 0.5 * dt * vol * (work0 + _contract(s, L))
    if deps > 0.0:
        eps_p[i] += deps
        work.plastic[i] += vol * (y0 + 0.5 * mat[MAT_EP] * deps) * deps
    if dk > 0.0:
        crush[i, 0] += dk
        work.crushed[i] += vol * dw
    if newly:
        ice.failed[i] = 1
        ice.newly_failed[i] = 1
    return trd
