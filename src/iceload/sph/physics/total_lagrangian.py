"""Small pure helpers of the total Lagrangian SPH formulation (FORM 8).

- ``inverse3``: determinant and inverse of a 3x3 matrix given by its entries (returned as a
  tuple, so the loop drivers keep everything in registers);
- ``youngs_modulus(K, G)``: E = 9 K G / (3 K + G), the stiffness of the hourglass penalty;
- ``hourglass_coefficient``: kappa_ij = stab E V0_i V0_j W0(r0) / r0^2 (N/m), Ganzenmueller
  (2015) / LAMMPS TLSPH scaling of the zero-energy-mode penalty (see sph/passes.TL_FORCE);
- ``green_strain_norm``: |E|_F of the Green-Lagrange strain E = (F^T F - I) / 2, the measure of
  how far a particle has deformed from its reference (zero under any rotation);
- ``hourglass_weight``: the share of the intact elastic stiffness that the hourglass penalty
  of a particle's bonds carries, from its state (below).
"""
from __future__ import annotations

from numba import njit

from ...constitutive.crushed import crushed_envelope
from ...constitutive.failure import CRUSHED, KEEP
from ...constitutive.materials import (MAT_CRUSH_CAP, MAT_CRUSH_M, MAT_CRUSH_QR, MAT_CRUSH_SOFT,
                                       MAT_EP, MAT_G, MAT_K, MAT_YIELD)
from ...constitutive.plasticity import von_mises

# a stress within this fraction of its yield (or crushed) envelope is on it: flowing
ON_ENVELOPE = 1.0e-6


@njit(cache=True, inline="always")
def inverse3(a00, a01, a02, a10, a11, a12, a20, a21, a22):
    """(det A, A^-1 row by row). Returns det = 0 and zeros if A is singular (det == 0)."""
    c00 = a11 * a22 - a12 * a21
    c01 = a12 * a20 - a10 * a22
    c02 = a10 * a21 - a11 * a20
    det = a00 * c00 + a01 * c01 + a02 * c02
    if det == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    s = 1.0 / det
    # A^-1 = adj(A) / det, adj(A)[a, b] = cofactor[b, a]
    return (det,
            c00 * s, (a02 * a21 - a01 * a22) * s, (a01 * a12 - a02 * a11) * s,
            c01 * s, (a00 * a22 - a02 * a20) * s, (a02 * a10 - a00 * a12) * s,
            c02 * s, (a01 * a20 - a00 * a21) * s, (a00 * a11 - a01 * a10) * s)


def youngs_modulus(bulk_modulus: float, shear_modulus: float) -> float:
    """E = 9 K G / (3 K + G) (Pa)."""
    K, G = bulk_modulus, shear_modulus
    return 9.0 * K * G / (3.0 * K + G)


@njit(cache=True, inline="always")
def hourglass_coefficient(stab, E, vol0_i, vol0_j, w0, r0):
    """kappa_ij = stab * E * V0_i V0_j W0_ij / r0^2 (N/m: Pa m^6 m^-3 m^-2)."""
    return stab * E * vol0_i * vol0_j * w0 / (r0 * r0)


@njit(cache=True, inline="always")
def green_strain_norm(F):
    """|E|_F, E = (F^T F - I) / 2, of a 3x3 deformation gradient (dimensionless)."""
    acc = 0.0
    for a in range(3):
        for b in range(a, 3):
            c = F[0, a] * F[0, b] + F[1, a] * F[1, b] + F[2, a] * F[2, b]
            e = 0.5 * (c - (1.0 if a == b else 0.0))
            acc += e * e if a == b else 2.0 * e * e
    return acc ** 0.5


@njit(cache=True, inline="always")
def hourglass_weight(s, eps_p, kappa, failed, mat, mode):
    """The factor (0-1) on the hourglass stiffness stab * E of a particle's bonds: the penalty
    stands in for the material's elastic stiffness against the modes the particle sums do
    not see, so it follows the material's tangent stiffness. 1 for elastic intact ice;
    E_t / E = E_p / (E + E_p) for intact ice flowing on its yield surface (J2 with linear
    hardening: its uniaxial tangent; 0 for perfect plasticity); for crushed ice 0 while it
    flows on its envelope (crushed.py: perfectly plastic there) and 1 below it; for failed
    ice in the modes without a stress (zero_stress, remove, pressure_only) 0, as before;
    failed ice in the ``keep`` mode is weighted as intact ice.
    Both ends' weights multiply a bond's coefficient, so the force stays antisymmetric.
    s: Cauchy stress (3x3), eps_p: intact plastic strain, kappa: plastic strain since
    failure, mat: the material table, mode: the failed-particle mode."""
    q = von_mises(s)
    if failed and mode != KEEP:          # a failed particle in KEEP goes on as intact ice
        if mode != CRUSHED:
            return 0.0
        p = -(s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
        ks = mat[MAT_CRUSH_SOFT]
        d = 1.0 if ks <= 0.0 else min(1.0, kappa / ks)
        q_lim = crushed_envelope(p, d, mat[MAT_YIELD] + mat[MAT_EP] * eps_p, mat[MAT_CRUSH_QR],
                                 mat[MAT_CRUSH_M], mat[MAT_CRUSH_CAP])
        return 0.0 if q >= (1.0 - ON_ENVELOPE) * q_lim else 1.0
    ep = mat[MAT_EP]
    if q >= (1.0 - ON_ENVELOPE) * (mat[MAT_YIELD] + ep * eps_p):
        G = mat[MAT_G]
        K = mat[MAT_K]
        E = 9.0 * K * G / (3.0 * K + G)
        return ep / (E + ep)
    return 1.0
