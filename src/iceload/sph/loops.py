"""The updated-Lagrangian SPH passes of the symmetric formulation (gather form, one thread per
particle).

The pair passes' loops are generated drivers (sph/drivers.py, sph/_gather.py), their physics
the pure functions of sph/pairs.py; the functions here build each pass's data and call its
driver. The per-particle passes (corrected stress, artificial stress) are loops of their own.
Each thread writes only its own particle i, so the results do not depend on thread
scheduling. ``skip`` marks particles that left the sums (failure.leaving_sums).

Support list. The pair sums run over the support list (sph/support.py): the neighbours
within the support plus a thin inner skin, kept between steps, so that the pair loops have no
distance test. The pair loops have neither a branch nor a store, a form LLVM can vectorise
(gathers, packed square roots and divisions); they are compiled scalar (iceload/jit.py: the
vectorised code was no faster, and from Numba's cache up to 2.5x slower). The kernel
gradient is re-computed in the momentum pass rather than stored (no memory for it).
A pair that came to coincide after the list was built (r = 0) gets r floored at 1e-12 h: its
x_i - x_j = 0, so it adds nothing.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..constitutive.materials import MAT_C
from ._gather import (deformation_gather, momentum_art_gather, momentum_gather, reach_gather,
                      stabilization_gather)
from .kernels import kernel_constants
from .pairs import SB_MASS, SB_P, SB_RHO, SB_V, SB_VOL, SB_WIDTH, SB_X  # noqa: F401
from .physics.artificial_stress import artificial_stress_tensor


def deformation_stress_pass(pts, pairs, kern, ice, law, dt, out, work):
    """Per particle: correction matrix, velocity gradient, density, stress update, failure.

    Records (records.py): pts Particles, pairs Pairs, kern Kernel, ice IceFields (updated),
    law Law, out Gradients (C_i, L_i), work Work (accumulated).

    M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij, C_i = M_i^{-T} (physics/gradient.py),
    L_i = sum_j V_j (v_j - v_i) (x) C_i grad_i W_ij,
    sigma_i from constitutive/ice.update_ice_stress. Accumulates the stress work
    V_i sigma:D dt in work.stress, the plastic work in work.plastic and the crushed-layer work
    in work.crushed (J); ice.crush the crushed state (constitutive/crushed.py). The density is
    advanced afterwards, in corrected_stress_pass, so that every particle here reads
    start-of-step volumes ``pts.vol`` = m / rho (no dependence on the order of the threads).
    The sums run over the support list (pairs: sph/support.py); the physics is
    sph/pairs.deformation_*, the loop the generated deformation_gather (sph/drivers.py).
    """
    inv_h, cg, _, _ = kernel_constants(kern.h, kern.kind, kern.dim)
    data = (pts.x, pts.v, pts.vol, inv_h, cg, 1e-12 * kern.h, kern.kind, kern.dim,
            out.correction, out.velocity_gradient, ice.sigma, ice.eps_p, ice.crush, ice.failed,
            ice.newly_failed, law.table, law.mode, dt, work.stress, work.plastic, work.crushed)
    deformation_gather(pairs, pts.skip, data)


def stabilization_pass(pts, L, pairs, kern, weight, coef, out):
    """Zero-energy-mode control of the crushed (failed) ice, the MLS formulation's rate form
    (sph/mls_loops.mls_stabilization_pass) on the symmetric formulation's L, x_ij = x_j - x_i:

        delta_ij = (v_j - v_i) - 0.5 (L_i + L_j) x_ij,
        eta_ij = max(w_i, w_j) coef V_i V_j W_ij / (|x_ij|^2 + CRUSHED_ETA2 h^2),

    w the per-particle ``weight`` (1 for crushed particles, 0 for intact ones, so that intact
    ice keeps the plain formulation). The force is minus the gradient of the dissipation
    function Phi = 1/4 sum_ij eta_ij |delta_ij|^2: its pair part f_i = sum_j eta_ij delta_ij
    (out.force = f_i / m_i, m/s^2) and T_i = sum_j eta_ij delta_ij (x) x_ij (T_out, N m), which the momentum pass
    carries as the stress sigma_i - T_i / (2 V_i) (the adjoint of L, as V_i sigma_i is);
    power_i = 1/2 sum_j eta_ij |delta_ij|^2 >= 0 (W) is its dissipation. Zero for every linear
    velocity field; linear and angular momentum are conserved. A particle with no weight in
    its support is left at zero (a first gather finds out, the second is the sum; the
    physics: sph/pairs.stabilization_*).
    Records: pts Particles, pairs Pairs, kern Kernel, out Stabilization (T_i, a_i, power_i)."""
    n = pts.x.shape[0]
    inactive = np.empty(n, dtype=np.uint8)
    reach_gather(pairs, pts.skip, (weight, pts.skip, inactive))
    inv_h, _, cw, _ = kernel_constants(kern.h, kern.kind, kern.dim)
    data = (pts.x, pts.v, pts.mass, pts.vol, weight, L.reshape((L.shape[0], 9)), inv_h, cw,
            kern.kind, coef, kern.h, out.tensor, out.force, out.power)
    stabilization_gather(pairs, inactive, data)


@njit(cache=True, parallel=True)
def corrected_stress_pass(sigma, C, L, x, v, mass, rho, dt, Q, vol, T, nb):
    """Density rho_i <- rho_i exp(-tr(L_i) dt), volume V_i = m_i / rho_i,
    Q_i = (sigma_i - T_i / (2 V_i)) C_i (the stress carried into the variationally consistent
    pair term; T the stabilisation tensor of stabilization_pass, (0, 3, 3) = none) and the
    neighbour record nb[i] (the SB_* columns: x_i, v_i, m_i, rho_i, V_i and P_i = V_i Q_i,
    what the momentum pass gathers from the neighbours).

    Why one row: momentum_pass reads 18 numbers of each pair's far end j; from six arrays
    they lie on about eight cache lines, from one row on two or three. What it gains depends
    on the machine's load (benchmarks/README.md, "Packed neighbour records")."""
    with_t = T.shape[0] > 0
    for i in prange(sigma.shape[0]):
        rho[i] *= math.exp(-(L[i, 0, 0] + L[i, 1, 1] + L[i, 2, 2]) * dt)
        vi = mass[i] / rho[i]
        vol[i] = vi
        half_inv_v = 0.5 / vi
        row = nb[i]
        for a in range(3):
            for b in range(3):
                q = (sigma[i, a, 0] * C[i, 0, b] + sigma[i, a, 1] * C[i, 1, b]
                     + sigma[i, a, 2] * C[i, 2, b])
                if with_t:
                    q -= half_inv_v * (T[i, a, 0] * C[i, 0, b] + T[i, a, 1] * C[i, 1, b]
                                       + T[i, a, 2] * C[i, 2, b])
                Q[i, a, b] = q
                row[SB_P + 3 * a + b] = vi * q
            row[SB_X + a] = x[i, a]
            row[SB_V + a] = v[i, a]
        row[SB_MASS] = mass[i]
        row[SB_RHO] = rho[i]
        row[SB_VOL] = vi


