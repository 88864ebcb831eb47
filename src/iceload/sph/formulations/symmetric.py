"""Symmetric renormalized SPH (LS-DYNA FORM 3) for elastic-plastic ice.

Passes in order, every step, on the current configuration with the shared Verlet list:
1. (optional) Gray artificial stress R_i from sigma_i;
2. deformation_stress: renormalization C_i, velocity gradient L_i, density, stress update
   (Jaumann, J2 return, failure) - sph.passes.DEFORMATION_STRESS;
3. (crushed mode, once a particle has failed) stabilisation of the crushed ice: the MLS
   formulation's rate-form zero-energy-mode control (``method.symmetric.crushed_stabilization``) on
   the pairs that touch a failed particle - sph.passes.STABILIZATION. Crushed ice flows
   and the plain formulation let its odd-even mode grow (a crushed plane-strain strip on a
   wall lost 20-60 % of its plateau within 0.2 s, dilating; with it the plateau holds);
4. momentum: the pair term (sigma_i C_i + sigma_j C_j) grad W / (rho_i rho_j), the adjoint of
   the renormalized velocity gradient (Bonet & Lok 1999), with Monaghan viscosity -
   sph.passes.CORRECTED_STRESS + sph.passes.MOMENTUM (sigma_i - T_i / (2 V_i) with
   the stabilisation tensor T_i, and its pair force added).
Stable step: dt = cfl * (support/2) / (c + max |v|) (support/2 = h of the cubic kernel).
"""
from __future__ import annotations

import numpy as np

from ...constitutive.failure import CRUSHED, leaving_sums
from ...records import ArtificialStress, Gradients, Pairs, Particles, Rates, Stabilization
from ..generated.symmetric import (artificial_stress_pass, corrected_stress_pass,
                                deformation_stress_pass, momentum_pass, stabilization_pass)
from ..physics.mls import youngs_modulus
from ..physics.renormalized import SB_WIDTH
from ..support import SupportList
from ..symmetry import no_sync, rows_mask


class SymmetricRenormalized:
    name = "symmetric"
    passes = ("artificial_stress", "deformation_stress", "stabilization", "corrected_stress",
              "momentum")
    fields = ("position", "velocity", "density", "stress", "plastic_strain", "failed",
              "correction", "acceleration")
    # a symmetry plane (sph/symmetry.py) reflects these arrays of its own besides the State's,
    # and the passes call sync(state) where a later pass reads their results at neighbours
    mirrored = ("_stab_tensor",)
    sync = staticmethod(no_sync)
    CHECKPOINT_EXCLUDE = ("neighbour_record",)   # scratch: written each step before it is read

    def __init__(self, model, stabilization: float = 0.1):
        self.model = model
        n = model.num_particles
        self._skip = np.zeros(n, dtype=np.uint8)
        self._rows = np.zeros(n, dtype=np.uint8)   # rows_mask's (sph/symmetry.py)
        self.support = SupportList(n, model.sph.support, model.sph.h)
        self.neighbour_record = np.zeros((n, SB_WIDTH))   # x, v, m, rho, V, P = V sigma C
        mat = model.material
        # c E tau, as the MLS formulation's (physics/mls.stabilization_eta)
        self.stab_coef = (float(stabilization) * youngs_modulus(mat.bulk_modulus, mat.shear_modulus)
                          * model.dt_length / mat.sound_speed)
        self._crushed = model.failed_mode == CRUSHED and self.stab_coef > 0.0
        self._weight = np.zeros(n)
        self._stab_acc = np.zeros((n, 3))
        self._stab_power = np.zeros(n)
        self._stab_tensor = np.zeros((n, 3, 3))
        self._no_tensor = np.zeros((0, 3, 3))

    def allocate(self, state) -> None:
        """No fields beyond the common State."""

    def skip_mask(self, state) -> np.ndarray:
        """Particles that left the SPH sums (failed, in the 'remove' mode; loose rubble in the
        'crushed' mode): a snapshot taken at the start of the step, so that a particle failing
        during the pass leaves the sums from the next step whatever the thread order."""
        return leaving_sums(self.model.failed_mode, state.failed, state.crush, self._skip)

    def stable_dt(self, state, cfl: float, vmax: float) -> float:
        return cfl * self.model.dt_length / (self.model.sound_speed + vmax)

    def internal_acceleration(self, state, nlist, dt: float, skip=None) -> None:
        m = self.model
        if skip is None:              # the solver computes it once per step and passes it
            skip = self.skip_mask(state)
        if m.sph.artificial_stress > 0.0:
            artificial_stress_pass(state.stress, state.density, m.sph.artificial_stress,
                                   state.art_stress)
        rows = rows_mask(m, skip, self._rows)
        pair_j, pair_n = self.support.update(state.position, nlist, skip, rows)
        np.divide(m.mass, state.density, out=state.volume)   # start-of-step V = m / rho
        pts = Particles(state.position, state.velocity, m.mass, state.density, state.volume,
                        rows)
        pairs = Pairs(nlist.offsets, pair_j, pair_n)
        kern = m.sph.kernel_record
        law = m.law_record
        deformation_stress_pass(pts, pairs, kern, state.ice_fields(), law, dt,
                                Gradients(state.correction, state.velocity_gradient),
                                state.work_record())
        self.sync(state)
        stab = self._crushed and bool(state.failed.any())
        if stab:
            np.copyto(self._weight, state.failed)
            stabilization_pass(pts, state.velocity_gradient, pairs, kern, self._weight,
                               self.stab_coef, Stabilization(self._stab_tensor, self._stab_acc,
                                                             self._stab_power))
            self.sync(state)
        corrected_stress_pass(state.stress, state.correction, state.velocity_gradient,
                              state.position, state.velocity, m.mass, state.density, dt,
                              state.corrected_stress, state.volume,
                              self._stab_tensor if stab else self._no_tensor,
                              self.neighbour_record)
        momentum_pass(self.neighbour_record, state.corrected_stress, pairs, kern, law,
                      m.viscosity_record,
                      ArtificialStress(m.sph.artificial_stress, m.sph.artificial_stress_exponent,
                                       m.sph.w_spacing, state.art_stress),
                      Rates(state.acceleration, state.visc_power))
        if stab:
            state.acceleration += self._stab_acc
            state.visc_power += self._stab_power
