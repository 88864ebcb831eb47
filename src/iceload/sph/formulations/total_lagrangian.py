"""Total Lagrangian renormalized SPH (LS-DYNA FORM 8) for elastic-plastic ice.

After Vignjevic, Reveles & Campbell (2006), Ganzenmueller (2015) and LAMMPS TLSPH
(docs/formulations.md sections 1.4 and 3.3). The kernel lives in the reference configuration
X (model.position0 at the start): the bonds (pairs with |X_i - X_j| < support) are found with
VerletSearch(support, 0) on X, and W0_ij, g_ij = grad_X W0_ij do not change until the reference
is updated (below); h = model.sph.h.
The solver's current-configuration Verlet list (``nlist``) is ignored.

Passes in order, every step (sph/passes.py, TL_*; one skip snapshot for both):

1. ``deformation`` (tl_deformation_pass): correction C_i = M_i^{-T},
   M_i = sum_j V0_j (X_j - X_i) (x) g_ij (V0 = m / rho0; exact for linear fields, the same
   convention as physics/gradient.py, 2D = plane strain: x-y block only);
   F_i = I + sum_j V0_j (u_j - u_i) (x) C_i g_ij (u = x - X), dF_i the same with v,
   J_i = det F_i, L_i = dF_i F_i^{-1}, rho_i = rho0 / J_i, V_i = m_i / rho_i;
   Cauchy sigma_i from constitutive/ice.update_ice_stress(L_i) (Jaumann rate, so a rigid
   rotation rotates sigma and creates none); P_i = J_i sigma_i F_i^{-T}; Q_i = P_i C_i.
2. ``force`` (tl_force_pass): m_i a_i = sum_j V0_i V0_j (Q_i + Q_j) g_ij, the adjoint of dF
   (internal power sum_i V0_i P_i : dF_i = sum_i V_i sigma_i : L_i, so the stress work booked
   in stress_work is exactly the work of these forces; antisymmetric, so linear momentum is
   conserved; a rigid spin w = Omega x gives dF_i = Omega F_i (non-degenerate C_i) and
   P_i : Omega F_i = J sigma_i : Omega = 0, so no net torque either), plus the
   hourglass penalty and Monaghan viscosity described in tl_force_pass.

Sign conventions: sigma tension positive; g_ij = W'(r0) (X_i - X_j)/r0 (gradient with
respect to X_i, W' <= 0); a uniform tension pulls a free surface inwards.

Hourglass control (zero-energy modes of the particle integration): for each bond
eps_ij = 1/2 (F_i + F_j)(X_j - X_i) - (x_j - x_i) and the force on i is -kappa_ij eps_ij,
kappa_ij = stabilization * E * V0_i V0_j W0_ij / r0^2, E = 9KG/(3K+G) (N/m). It vanishes for
any linear map (rigid motion included). It is a penalty, not derived from a potential (F
depends on x), so its power is not sign-definite; it is booked, with sign and with the
leapfrog's trapezoidal time-centring (tl_force_pass), in state.visc_power (the protocol's
"viscosity and stabilisation" power) so that the solver's viscous_dissipation and the energy
account close; the cumulative hourglass work per particle is
state.own.hourglass_work (J) for diagnostics. The vector (non-central) form does not
conserve angular momentum exactly (the PK1 and viscosity forces do).

The penalty stands in for the material's elastic stiffness against the modes the particle
sums do not see, so it follows the material's state (physics/total_lagrangian.
hourglass_weight, both ends' weights on each bond): full for elastic ice; the tangent share
E_p / (E + E_p) for intact ice flowing on its yield surface (0 for perfect plasticity);
none for crushed ice flowing on its envelope. With the intact stiffness on every bond the
penalty resisted flow itself: the perfectly plastic strip on a wall carried +7 to +9 % over
its closed form and the crushed strip +11 to +23 % (+32 % while its band slid; 0.05 m),
against +3.1 %, -6.8 % and +1.7 % with the penalty so weighted (docs/crushing.md).

Monaghan viscosity: current configuration (v_ij, x_ij, current densities rho0/J), reference
kernel derivative W'(r0) along the current pair direction (central, dissipative,
visc_power >= 0), model.viscosity_alpha / viscosity_beta. The Gray artificial stress is not
used (a fixed reference kernel has no tensile instability).

Failure and bonds (``skip``: out of every sum, bonds cut, neighbours recompute C without it):

- ``remove``: a failed particle (no stress) leaves every sum from the step after it failed;
- ``zero_stress`` / ``pressure_only``: it keeps its bonds (it stays in its neighbours' F and C
  and feels the pair force of their stresses), carries no (resp. only compressive) stress,
  and its bonds carry no hourglass force;
- ``keep``: flagged only (stress and hourglass as before);
- in every mode a particle is *invalid* when its J leaves (0.1, 10) or it has no active bond
  left: it is flagged failed (newly_failed too), gets zero stress and leaves every sum from
  the next step on (state.own.cut = 1; LAMMPS TLSPH deletes such particles).

Within a step both passes use the skip snapshot taken at its start (a particle failing during
the step still closes the step's bonds consistently).

Reference updates (``method.total_lagrangian.reference_update``, a Green strain): a total
Lagrangian particle keeps its t = 0 neighbours, so crushed ice, which must flow past the
structure, would be a spring network that cannot extrude (docs/crushing.md). When some
particle's |E|_F = |(F^T F - I) / 2|_F exceeds the threshold (0.05 by default; intact ice
fails at about 1e-3), the reference moves to the current configuration (``update_reference``:
X = x, rho0 = rho, F = I, bonds found anew within the support) - an updated Lagrangian step
taken only when the deformation asks for it. The stress is hypoelastic (a Jaumann rate of the
Cauchy stress) and carries over; so do the plastic and crushed strains. What restarts is the
reference map, and with it the hourglass error (the departure from that map): on ice that
keeps flowing the hourglass penalty thus acts only on the deviation accumulated since the
last update. Between updates the form is the total Lagrangian one (no tensile instability,
fixed bonds). 0 disables updates (the pure form). The count is in summary.json
(``reference_updates``).

Stable step: dt = cfl * dt_length / (c + vmax), as the symmetric formulation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...constitutive.failure import leaving_sums
from ...neighbors.verlet import VerletSearch
from ...records import Hourglass, Pairs, Particles, Rates, Reference, TLFieldsOut
from ..generated.total_lagrangian import (tl_deformation_pass, tl_force_pass, tl_pack_pass,
                                          tl_strain_pass)
from ..physics.tl_pairs import NB_WIDTH
from ..physics.total_lagrangian import youngs_modulus
from ..support import SupportList
from ..symmetry import no_sync, rows_mask

J_MIN = 0.1
J_MAX = 10.0


def tl_max_strain(F, skip, scratch) -> float:
    """The largest Green strain norm of the particles not in ``skip`` (scratch (N,) is
    overwritten)."""
    tl_strain_pass(F, skip, scratch)
    return float(scratch.max()) if scratch.shape[0] else 0.0


@dataclass
class TLFields:
    """The total Lagrangian formulation's own per-particle state (state.own)."""
    deformation_gradient: np.ndarray   # (N, 3, 3) F
    deformation_rate: np.ndarray       # (N, 3, 3) dF/dt
    cut: np.ndarray                    # (N,) uint8: bonds cut, the particle is invalid
    hourglass_work: np.ndarray         # (N,) J, cumulative work against the hourglass force

    @classmethod
    def allocate(cls, n: int) -> "TLFields":
        return cls(np.broadcast_to(np.eye(3), (n, 3, 3)).copy(), np.zeros((n, 3, 3)),
                   np.zeros(n, dtype=np.uint8), np.zeros(n))


