"""One particle's (or element's) stress update for the study's ice: the constitutive recipe.

Jaumann hypoelastic trial -> J2 radial return with linear hardening -> failure check ->
failed-particle mode. Shared by every formulation (SPH and FEM).
"""
from __future__ import annotations

from numba import njit

from ..model.materials import MAT_EP, MAT_FAIL_P1, MAT_FAIL_VM, MAT_G, MAT_K, MAT_YIELD
from .elastic import jaumann_update
from .failure import KEEP, apply_failed_mode, has_failed
from .plasticity import radial_return


@njit(cache=True, inline="always")
def update_ice_stress(s, L, dt, eps_p, failed, mat, mode):
    """Advance the Cauchy stress s (3x3, in place) over dt with velocity gradient L.

    Returns (plastic strain increment, tr(D), newly_failed). ``failed`` is the flag at the
    start of the step; a failed particle follows ``mode`` (failure.apply_failed_mode).
    """
    G = mat[MAT_G]
    K = mat[MAT_K]
    p_old = -(s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
    if failed and mode != KEEP:
        trd = L[0, 0] + L[1, 1] + L[2, 2]
        apply_failed_mode(s, mode, p_old, trd, dt, K)
        return 0.0, trd, False
    trd = jaumann_update(s, L, dt, G, K)
    deps = radial_return(s, eps_p, mat[MAT_YIELD], mat[MAT_EP], G)
    newly = False
    if not failed and has_failed(s, mat[MAT_FAIL_P1], mat[MAT_FAIL_VM]):
        newly = True
        apply_failed_mode(s, mode, p_old, trd, dt, K)
    return deps, trd, newly