def _never(n: int) -> np.ndarray:
    """A skip mask that skips nothing."""
    return np.zeros(n, dtype=np.uint8)


def momentum_pass(nb, Q, pairs, kern, law, visc, art, out):
    """Per particle, with e_ij = grad_i W_ij and Q = sigma C, P = V Q (corrected_stress_pass):

    a_i = sum_j [ V_j (Q_i + Q_j) e_ij / rho_i - m_j Pi_ij e_ij + m_j (R_i + R_j) f_ij^n e_ij ]

    (V_j / rho_i = m_j / (rho_i rho_j)). The stress term is the adjoint of the renormalized
    velocity gradient of deformation_stress_pass (Bonet & Lok 1999): antisymmetric in (i, j),
    so linear momentum is conserved, and its power is minus the stress power sum V sigma:D, so
    the semi-discrete energy balance is exact. It is summed as
    (Q_i sum_j V_j e_ij + sum_j P_j e_ij) / rho_i: 12 multiply-adds a pair instead of 21.
    The viscosity uses the plain kernel gradient:
    visc_power_i = 0.5 m_i sum_j m_j Pi_ij v_ij . e_ij >= 0 (W) is always a dissipation.
    The last term is Gray's artificial stress (art_eps > 0; f_ij = W_ij / W(dp); R from
    artificial_stress_pass); its exponent n is an integer (Gray's 4 by default), applied by
    multiplications: pow is a library call that would keep the loop scalar.
    The pairs are the support list (module docstring): a skipped particle has none. The test
    on art_eps is outside the pair loops (a branch on it inside kept the loop from being
    vectorised, when it was; iceload/jit.py).
    nb (N, SB_WIDTH): the neighbour records of corrected_stress_pass (x, v, m, rho, V, P).
    Records: pairs Pairs, kern Kernel, law Law (its table), visc Viscosity,
    art ArtificialStress, out Rates (acc_i, visc_power_i).
    """
    h = kern.h
    inv_h, cg, cw, _ = kernel_constants(h, kern.kind, kern.dim)
    n = art.n
    data = (nb, Q, out.acc, out.power, h, inv_h, cg, kern.kind, law.table[MAT_C], visc.alpha,
            visc.beta, 1e-12 * h, cw, 1.0 / art.w_dp, float(n & 1), float((n >> 1) & 1),
            float((n >> 2) & 1), float((n >> 3) & 1), float((n >> 4) & 1), art.R)
    # every particle's row is written; a skipped one has no pairs in the support list
    if art.eps > 0.0:
        momentum_art_gather(pairs, _never(nb.shape[0]), data)
    else:
        momentum_gather(pairs, _never(nb.shape[0]), data)


@njit(cache=True, parallel=True)
def artificial_stress_pass(sigma, rho, eps, R):
    for i in prange(sigma.shape[0]):
        artificial_stress_tensor(sigma[i], rho[i], eps, R[i])
