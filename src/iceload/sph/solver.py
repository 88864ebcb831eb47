"""SPHSolver.step(state, control, dt): one leapfrog step, read as a recipe."""
from __future__ import annotations

import numpy as np

from ..contact.loops import sdf_arrays
from ..errors import CaseError
from ..neighbors.verlet import VerletSearch
from ..motion.integrator import drift
from ..motion.points import PointKinematics
from .symmetry import MirrorPlane, mirror_band


def mirror_plane(model, state):
    """The ghosts of the symmetry plane y = 0 for a half model (sph/symmetry.py), bound to
    ``state``, or None without one."""
    if not model.symmetry:
        return None
    plane = MirrorPlane(model, mirror_band(model.sph.support, model.spacing),
                        model.sph.support)
    plane.bind(state)
    return plane


def sph_solver(model, state, structure, make_formulation, skin_fraction: float):
    """The SPH solver of a model: ``make_formulation(model)`` builds the formulation on the
    model it works on (with a symmetry plane, the real particles and their ghosts)."""
    plane = mirror_plane(model, state)
    formulation = make_formulation(model if plane is None else plane.model)
    return SPHSolver(model, formulation, skin_fraction, structure, plane)


class SPHSolver(PointKinematics):
    def __init__(self, model, formulation, skin_fraction: float, structure, plane=None):
        self.model = model
        self.formulation = formulation
        self.structure = structure
        # a symmetry plane (sph/symmetry.py): the formulation works on plane.ext, the State
        # of the real particles and their ghosts, and reflects the ghosts between its passes
        self.plane = plane
        if plane is not None:
            if not hasattr(formulation, "sync"):
                raise CaseError(f"case.symmetry: the formulation {formulation.name!r} has no "
                                "sync(state) for a symmetry plane (sph/symmetry.py)")
            formulation.sync = plane.mirror
        self.search = VerletSearch(model.sph.support, skin_fraction * model.sph.h)
        self.nlist = None
        n = model.num_particles
        self.p_ext = np.zeros(n)
        self.p_contact = np.zeros(n)
        self._never = np.zeros(n, dtype=np.uint8)
        self._grid = sdf_arrays(structure)
        self.work_external = 0.0
        self.work_contact = 0.0
        self.viscous_dissipation = 0.0

    # ---------------------------------------------------------- what the runner reads
    # (the protocol every solver has: FEMSolver answers the same questions for its mesh)
    energy_columns = ()              # extra energy.csv columns

    @property
    def num_units(self) -> int:
        """What the summary's "particles" and the particle-steps count."""
        return self.model.num_particles

    def energy_terms(self, state):
        """None: the runner's energy account sums the per-particle works of the state."""
        return None

    def failed_fraction(self, state) -> float:
        return float(state.failed.mean())

    def summary(self, state) -> dict:
        """The method's own summary fields: the formulation's (its ``summary()``, if it has
        one), the mass scaling (its factor, the mass it adds in kg and as a fraction of the
        ice's) and, with a symmetry plane, its mirror particles and how many real particles
        it reflected back across the plane."""
        own = getattr(self.formulation, "summary", None)
        out = dict(own()) if own is not None else {}
        m = self.model
        added = float(m.mass.sum() - m.physical_mass.sum())
        out.update(mass_scale=m.mass_scale, added_mass=added,
                   added_mass_fraction=added / float(m.physical_mass.sum()))
        if self.plane is not None:
            out.update(mirror_particles=self.plane.num_ghosts,
                       symmetry_reflected=self.plane.crossed)
        return out

    def vtk_cells(self, state):
        """None: the frames are the particles as VTK vertices."""
        return None

    def stable_dt(self, state, cfl: float, vmax: float) -> float:
        """The formulation's CFL step, limited by the structure's own explicit limit."""
        return min(self.formulation.stable_dt(state, cfl, vmax), self.structure.stable_dt())

    def crushed_points(self, state) -> np.ndarray:
        """Failed particles (crushed ice in the crushed mode)."""
        return state.failed

    def _points(self, state):
        """The State the formulation works on: ``state``, or with a symmetry plane the State
        of the real particles (whose arrays ``state`` views) and their ghosts."""
        return state if self.plane is None else self.plane.ext

    @property
    def neighbors_per_particle(self) -> float:
        return self.nlist.num_pairs / max(self.nlist.offsets.size - 1, 1)

    def initialize(self, state, control, dt):
        """Neighbors, stresses and forces at t = 0 (so the first kick has a^0)."""
        pts = self._points(state)
        if self.plane is not None:
            self.plane.start_step(self.formulation.skip_mask(pts))
        self.nlist = self.search.allocate(pts.position)
        self.formulation.allocate(pts)
        if self.plane is not None:
            self.plane.bind_own(self.formulation)
        self.formulation.internal_acceleration(pts, self.nlist, 0.0,
                                               self.formulation.skip_mask(pts))
        self._contact(state, dt)

    def _contact(self, state, dt):
        ignore = self._never if self.model.failed_contact else state.failed
        self._contact_pass(state, dt, ignore)

    def step(self, state, control, dt):
        vb = control.band_velocity(state.t + 0.5 * dt)
        self._kick(state, vb, 0.5 * dt, True)
        drift(state.position, state.velocity, dt)
        pts = self._points(state)
        # who leaves the sums this step (the failure mode's rule, failure.leaving_sums),
        # taken once at the start of the step for the mirror plane and the formulation
        skip = self.formulation.skip_mask(pts)
        if self.plane is not None:
            self.plane.start_step(skip)
        if getattr(self.formulation, "uses_current_neighbors", True):
            self.nlist = self.search.update(pts.position, self.nlist)
        self.formulation.internal_acceleration(pts, self.nlist, dt, skip)
        self.viscous_dissipation += dt * state.visc_power.sum()
        self._contact(state, dt)
        self._kick(state, vb, 0.5 * dt, False)
        state.t += dt
        state.step += 1
