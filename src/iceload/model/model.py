"""Model (what does not change during a run), State (what does) and Control (prescribed at t)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..constitutive.materials import MAT_DENSITY, IceMaterial, max_sound_speed
from ..records import ContactOut, Environment, IceFields, Kernel, Law, Penalty, Viscosity, Work


@dataclass(frozen=True)
class SPHSettings:
    """What only the SPH formulations read (Model.sph): the kernel and Gray's artificial
    stress. FEM's nodes have none: the Model a method's points share keeps the points, the
    material, the contact law and the environment."""
    dim: int
    kernel: int                  # kernel code (sph.kernels)
    h: float                     # smoothing length of the kernel (m)
    support: float               # kernel support radius (m)
    artificial_stress: float
    artificial_stress_exponent: int
    w_spacing: float             # W(spacing) for the artificial stress

    @cached_property
    def kernel_record(self) -> Kernel:
        """The kernel as the passes take it (records.Kernel), built once."""
        return Kernel(self.h, self.kernel, self.dim)


@dataclass(frozen=True)
class ContactLaw:
    """The ice-structure contact law (``[contact]``, ``structure.friction``): a penalty
    spring per point with damping and Coulomb friction (contact/penalty.py)."""
    stiffness: float             # N/m
    damping: float               # fraction of critical
    distance: float              # m, the contact sphere's radius
    friction: float              # dynamic Coulomb coefficient
    static_friction: float

    @cached_property
    def record(self) -> Penalty:
        return Penalty(self.stiffness, self.damping, self.static_friction, self.friction,
                       self.distance)


@dataclass(frozen=True)
class Surroundings:
    """What surrounds the ice (``[environment]``): gravity and the water it floats in."""
    gravity: np.ndarray          # (3,) m/s^2
    water: bool
    water_density: float         # kg/m^3


@dataclass(frozen=True)
class Model:
    """What does not change during a run, by owner: the points (positions, masses, drive
    flags), the ice's material and what failed ice becomes, the contact law, the
    surroundings, the viscosity and (SPH) the kernel. The structure's facts are the
    structure's (structure/structure.py), not the Model's."""
    dim: int
    dt_length: float             # length in the CFL rule: SPH support / 2, FEM the spacing
    spacing: float               # m
    position0: np.ndarray        # (N, 3) reference positions
    mass: np.ndarray             # (N,) kg (per metre of depth in 2D)
    density0: float              # kg/m^3
    boundary: np.ndarray         # (N,) uint8: velocity prescribed (1: the drive band,
    #                              horizontal only in water; 2: all three components)
    material: IceMaterial        # the sheet's own (materials[0]): the global coefficients
    material_table: np.ndarray   # (n_materials, n_columns): the packed IceMaterial of each
    material_ids: np.ndarray     # (N,) uint8: each point's row of material_table
    failed_mode: int             # the failure mode's code (iceload/failure_modes.py)
    failed_contact: bool
    contact: ContactLaw
    surroundings: Surroundings
    viscosity_alpha: float       # SPH: Monaghan's alpha; FEM: the bulk viscosity's Q2
    viscosity_beta: float        # SPH: Monaghan's beta; FEM: the bulk viscosity's Q1
    bounds: np.ndarray           # (2, 3) box outside which a particle has escaped
    removed_at_start: int = 0    # lattice particles removed inside the structure at t = 0
    sph: SPHSettings | None = None   # the kernel's settings; None for FEM's nodes
    symmetry: bool = False       # the half y > 0 of a case symmetric about y = 0 (case.symmetry)
    # the formulation's model of a half (sph/symmetry.py): its last mirror_rows particles are
    # mirror images, whose own pair sums the passes do not form (sync fills their rows)
    mirror_rows: int = 0
    # SPH mass scaling (method.mass_scale = s >= 1): mass, density0, the material table's and
    # ``material``'s densities are s times the ice's, its P-wave speeds 1/sqrt(s) times;
    # the passes' records see a model whose every density (the water's too) is s times and
    # whose gravity is 1/s times, so every force (weight, buoyancy, stress) is the physical
    # one and every inertia s times it (docs/time-step.md)
    mass_scale: float = 1.0

    @property
    def num_particles(self) -> int:
        return self.position0.shape[0]

    # the model's constant records for the passes (records.py), built once per model
    @cached_property
    def law_record(self) -> Law:
        return Law(self.material_table, self.material_ids, self.failed_mode)

    @property
    def sound_speed(self) -> float:
        """The largest P-wave speed of the materials (m/s): the CFL's and the guards' c."""
        return float(max_sound_speed(self.material_table))

    @property
    def reference_density(self) -> np.ndarray:
        """(N,) each point's material density (kg/m^3)."""
        return self.material_table[self.material_ids, MAT_DENSITY]

    @cached_property
    def viscosity_record(self) -> Viscosity:
        return Viscosity(self.viscosity_alpha, self.viscosity_beta)

    @property
    def penalty_record(self) -> Penalty:
        return self.contact.record

    @cached_property
    def environment_record(self) -> Environment:
        """The surroundings as the kick takes them: with mass scaling s, gravity / s and the
        water's density * s, so that a particle of s times its mass feels its own weight and
        the buoyancy of the water it displaces (rho g, the hydrostatic pressure, unchanged)."""
        env = self.surroundings
        s = self.mass_scale
        return Environment(env.gravity / s, env.water, env.water_density * s,
                           self.spacing ** self.dim, self.spacing)

    @property
    def physical_mass(self) -> np.ndarray:
        """(N,) the points' own masses (kg): ``mass`` without the mass scaling."""
        return self.mass / self.mass_scale if self.mass_scale != 1.0 else self.mass


