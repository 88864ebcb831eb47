"""What the SPH and FEM solvers do alike on their points (particles or nodes): the contact
pass against the structure and the half kicks, with the external and contact power booked.

A solver using ``PointKinematics`` has ``model``, ``structure``, ``_grid`` (contact.loops.
sdf_arrays), ``p_ext``, ``p_contact`` (per-point work arrays), ``work_external`` and
``work_contact``.
"""
from __future__ import annotations

from ..contact.loops import contact_pass, surface_record
from ..records import Power
from .integrator import kick


class PointKinematics:
    def _contact_pass(self, state, dt, ignore, mass=None):
        """Penalty contact and friction of every point not flagged in ``ignore``; ``mass``
        the points' masses as the contact law sees them (default the model's)."""
        m = self.model
        s = self.structure
        contact_pass(state.position, state.velocity, m.mass if mass is None else mass, ignore,
                     surface_record(s, self._grid),
                     m.penalty_record, dt, state.contact_record())

    def _kick(self, state, band_velocity, half_dt, after):
        """Half kick; the band gets ``band_velocity`` (control.band_velocity at mid-step)."""
        m = self.model
        kick(state.velocity, state.position, state.acceleration, state.contact_force, m.mass,
             m.boundary, band_velocity,
             m.environment_record, half_dt, after, Power(self.p_ext, self.p_contact))
        self.work_external += half_dt * self.p_ext.sum()
        self.work_contact += half_dt * self.p_contact.sum()
