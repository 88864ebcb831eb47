"""Symmetric renormalized SPH (LS-DYNA FORM 3) for elastic-plastic ice.

Passes in order, every step, on the current configuration with the shared Verlet list:
1. (optional) Gray artificial stress R_i from sigma_i;
2. deformation_stress: renormalization C_i, velocity gradient L_i, density, stress update
   (Jaumann, J2 return, failure) - sph.loops.deformation_stress_pass;
3. momentum: the pair term (sigma_i C_i + sigma_j C_j) grad W / (rho_i rho_j), the adjoint of
   the renormalized velocity gradient (Bonet & Lok 1999), with Monaghan viscosity -
   sph.loops.corrected_stress_pass + sph.loops.momentum_pass.
Stable step: dt = cfl * (support/2) / (c + max |v|) (support/2 = h of the cubic kernel).
"""
from __future__ import annotations

import numpy as np

from ...constitutive.failure import REMOVE
from ..loops import (artificial_stress_pass, corrected_stress_pass, deformation_stress_pass,
                     momentum_pass)
from ..support import SupportList


class SymmetricRenormalized:
    name = "symmetric"
    passes = ("artificial_stress", "deformation_stress", "corrected_stress", "momentum")
    fields = ("position", "velocity", "density", "stress", "plastic_strain", "failed",
              "correction", "acceleration")

    def __init__(self, model):
        self.model = model
        self._skip = np.zeros(model.num_particles, dtype=np.uint8)
        self.support = SupportList(model.num_particles, model.support, model.h)
        self.volume_stress = np.zeros((model.num_particles, 3, 3))   # P_i = V_i sigma_i C_i

    def allocate(self, state) -> None:
        """No fields beyond the common State."""

    def skip_mask(self, state) -> np.ndarray:
        """Particles that left the SPH sums (failed, in the 'remove' mode): a snapshot taken at
        the start of the step, so that a particle failing during the pass leaves the sums
        from the next step whatever the thread order."""
        if self.model.failed_mode == REMOVE:
            self._skip[:] = state.failed
        return self._skip

    def stable_dt(self, state, cfl: float, vmax: float) -> float:
        return cfl * self.model.dt_length / (self.model.material.sound_speed + vmax)

    def internal_acceleration(self, state, nlist, dt: float) -> None:
        m = self.model
        skip = self.skip_mask(state)
        if m.artificial_stress > 0.0:
            artificial_stress_pass(state.stress, state.density, m.artificial_stress,
                                   state.art_stress)
        pair_j, pair_n = self.support.update(state.position, nlist, skip)
        np.divide(m.mass, state.density, out=state.volume)   # start-of-step V = m / rho
        deformation_stress_pass(state.position, state.velocity, m.mass, state.volume, m.h,
                                m.kernel, m.dim, nlist.offsets, pair_j, pair_n, skip,
                                state.stress, state.plastic_strain, state.failed,
                                m.material_table, m.failed_mode, dt, state.correction,
                                state.velocity_gradient, state.stress_work, state.plastic_work,
                                state.newly_failed)
        corrected_stress_pass(state.stress, state.correction, state.velocity_gradient, m.mass,
                              state.density, dt, state.corrected_stress, state.volume,
                              self.volume_stress)
        momentum_pass(state.position, state.velocity, m.mass, state.density, state.volume,
                      state.corrected_stress, self.volume_stress, m.h, m.kernel, m.dim,
                      nlist.offsets, pair_j, pair_n, m.material_table, m.viscosity_alpha,
                      m.viscosity_beta, m.artificial_stress, m.artificial_stress_exponent,
                      m.w_spacing, state.art_stress, state.acceleration, state.visc_power)