def ramp_factor(t: float, ramp: float) -> float:
    """Half-cosine rise from 0 at t = 0 to 1 at t = ramp (1 throughout when ramp = 0)."""
    if ramp <= 0.0 or t >= ramp:
        return 1.0
    if t <= 0.0:
        return 0.0
    return 0.5 * (1.0 - math.cos(math.pi * t / ramp))


def ramp_integral(t: float, ramp: float) -> float:
    """int_0^t ramp_factor (s): the drive's displacement per unit drift velocity."""
    if t <= 0.0:
        return 0.0
    if ramp <= 0.0:
        return t
    if t >= ramp:
        return 0.5 * ramp + (t - ramp)
    return 0.5 * t - 0.5 * ramp / math.pi * math.sin(math.pi * t / ramp)


@dataclass
class Control:
    """Prescribed at time t: the velocity of the boundary band, the drift velocity reached
    over a half-cosine ramp of ``ramp`` seconds (``time.ramp``; 0 = from the start), and the
    velocity of a structure moved by ``structure.motion``, reached over the same ramp."""
    drift_velocity: np.ndarray
    ramp: float = 0.0
    structure_velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @property
    def relative_drift(self) -> np.ndarray:
        """The ice's drift relative to the structure (m/s, (3,))."""
        return self.drift_velocity - self.structure_velocity

    def structure_velocity_at(self, t: float) -> np.ndarray:
        """Prescribed velocity (m/s, (3,)) of a moving structure at time t."""
        return self.structure_velocity * ramp_factor(t, self.ramp)

    def structure_displacement(self, t: float) -> np.ndarray:
        """How far (m, (3,)) a moving structure has gone by time t."""
        return self.structure_velocity * ramp_integral(t, self.ramp)

    def band_velocity(self, t: float) -> np.ndarray:
        """Prescribed velocity (m/s, (3,)) of the band at time t."""
        return self.drift_velocity * ramp_factor(t, self.ramp)

    def drive_displacement(self, t: float) -> np.ndarray:
        """How far (m, (3,)) the drive has moved the band by time t."""
        return self.drift_velocity * ramp_integral(t, self.ramp)