class TotalLagrangian:
    name = "total_lagrangian"
    uses_current_neighbors = False   # reference bonds only: the solver skips its Verlet list
    passes = ("deformation", "force")
    fields = ("position", "velocity", "density", "stress", "plastic_strain", "failed",
              "correction", "corrected_stress", "velocity_gradient", "volume", "acceleration",
              "own.deformation_gradient", "own.deformation_rate", "own.cut",
              "own.hourglass_work")
    mirrored = ()                    # its own fields (state.own) are reflected with the State's
    sync = staticmethod(no_sync)     # sph/symmetry.py
    CHECKPOINT_EXCLUDE = ("_nb",)    # scratch: filled from the state before each force pass

    def __init__(self, model, stabilization: float = 0.1, reference_update: float = 0.05):
        if stabilization < 0.0 or reference_update < 0.0:
            raise ValueError("stabilization and reference_update must be >= 0")
        self.model = model
        self.stabilization = float(stabilization)
        self.reference_update = float(reference_update)
        self.reference = np.array(model.position0, dtype=np.float64)   # moves on an update
        self.rho0 = np.ascontiguousarray(model.reference_density, dtype=np.float64)
        self.reference_updates = 0
        self.bonds = VerletSearch(model.sph.support, 0.0).allocate(self.reference)
        self.support = SupportList(model.num_particles, model.sph.support, model.sph.h,
                                   moving=False)   # the active bonds
        self.youngs_modulus = youngs_modulus(model.material.bulk_modulus,
                                             model.material.shear_modulus)
        n = model.num_particles
        self._skip = np.zeros(n, dtype=np.uint8)
        self._rows = np.zeros(n, dtype=np.uint8)   # rows_mask's (sph/symmetry.py)
        self._hg_power = np.zeros(n)
        self._nb = np.zeros((n, NB_WIDTH))          # tl_pack_pass's neighbour records
        self._strain = np.zeros(n)                  # tl_max_strain's scratch

    def allocate(self, state) -> None:
        """state.own = TLFields (deformation gradient, its rate, cut bonds, hourglass work).
        Idempotent (also called by internal_acceleration)."""
        if not isinstance(state.own, TLFields):
            state.own = TLFields.allocate(self.model.num_particles)

    def skip_mask(self, state) -> np.ndarray:
        """Particles out of the sums (a snapshot, not aliased to state arrays): cut ones,
        failed ones in the 'remove' mode and loose rubble in the 'crushed' mode."""
        leaving_sums(self.model.failed_mode, state.failed, state.crush, self._skip)
        if isinstance(state.own, TLFields):
            np.bitwise_or(self._skip, state.own.cut, out=self._skip)
        return self._skip

    def stable_dt(self, state, cfl: float, vmax: float) -> float:
        return cfl * self.model.dt_length / (self.model.sound_speed + vmax)

    @property
    def num_bonds(self) -> int:
        return self.bonds.num_pairs

    def internal_acceleration(self, state, nlist, dt: float, skip=None) -> None:
        """Advance F, stress, density and failure over dt and fill the internal acceleration
        (``nlist`` is ignored: the reference bonds are used)."""
        m = self.model
        self.allocate(state)
        ex = state.own
        if skip is None:              # the solver computes it once per step and passes it
            skip = self.skip_mask(state)
        rows = rows_mask(m, skip, self._rows)
        if self.reference_update > 0.0 and tl_max_strain(
                ex.deformation_gradient, rows, self._strain) > self.reference_update:
            self.update_reference(state)
        b = self.bonds
        pair_j, pair_n = self.support.update(self.reference, b, skip, rows)
        pts = Particles(state.position, state.velocity, m.mass, state.density, state.volume,
                        rows)
        pairs = Pairs(b.offsets, pair_j, pair_n)
        kern = m.sph.kernel_record
        law = m.law_record
        ref = Reference(self.reference, self.rho0, J_MIN, J_MAX)
        fields = TLFieldsOut(state.correction, ex.deformation_gradient, ex.deformation_rate,
                             state.velocity_gradient, state.corrected_stress, ex.cut)
        tl_deformation_pass(ref, pts, pairs, kern, state.ice_fields(), law, dt, fields,
                            state.work_record())
        self.sync(state)
        hg = Hourglass(self.stabilization, self.youngs_modulus, self._hg_power,
                       ex.hourglass_work)
        tl_pack_pass(ref, pts, fields, state.ice_fields(), law, hg, self._nb)
        tl_force_pass(self._nb, rows, pairs, kern, law, m.viscosity_record, hg,
                      dt, Rates(state.acceleration, state.visc_power))

    def summary(self) -> dict:
        """summary.json: how often the reference configuration moved to the current one."""
        return {"reference_updates": self.reference_updates,
                "reference_update_strain": self.reference_update}

    def update_reference(self, state) -> None:
        """Move the reference configuration to the current one: X = x, rho0 = rho (so that
        V0 = m / rho0 is the current volume), F = I, and the bonds found anew among the
        current neighbours (the ones within the support now). The Cauchy stress is the
        material's state (hypoelastic, Jaumann rate) and carries over unchanged, as do the
        plastic and crushed strains; what restarts is the map from the reference, and with
        it the hourglass error, which measures the departure from that map."""
        self.reference[:] = state.position
        self.rho0[:] = state.density
        state.own.deformation_gradient[:] = np.eye(3)
        self.bonds = VerletSearch(self.model.sph.support, 0.0).allocate(self.reference)
        self.reference_updates += 1
