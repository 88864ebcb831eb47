"""A toy formulation written outside the package: standard (uncorrected) SPH for linear
elastic ice, in plain numpy over the shared neighbour list.

It is the worked example of docs/design-notes.md ("Adding a formulation"): this one module
plus one registry entry (``SPEC``, registered by the test) is all a new formulation needs;
the runner, the CLI's case validation, the writers and the verification checks take it from
the registry. Its physics, after Monaghan (1992, Annu. Rev. Astron. Astrophys. 30) and
Libersky & Petschek (1991):

- velocity gradient L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij (no renormalisation: not
  exact for a linear field near a free surface or on an irregular cloud, so it fails the
  patch test - which the test asserts);
- stress rate: Hooke's law on the rate of deformation, d sigma = dt (2 G D + lambda tr D I);
- momentum: dv_i/dt = sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2) grad_i W_ij,
  antisymmetric in i, j, so it conserves linear momentum exactly (also asserted);
- no viscosity, no failure (a toy: the built-in formulations do those).
"""
from __future__ import annotations

import numpy as np

from iceload.config.methods import SPH, MethodSpec
from iceload.sph.kernels import kernel_gradient

SPEC = MethodSpec("standard_sph", "standard SPH (toy)", SPH,
                  "toy_standard_sph:StandardSPH", dimensions=(2, 3), verified=False,
                  summary="uncorrected SPH, linear elastic, numpy (an example, not for use)")


class StandardSPH:
    name = "standard_sph"
    passes = ("velocity_gradient", "stress", "momentum")
    fields = ("position", "velocity", "stress", "acceleration")

    def __init__(self, model):
        self.model = model
        self._skip = np.zeros(model.num_particles, dtype=np.uint8)

    def allocate(self, state) -> None:
        """No fields beyond the common State."""

    def skip_mask(self, state) -> np.ndarray:
        return self._skip

    def stable_dt(self, state, cfl: float, vmax: float) -> float:
        return cfl * self.model.dt_length / (self.model.material.sound_speed + vmax)

    def _pairs(self, state, nlist):
        i = np.repeat(np.arange(self.model.num_particles), np.diff(nlist.offsets))
        j = nlist.indices.astype(np.int64)
        keep = i != j
        i, j = i[keep], j[keep]
        dx = state.position[i] - state.position[j]
        grad = kernel_gradient(dx, self.model.sph.h, self.model.sph.kernel, self.model.dim)
        return i, j, grad

    def internal_acceleration(self, state, nlist, dt: float, skip=None) -> None:
        m = self.model
        mat = m.material
        i, j, grad = self._pairs(state, nlist)
        vol = m.mass / state.density
        dv = state.velocity[j] - state.velocity[i]
        L = np.zeros((m.num_particles, 3, 3))
        np.add.at(L, i, vol[j, None, None] * dv[:, :, None] * grad[:, None, :])
        D = 0.5 * (L + np.transpose(L, (0, 2, 1)))
        tr = np.trace(D, axis1=1, axis2=2)
        lam = mat.bulk_modulus - 2.0 * mat.shear_modulus / 3.0
        rate = 2.0 * mat.shear_modulus * D + lam * tr[:, None, None] * np.eye(3)
        state.stress_work += dt * vol * np.einsum("nij,nij->n", state.stress + 0.5 * dt * rate, D)
        state.stress += dt * rate
        state.velocity_gradient[:] = L
        s_rho = state.stress / (state.density ** 2)[:, None, None]
        pair = (s_rho[i] + s_rho[j]) @ grad[:, :, None]
        acc = np.zeros((m.num_particles, 3))
        np.add.at(acc, i, m.mass[j, None] * pair[:, :, 0])
        state.acceleration[:] = acc
        state.visc_power[:] = 0.0