@dataclass
class State:
    """What changes during a run: one flat record of per-point arrays (plus the method's own
    fields in ``own``), each field named once, so that the checkpoint, the mirror plane and
    the writers walk the fields by name. Its owners read it through records of their own,
    views of these arrays (``ice_fields``: the ice's stress state; ``work_record``: the
    cumulative works; ``contact_record``: the contact's fields); docs/design-notes.md says
    why the arrays are not split into nested records."""
    t: float
    step: int
    position: np.ndarray         # (N, 3)
    velocity: np.ndarray         # (N, 3)
    density: np.ndarray          # (N,)
    stress: np.ndarray           # (N, 3, 3) Cauchy, tension positive
    plastic_strain: np.ndarray   # (N,)
    failed: np.ndarray           # (N,) uint8
    correction: np.ndarray       # (N, 3, 3) renormalization C_i
    corrected_stress: np.ndarray  # (N, 3, 3) sigma_i C_i
    velocity_gradient: np.ndarray  # (N, 3, 3) L_i (1/s)
    volume: np.ndarray           # (N,) m_i / rho_i (m^3)
    acceleration: np.ndarray     # (N, 3) internal (SPH) acceleration
    contact_force: np.ndarray    # (N, 3) N on each particle
    contact_point: np.ndarray    # (N, 3)
    contact_face: np.ndarray     # (N,) int32, structure face touched (-1: none)
    stress_work: np.ndarray      # (N,) J, cumulative V sigma:D dt
    plastic_work: np.ndarray     # (N,) J
    crush: np.ndarray            # (N, 2): equivalent plastic strain since failure (crushed
    #                              mode) and volumetric strain int tr(D) dt (constitutive/crushed)
    crushed_work: np.ndarray     # (N,) J dissipated in the crushed state (crushed mode)
    newly_failed: np.ndarray     # (N,) uint8 scratch
    visc_power: np.ndarray       # (N,) W
    art_stress: np.ndarray       # (N, 3, 3) Gray artificial stress R_i (zeros if off)
    # the method's own per-point fields, a dataclass the method allocates (TL's TLFields,
    # MLS's MLSFields, FEM's ElementFields); None for the symmetric formulation
    own: object = None

    def ice_fields(self) -> IceFields:
        """The stress state as the passes take it (records.IceFields, the state's arrays)."""
        return IceFields(self.stress, self.plastic_strain, self.crush, self.failed,
                         self.newly_failed)

    def work_record(self) -> Work:
        """The cumulative works as the passes take them (records.Work, the state's arrays)."""
        return Work(self.stress_work, self.plastic_work, self.crushed_work)

    def contact_record(self) -> ContactOut:
        """The contact's fields as its pass writes them (records.ContactOut, the state's
        arrays): force on each point, contact point, face touched."""
        return ContactOut(self.contact_force, self.contact_point, self.contact_face)

    @classmethod
    def initial(cls, model: Model, velocity: np.ndarray, sph: bool = True) -> "State":
        """The state at t = 0. ``sph`` False (FEM nodes): correction, corrected_stress,
        velocity_gradient and art_stress, which only the SPH passes use, are (0, 3, 3)."""
        n = model.num_particles
        m = n if sph else 0
        eye = np.broadcast_to(np.eye(3), (m, 3, 3)).copy()
        return cls(t=0.0, step=0,
                   position=model.position0.copy(),
                   velocity=np.ascontiguousarray(np.broadcast_to(velocity, (n, 3)).copy()),
                   density=model.reference_density.copy(),
                   stress=np.zeros((n, 3, 3)),
                   plastic_strain=np.zeros(n),
                   failed=np.zeros(n, dtype=np.uint8),
                   correction=eye,
                   corrected_stress=np.zeros((m, 3, 3)),
                   velocity_gradient=np.zeros((m, 3, 3)),
                   volume=model.mass / model.reference_density,
                   acceleration=np.zeros((n, 3)),
                   contact_force=np.zeros((n, 3)),
                   contact_point=np.zeros((n, 3)),
                   contact_face=np.full(n, -1, dtype=np.int32),
                   stress_work=np.zeros(n),
                   plastic_work=np.zeros(n),
                   crush=np.zeros((n, 2)),
                   crushed_work=np.zeros(n),
                   newly_failed=np.zeros(n, dtype=np.uint8),
                   visc_power=np.zeros(n),
                   art_stress=np.zeros((m, 3, 3)))
