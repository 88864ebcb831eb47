"""MLS-based SPH (LS-DYNA FORM 12; Dilts 1999, 2000; Yreux 2018) for elastic-plastic ice.

Updated Lagrangian: current configuration, the solver's shared Verlet list, constant h.

Shape functions (sph/physics/mls.py): linear MLS with the shifted basis p(y) = [1, y]^T,
y = x_j - x_i, weights w_ij = V_j W(|y|, h) (self term j = i included), moment matrix
M_i = sum_j w_ij p p^T; direct ("synchronised") gradient grad psi_j(x_i) = rows 1..3 of
M_i^{-1} p(y_j) w_ij = S_i^{-1} (y_j - ybar_i) w_ij (S_i the weighted covariance of the
neighbourhood), exactly linear-consistent: sum_j grad psi_j = 0, sum_j y_j (x) grad psi_j = I.
2D plane strain uses the x-y (3 x 3) version of M. The QL regularisation acts only where the
neighbourhood is ill-conditioned (lambda_min(S)/(tr S/dim) < 0.1: single layers, lines,
few-particle fragments), lambda = QL (tr M2/dim)(1 - r/0.1)^2, so every well-posed
neighbourhood - free surfaces, edges and corners included - is exact (patch test to round-off);
an isolated particle falls back to the constant basis (grad psi = 0). M_i^{-1} is stored per
particle (state.own.minv, (N, 4, 4)); grad psi is recomputed on the fly.

Passes, every step (sph/passes.py, MLS_*):
1. volume: V_i^n = m_i / rho_i^n (state.own.volume0), the weights of this step;
2. deformation_stress: M_i^{-1}, L_i = sum_j (v_j - v_i) (x) grad psi_j(x_i), stress update
   (constitutive/ice.update_ice_stress: Jaumann, J2 return, failure), stress/plastic work;
3. density: rho_i <- rho_i exp(-tr(L_i) dt), V_i = m_i / rho_i (after the gather pass);
4. stabilization: zero-energy-mode control (ISTAB = 0, rate form) on
   delta_ij = (v_j - v_i) - 0.5 (L_i + L_j)(x_j - x_i) with
   eta_ij = c E tau V_i V_j W_ij / (|x_ij|^2 + 0.01 h^2), c = ``stabilization``,
   E = 9KG/(3K+G), tau = dt_length / c_p; the force is minus the gradient of the dissipation
   function Phi = 1/4 sum_ij eta_ij |delta_ij|^2 (pair part + a tensor T_i carried by the
   adjoint force), so it is exactly dissipative (visc_power_i = 1/2 sum_j eta_ij |delta_ij|^2),
   and conserves linear and angular momentum; plus Monaghan viscosity as in the symmetric form;
5. force: adjoint (Galerkin) form f_i = -sum_k (V_k sigma_k - T_k/2) . grad psi_i(x_k), k over
   the neighbours of i and i itself: linear and angular momentum exact, power
   sum_i f_i . v_i = -sum_k V_k sigma_k : L_k - sum visc_power (semi-discrete energy balance).

Failure: as in the symmetric formulation (the shared stress update and modes; ``remove``
takes a failed particle out of every sum via skip_mask, snapshot at the start of each step so
that all passes of a step use the same neighbourhoods).
Stable step: dt = cfl * dt_length / (c + max |v|) (the symmetric rule).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...constitutive.failure import leaving_sums
from ...records import Moments, Pairs, Particles, Stabilization
from ..generated.mls import (mls_deformation_pass, mls_density_pass, mls_force_pass,
                                mls_stabilization_pass)
from ..physics.mls import youngs_modulus
from ..physics.mls_pairs import MB_WIDTH
from ..support import SupportList
from ..symmetry import no_sync, rows_mask



@dataclass
class MLSFields:
    """The MLS formulation's own per-particle state (state.own)."""
    minv: np.ndarray           # (N, 4, 4) M^{-1} of the moment matrix
    volume0: np.ndarray        # (N,) start-of-step volumes m / rho (this step's weights)
    force_tensor: np.ndarray   # (N, 3, 3) V sigma - T / 2
    status: np.ndarray         # (N,) uint8: 0 exact, 1 QL-regularised, 2 constant basis
    skip: np.ndarray           # (N,) uint8 step snapshot of skip_mask


class MLSFormulation:
    name = "mls"
    passes = ("volume", "deformation_stress", "density", "stabilization", "force")
    fields = ("position", "velocity", "density", "stress", "plastic_strain", "failed",
              "velocity_gradient", "volume", "acceleration", "visc_power", "own.minv",
              "own.volume0", "own.force_tensor", "own.status")
    mirrored = ()                    # its own fields (state.own) are reflected with the State's
    sync = staticmethod(no_sync)     # sph/symmetry.py
    CHECKPOINT_EXCLUDE = ("neighbour_record",)   # scratch: written each step before it is read

    def __init__(self, model, ql: float = 0.01, stabilization: float = 0.1):
        if ql < 0.0 or stabilization < 0.0:
            raise ValueError(f"MLS: ql = {ql!r} and stabilization = {stabilization!r} "
                             "must be >= 0")
        self.model = model
        self.ql = float(ql)
        self.stabilization = float(stabilization)
        mat = model.material
        self.youngs_modulus = youngs_modulus(mat.bulk_modulus, mat.shear_modulus)
        self.tau = model.dt_length / mat.sound_speed
        # c E tau, the factor of eta_ij (physics/mls.stabilization_eta)
        self.stab_coef = self.stabilization * self.youngs_modulus * self.tau
        self._skip = np.zeros(model.num_particles, dtype=np.uint8)
        self._rows = np.zeros(model.num_particles, dtype=np.uint8)   # sph/symmetry.rows_mask
        self.support = SupportList(model.num_particles, model.sph.support, model.sph.h,
                                   positive=False)
        # x, v, L, V, rho, m per particle (mls_density_pass), for the stabilisation pass
        self.neighbour_record = np.zeros((model.num_particles, MB_WIDTH))

    def allocate(self, state) -> None:
        """state.own = MLSFields (see there)."""
        n = state.position.shape[0]
        state.own = MLSFields(np.zeros((n, 4, 4)), self.model.mass / state.density,
                              np.zeros((n, 3, 3)), np.zeros(n, dtype=np.uint8),
                              np.zeros(n, dtype=np.uint8))

    def skip_mask(self, state) -> np.ndarray:
        """Particles that left the SPH sums (failed, in the 'remove' mode; loose rubble in
        the 'crushed' mode)."""
        return leaving_sums(self.model.failed_mode, state.failed, state.crush, self._skip)

    def stable_dt(self, state, cfl: float, vmax: float) -> float:
        return cfl * self.model.dt_length / (self.model.sound_speed + vmax)

    def internal_acceleration(self, state, nlist, dt: float, skip=None) -> None:
        m = self.model
        ex = state.own
        if not isinstance(ex, MLSFields):
            self.allocate(state)
            ex = state.own
        np.copyto(ex.skip, self.skip_mask(state) if skip is None else skip)
        skip = ex.skip
        vol0 = ex.volume0
        np.divide(m.mass, state.density, out=vol0)
        minv = ex.minv
        Q = ex.force_tensor
        rows = rows_mask(m, skip, self._rows)
        pair_j, pair_n = self.support.update(state.position, nlist, skip, rows)
        start = Particles(state.position, state.velocity, m.mass, state.density, vol0, rows)
        pairs = Pairs(nlist.offsets, pair_j, pair_n)
        kern = m.sph.kernel_record
        law = m.law_record
        mls_deformation_pass(start, pairs, kern, self.ql, state.ice_fields(), law, dt,
                             Moments(minv, ex.status, state.velocity_gradient),
                             state.work_record())
        self.sync(state)
        mls_density_pass(state.velocity_gradient, state.position, state.velocity, m.mass,
                         state.density, dt, state.volume, self.neighbour_record)
        mls_stabilization_pass(self.neighbour_record, state.stress, rows, pairs, kern, law,
                               m.viscosity_record, self.stab_coef,
                               Stabilization(Q, state.acceleration, state.visc_power))
        self.sync(state)
        mls_force_pass(start, minv, Q, pairs, kern, state.acceleration)
