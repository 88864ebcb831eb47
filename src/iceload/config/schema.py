"""Case schema: frozen, validated configuration (pydantic v2).

Every section forbids unknown keys; values are range-checked; choices are Enums; every
number must be finite (one rule for all floats and tuples: ``allow_inf_nan=False``, so an
``inf`` or ``nan`` can never reach a compiled loop, where it would spin or give dt = 0).
Defaults are the study's values (Filatov 2022, docs/physics.md section 1), so a case file
holds only what differs. Units are SI throughout.
"""
from __future__ import annotations

from enum import Enum

from pydantic import BaseModel, Field, field_validator, model_validator

from ..failure_modes import FAILURE_MODES
from .bounds import (CFL_MIN, MASS_SCALE_TESTED, MAX_DENSITY, MAX_DIAMETER, MAX_FRICTION,
                     MAX_GRAVITY, MAX_HEIGHT, MAX_MASS_SCALE, MAX_MODULUS, MAX_TIME, MIN_DENSITY,
                     MIN_MODULUS, Height, Speed, _Section)
from .ice_sections import IceSection
from .methods import METHOD_NAMES, METHODS, method_spec, registered


# the built-in methods as an enumeration, for code that lists them; method.name itself is a
# string checked against the registry (config/methods.py), so a registered plug-in is valid
MethodName = Enum("MethodName", {n.upper(): n for n in METHOD_NAMES}, type=str)


class KernelName(str, Enum):
    CUBIC = "cubic"
    QUARTIC = "quartic"


# what failed ice becomes: the names of the failure-mode registry (iceload/failure_modes.py)
FailedParticles = Enum("FailedParticles", {m.name.upper(): m.name for m in FAILURE_MODES},
                       type=str)


class ErosionMass(str, Enum):
    """FEM: what happens to an eroded element's mass (LS-DYNA keeps it on the nodes)."""
    KEEP = "keep"
    REMOVE = "remove"


class StructureShape(str, Enum):
    CYLINDER = "cylinder"
    PYRAMIDS = "pyramids"
    RING = "ring"
    MESH = "mesh"


class StructureModel(str, Enum):
    """The structure models by name (structure/structure.STRUCTURE_MODELS: one class each)."""
    RIGID = "rigid"
    BEAM = "beam"
    OSCILLATOR = "oscillator"


SAFE_NAME = r"^[A-Za-z0-9][A-Za-z0-9._-]{0,99}$"



class CaseSection(_Section):
    name: str = Field("case", pattern=SAFE_NAME,
                      description="a file name (letters, digits, '.', '_', '-'; it names the "
                                  "default output folder results/<name>)")
    dimension: int = Field(3, description="3 (the product) or 2 (plane strain)")
    symmetry: str = Field("none", description="'xz': model the half y > 0 of a problem "
                                              "symmetric about the plane y = 0 (docs/symmetry.md)"
                                              "; 'none': the whole")

    @field_validator("symmetry")
    @classmethod
    def _symmetry(cls, v: str) -> str:
        if v not in ("none", "xz"):
            raise ValueError(f"{v!r}: 'none' or 'xz' (the plane y = 0)")
        return v

    @field_validator("dimension")
    @classmethod
    def _dim(cls, v: int) -> int:
        if v not in (2, 3):
            raise ValueError("must be 2 (plane strain) or 3")
        return v


# time-step factor: the largest that ran stably on the smooth column (0.25 m, 0.1 s, no ramp:
# the first-contact impact and crushing) for every SPH formulation (1.0 blew up within 20
# steps) and for FEM (0.8 gave a 54 % energy error; each method's limit is its registry
# entry's cfl_max); above the entry's cfl_tested (the largest factor at which the 1 s loads
# of the three study shapes stayed unchanged, docs/time-step.md) a warning
CFL_MAX = max(m.cfl_max for m in METHODS.values())
# particles through the ice thickness below which the crushing peak is not converged with
# the spacing (docs/resolution: the smooth column, symmetric, 2 s: peak 3.70 / 3.15 / 2.83 MN
# at 2 / 3 / 4 particles, the load's fluctuation twice as large at 2 as at 3 or 4)
PEAK_LAYERS = 3
# a dry sheet's first sag under its own weight (twice the static bending stress) above this
# share of the tensile failure stress draws a warning
SELF_WEIGHT_WARNING = 0.5


class TimeSection(_Section):
    end: float = Field(1.0, gt=0.0, le=MAX_TIME, description="simulated time, s")
    cfl: float = Field(0.3, ge=CFL_MIN, le=CFL_MAX,
                       description="dt = cfl * min h/(c+|v|); stable up to 0.8 (SPH) and 0.7 "
                                   "(FEM), tested to 0.5 (docs/faults.md)")
    cfl_by_method: dict[str, float] = Field(
        default_factory=dict,
        description="the step factor per method.name (e.g. {mls = 0.3}), used where "
                    "time.cfl is not given; a method not named gets time.cfl's default "
                    "(docs/time-step.md)")
    output_interval: float = Field(1.0e-3, gt=0.0, le=MAX_TIME, description="s between rows of loads.csv")
    snapshot_interval: float = Field(0.05, ge=0.0, le=MAX_TIME, description="s between VTU frames, 0 = none")
    max_steps: int = Field(0, ge=0, le=2 ** 62, description="stop after this many steps (0 = no limit)")
    checkpoint_interval: float = Field(
        0.1, ge=0.0, le=MAX_TIME, description="s of simulated time between checkpoints (checkpoint.h5, for "
                                 "iceload run --resume); 0 = none")
    ramp: float = Field(0.1, ge=0.0, le=MAX_TIME,
                        description="s over which the drive rises from rest to the drift velocity "
                                    "(half-cosine); 0 = the whole sheet starts at the drift "
                                    "velocity (the study's initial condition)")
    startup: float = Field(0.1, ge=0.0, le=MAX_TIME,
                           description="s after the first contact that the crushing peak leaves "
                                       "out (the first-contact window; the ramp is left out too)")
    load_filter: float = Field(0.02, gt=0.0, le=MAX_TIME,
                               description="s, width of the moving average applied to the "
                                           "per-step support reaction for the peak figures "
                                           "(independent of output_interval)")

    @field_validator("cfl_by_method")
    @classmethod
    def _method_factors(cls, v):
        for name, f in v.items():
            if name not in registered():
                raise ValueError(f"time.cfl_by_method: unknown method {name!r}: one of "
                                 f"{', '.join(registered())}")
            cap = method_spec(name).cfl_max
            if not 0.0 < f <= cap:
                raise ValueError(f"time.cfl_by_method.{name} = {f:g}: must be in (0, {cap:g}], "
                                 f"the {method_spec(name).label} step's stable range")
        return v


class SymmetricOptions(_Section):
    """[method.symmetric]: the symmetric renormalized formulation's own keys."""
    crushed_stabilization: float = Field(
        0.1, ge=0.0, le=10.0,
        description="crushed mode: coefficient of the zero-energy-mode control on the pairs "
                    "that touch crushed ice (the MLS formulation's rate form, whose "
                    "stabilization is 0.1 too); 0 = off")


class TotalLagrangianOptions(_Section):
    """[method.total_lagrangian]."""
    stabilization: float = Field(0.1, ge=0.0, le=10.0,
                                 description="zero-energy-mode (hourglass) control coefficient")
    reference_update: float = Field(
        0.05, ge=0.0, le=1.0,
        description="Green strain (Frobenius norm) of any particle at which the reference "
                    "configuration moves to the current one and the bonds are found anew, so "
                    "that crushed ice can flow (0: never, the pure total Lagrangian form)")


class MLSOptions(_Section):
    """[method.mls]."""
    ql: float = Field(0.01, ge=0.0, le=1.0,
                      description="moment-matrix regularisation (LS-DYNA QL)")
    stabilization: float = Field(0.1, ge=0.0, le=10.0,
                                 description="incremental zero-energy-mode stabilisation")


class FEMOptions(_Section):
    """[method.fem]."""
    hourglass: float = Field(0.1, ge=0.0, le=1.0,
                             description="Flanagan-Belytschko viscous hourglass coefficient "
                                         "(LS-DYNA QM)")
    erosion_mass: ErosionMass = ErosionMass.KEEP
    erosion_min_length: float = Field(
        0.2, gt=0.0, lt=1.0,
        description="with the crushed model: an element is eroded only when it is too "
                    "distorted to go on (inverted, volume ratio outside 0.1-10, or its length "
                    "below this fraction of the spacing, which would cut the time step)")
    mass_scaling: float = Field(
        0.0, ge=0.0, lt=1.0,
        description="selective mass scaling (LS-DYNA DT2MS < 0): an element shorter than this "
                    "fraction of the spacing gets the mass that gives it the time step of an "
                    "element of that length (0: off); nodal momentum is kept")


# the flat [method] keys of earlier versions -> the method table(s) that now hold them
FLAT_METHOD_KEYS = {
    "mls_ql": (("mls", "ql"),),
    "stabilization": (("total_lagrangian", "stabilization"), ("mls", "stabilization")),
    "crushed_stabilization": (("symmetric", "crushed_stabilization"),),
    "hourglass": (("fem", "hourglass"),),
    "erosion_mass": (("fem", "erosion_mass"),),
    "erosion_min_length": (("fem", "erosion_min_length"),),
}


def move_flat_method_keys(data):
    """Accept the flat keys of earlier versions (method.mls_ql = ...) by moving them into
    their method's table; the same key given both ways must agree."""
    if not isinstance(data, dict) or not any(k in data for k in FLAT_METHOD_KEYS):
        return data
    data = dict(data)
    for key, targets in FLAT_METHOD_KEYS.items():
        if key not in data:
            continue
        value = data.pop(key)
        for table, name in targets:
            section = data.get(table)
            section = dict(section) if isinstance(section, dict) else \
                (section.model_dump() if isinstance(section, BaseModel) else {})
            if name in section and section[name] != value:
                raise ValueError(f"method.{key} = {value!r} and method.{table}.{name} = "
                                 f"{section[name]!r} disagree: give method.{table}.{name} "
                                 f"only (method.{key} is its old name)")
            section[name] = value
            data[table] = section
    return data


class MethodSection(_Section):
    @field_validator("name")
    @classmethod
    def _known_method(cls, v):
        if v not in registered():
            raise ValueError(f"unknown method {v!r}: one of {', '.join(registered())}")
        return v

    @model_validator(mode="before")
    @classmethod
    def _flat_keys(cls, data):
        return move_flat_method_keys(data)

    name: str = Field("symmetric", description="the method: " + ", ".join(METHOD_NAMES)
                      + " (or one added with iceload.config.methods.register)")
    kernel: KernelName = KernelName.CUBIC
    smoothing_factor: float = Field(
        1.2, ge=1.0, le=2.0,
        description="h = smoothing_factor * spacing for the cubic kernel (support 2h); "
                    "the quartic kernel (support h) uses twice that h so the support is the same")
    failed_particles: FailedParticles = FailedParticles.CRUSHED
    failed_contact: bool = True
    viscosity_alpha: float = Field(0.06, ge=0.0, le=10.0, description="Monaghan linear coefficient (LS-DYNA Q2)")
    viscosity_beta: float = Field(1.5, ge=0.0, le=10.0, description="Monaghan quadratic coefficient (LS-DYNA Q1)")
    artificial_stress: float = Field(0.0, ge=0.0, le=1.0, description="Gray et al. epsilon (0 = off)")
    artificial_stress_exponent: int = Field(
        4, ge=1, le=31, description="Gray et al. n of (W/W(dp))^n; an integer, applied by "
        "multiplications in the branch-free pair loop")
    neighbor_skin: float = Field(0.2, gt=0.0, le=1.0, description="Verlet skin as a fraction of h")
    mass_scale: float = Field(
        1.0, ge=1.0, le=MAX_MASS_SCALE,
        description="SPH mass scaling: every particle's mass and density this many times the "
                    "ice's (1 = off), so the step grows as its square root; weight and buoyancy "
                    "stay the physical ones (docs/time-step.md); FEM has method.fem.mass_scaling")
    # each method's own options table ([method.symmetric], [method.mls], ...)
    symmetric: SymmetricOptions = SymmetricOptions()
    total_lagrangian: TotalLagrangianOptions = TotalLagrangianOptions()
    mls: MLSOptions = MLSOptions()
    fem: FEMOptions = FEMOptions()


class EnvironmentSection(_Section):
    gravity: float = Field(9.81, ge=0.0, le=MAX_GRAVITY, description="m/s^2, acts in -z")
    water: bool = False
    water_density: float = Field(1025.0, ge=500.0, le=2000.0, description="kg/m^3")


class BeamSection(_Section):
    """Elastic steel column (structure.model = "beam"): Timoshenko beam elements, fixed base."""
    outer_diameter: float = Field(0.0, ge=0.0, le=MAX_DIAMETER, description="m; 0 = structure.diameter")
    wall_thickness: float = Field(0.05, gt=0.0, le=MAX_DIAMETER, description="m, tubular section")
    youngs_modulus: float = Field(2.06e11, ge=MIN_MODULUS, le=MAX_MODULUS, description="Pa")
    poisson_ratio: float = Field(0.3, gt=0.0, lt=0.5)
    density: float = Field(7850.0, ge=MIN_DENSITY, le=MAX_DENSITY, description="kg/m^3")
    elements: int = Field(40, ge=2, le=2000, description="beam elements from base to top")
    damping_ratio: float = Field(0.0, ge=0.0, lt=1.0,
                                 description="stiffness-proportional damping at the first mode")
    added_mass: float = Field(0.0, ge=0.0, le=1.0e7, description="kg/m of column, e.g. internal water")
    subcycle: bool = Field(False, description="the column takes as many steps of its own as "
                           "its explicit limit needs within each step of the ice, the ice's "
                           "load held over it, so the column no longer limits the ice's step "
                           "(docs/time-step.md)")


class OscillatorSection(_Section):
    """A one-degree-of-freedom structure (structure.model = "oscillator"): the whole
    structure, rigid, on a linear spring and a viscous damper at the waterline, moving in
    the drift direction only (the unit vector of the ice's drift relative to the structure)."""
    mass: float = Field(1.0e5, gt=0.0, le=1.0e12, description="kg, the modal mass")
    frequency: float = Field(5.0, gt=0.0, le=1.0e3, description="Hz, undamped natural frequency")
    damping_ratio: float = Field(0.02, ge=0.0, lt=1.0, description="fraction of critical")


class MotionSection(_Section):
    """A prescribed motion of a rigid structure: a constant velocity, reached over
    time.ramp as the ice's drift is."""
    velocity: tuple[Speed, Speed, Speed] = Field(
        (0.0, 0.0, 0.0), description="m/s of the structure (0: fixed)")


class PyramidsSection(_Section):
    """Pyramidal ice-breaking add-ons around the column at the waterline (docs/physics.md section 1)."""
    count: int = Field(8, ge=1, le=64)
    base_height: float = Field(1.5, gt=0.0, le=MAX_DIAMETER, description="m, on the column surface")
    base_width: float = Field(0.75, gt=0.0, le=MAX_DIAMETER, description="m, on the column surface")
    protrusion: float = Field(0.5, gt=0.0, le=MAX_DIAMETER, description="m, apex beyond the column surface")
    apex_z: float = Field(0.0, ge=-MAX_HEIGHT, le=MAX_HEIGHT, description="m, height of the apex (waterline = 0)")
    phase: float = Field(180.0, ge=-360.0, le=360.0, description="deg, azimuth of the first pyramid from +x; 180 = "
                                            "facing the drift")


class RingSection(_Section):
    """Ring (knife-edge collar) add-on: two conical faces meeting at the outer edge."""
    outer_diameter: float = Field(3.0, gt=0.0, le=MAX_DIAMETER, description="m, at the knife edge")
    upper_angle: float = Field(45.0, gt=0.0, lt=90.0, description="deg from horizontal")
    lower_angle: float = Field(45.0, gt=0.0, lt=90.0, description="deg from horizontal")
    edge_z: float = Field(0.0, ge=-MAX_HEIGHT, le=MAX_HEIGHT, description="m, height of the knife edge")


class MeshSection(_Section):
    """A user structure from a triangle mesh file (STL/OBJ/PLY), watertight, outward normals."""
    file: str = ""
    scale: float = Field(1.0, ge=1.0e-6, le=1.0e6, description="the mesh file's unit in m (1e-3 for mm)")
    offset: tuple[Height, Height, Height] = Field((0.0, 0.0, 0.0), description="m")
    rotation_z: float = Field(0.0, ge=-360.0, le=360.0, description="deg about the z axis, applied before the offset")


class StructureSection(_Section):
    shape: StructureShape = StructureShape.CYLINDER
    diameter: float = Field(2.0, gt=0.0, le=MAX_DIAMETER, description="m")
    base_z: float = Field(-10.0, ge=-MAX_HEIGHT, le=MAX_HEIGHT, description="m, fixed base; moments are taken about (0,0,base_z)")
    top_z: float = Field(10.0, ge=-MAX_HEIGHT, le=MAX_HEIGHT, description="m, top of the column")
    model: StructureModel = StructureModel.RIGID
    friction: float = Field(0.01, ge=0.0, le=MAX_FRICTION, description="Coulomb coefficient ice-structure")
    static_friction: float = Field(-1.0, ge=-1.0, le=MAX_FRICTION, description="Coulomb static coefficient; < 0 = friction")
    beam: BeamSection = BeamSection()
    oscillator: OscillatorSection = OscillatorSection()
    motion: MotionSection = MotionSection()
    pyramids: PyramidsSection = PyramidsSection()
    ring: RingSection = RingSection()
    mesh: MeshSection = MeshSection()

    @model_validator(mode="after")
    def _heights(self) -> "StructureSection":
        od = self.beam.outer_diameter or self.diameter
        if self.model is StructureModel.BEAM and not self.beam.wall_thickness < 0.5 * od:
            raise ValueError(f"structure.beam.wall_thickness = {self.beam.wall_thickness:g}: must "
                             f"be below half the outer diameter ({0.5 * od:g} m)")
        if self.shape is StructureShape.RING and not self.ring.outer_diameter > self.diameter:
            raise ValueError(f"structure.ring.outer_diameter = {self.ring.outer_diameter:g}: must "
                             f"exceed structure.diameter = {self.diameter:g}")
        if self.shape is StructureShape.MESH and not self.mesh.file:
            raise ValueError("structure.mesh.file = '': a mesh file is required with "
                             "structure.shape = 'mesh'")
        if self.shape is not StructureShape.MESH and self.mesh.file:
            raise ValueError(f"structure.mesh.file = {self.mesh.file!r}: applies only to "
                             f"structure.shape = 'mesh' (the shape is {self.shape.value!r}; set "
                             "the shape or remove the key)")
        if any(self.motion.velocity) and self.model is not StructureModel.RIGID:
            raise ValueError(f"structure.motion.velocity = {list(self.motion.velocity)} with "
                             f"structure.model = {self.model.value!r}: a prescribed motion "
                             "moves a rigid structure (a moving base under an elastic "
                             "structure is not modelled)")
        if not self.base_z < 0.0 < self.top_z:
            raise ValueError(f"structure.base_z = {self.base_z:g}, top_z = {self.top_z:g}: "
                             "the column must cross the waterline (base_z < 0 < top_z)")
        return self


class ContactSection(_Section):
    penalty_scale: float = Field(
        1.0, gt=0.0, le=10.0,
        description="normal stiffness k = penalty_scale * E * spacing (N/m) per particle")
    damping: float = Field(0.1, ge=0.0, le=1.0, description="fraction of critical damping")
    thickness: float = Field(0.5, gt=0.0, le=2.0,
                             description="contact distance as a fraction of the spacing")
    sdf_resolution: float = Field(0.25, gt=0.0, le=1.0,
                                  description="signed-distance grid spacing / particle spacing")


class CaseConfig(_Section):
    case: CaseSection = CaseSection()
    time: TimeSection = TimeSection()
    method: MethodSection = MethodSection()
    ice: IceSection = IceSection()
    environment: EnvironmentSection = EnvironmentSection()
    structure: StructureSection = StructureSection()
    contact: ContactSection = ContactSection()

    @model_validator(mode="before")
    @classmethod
    def _method_cfl(cls, data):
        """time.cfl from time.cfl_by_method for the case's method where time.cfl is not
        given: so an override of time.cfl (--set, a sweep) always wins, and the resolved case
        (config.toml of a run) keeps the factor it ran with."""
        if not isinstance(data, dict):
            return data
        t = data.get("time")
        if not isinstance(t, dict) or "cfl" in t or not isinstance(t.get("cfl_by_method"), dict):
            return data
        m = data.get("method", {})
        name = m.get("name", MethodSection.model_fields["name"].default) \
            if isinstance(m, dict) else getattr(m, "name", None)
        if name in t["cfl_by_method"]:
            data = {**data, "time": {**t, "cfl": t["cfl_by_method"][name]}}
        return data

    @model_validator(mode="after")
    def _supported(self) -> "CaseConfig":
        spec = method_spec(self.method.name)
        if self.ice.regions and not spec.is_sph:
            raise ValueError(f"ice.regions with method.name = {spec.name!r}: a second material "
                             "is for the SPH formulations only (the mesh's elements have one)")
        if self.method.mass_scale != 1.0:
            self._check_mass_scale(spec)
        if self.time.cfl > spec.cfl_max:
            raise ValueError(f"time.cfl = {self.time.cfl:g} with method.name = {spec.name!r}: "
                             f"the {spec.label} step is stable up to {spec.cfl_max:g}"
                             + (" (at 0.8 the energy balance was off by 54 %)"
                                if spec.name == "fem" else ""))
        if self.case.dimension not in spec.dimensions:
            raise ValueError(f"method.name = {spec.name!r} with dimension = "
                             f"{self.case.dimension}: it supports dimension "
                             f"{' or '.join(map(str, spec.dimensions))}"
                             + (" (8-node hexahedra only)" if spec.name == "fem" else ""))
        if self.environment.water and not spec.water:
            raise ValueError(f"environment.water = true with method.name = {spec.name!r}: "
                             "buoyancy is not available for it yet (use water = false)")
        if self.case.dimension == 2 and (self.structure.shape is not StructureShape.CYLINDER
                                         or self.structure.model is not StructureModel.RIGID):
            raise ValueError(f"structure.shape = {self.structure.shape.value!r}, model = "
                             f"{self.structure.model.value!r}: dimension = 2 (plane strain) "
                             "supports only the rigid 'cylinder' (a flat wall)")
        if self.case.dimension == 2 and self.environment.water:
            raise ValueError("environment.water = true: buoyancy needs dimension = 3")
        if self.case.symmetry == "xz":
            self._check_symmetry()
        return self

    def _check_mass_scale(self, spec) -> None:
        """Where the SPH mass scaling would change what the run is for, it is refused."""
        s = self.method.mass_scale
        if not spec.is_sph:
            raise ValueError(f"method.mass_scale = {s:g} with method.name = {spec.name!r}: it "
                             "scales SPH particles; FEM's lever is method.fem.mass_scaling")
        if self.structure.model is StructureModel.OSCILLATOR:
            raise ValueError(f"method.mass_scale = {s:g} with structure.model = 'oscillator': "
                             "the ice's inertia against a vibrating structure is what such a "
                             "run is for; run it unscaled (method.mass_scale = 1)")

    def _check_symmetry(self) -> None:
        """What case.symmetry = 'xz' needs of the case itself (the structure's mesh is
        checked when it is built: model.builder.check_symmetric)."""
        if self.case.dimension != 3:
            raise ValueError("case.symmetry = 'xz' needs dimension = 3 (a plane-strain case "
                             "has no y direction)")
        if self.ice.drift_velocity[1] != 0.0:
            raise ValueError(f"case.symmetry = 'xz' with ice.drift_velocity = "
                             f"{list(self.ice.drift_velocity)}: a drift across the plane y = 0 "
                             "is not symmetric about it (its y component must be 0)")
        if self.structure.motion.velocity[1] != 0.0:
            raise ValueError(f"case.symmetry = 'xz' with structure.motion.velocity = "
                             f"{list(self.structure.motion.velocity)}: a motion across the "
                             "plane y = 0 is not symmetric about it (its y component must be 0)")
        cells = int(round(self.ice.width / self.ice.spacing))
        if cells % 2:
            raise ValueError(f"case.symmetry = 'xz': ice.width / ice.spacing = "
                             f"{self.ice.width:g} / {self.ice.spacing:g} gives {cells} cells "
                             "across the sheet, an odd number, so a row of cells would sit on "
                             "the plane y = 0; choose a width of an even number of spacings "
                             f"(e.g. {(cells + 1) * self.ice.spacing:g} m)")
        spec = method_spec(self.method.name)
        if not spec.symmetry:
            raise ValueError(f"case.symmetry = 'xz' with method.name = {spec.name!r}: the "
                             f"{spec.label} method does not support a symmetry plane")

    def warnings(self) -> list[str]:
        """Settings that are allowed but outside what was tested (printed by validate and
        run, and kept in the summary)."""
        out = []
        spec = method_spec(self.method.name)
        if self.time.cfl > spec.cfl_tested:
            out.append(f"time.cfl = {self.time.cfl:g} is above {spec.cfl_tested:g}, the largest "
                       f"step factor at which the {spec.label} loads were measured unchanged "
                       "(docs/time-step.md): watch the energy_balance_error")
        out += self._mass_scale_warnings()
        layers = self.ice.thickness / self.ice.spacing
        if self.case.dimension == 3 and layers < PEAK_LAYERS - 0.05:     # 0.167 m: 2.99
            out.append(f"ice.spacing = {self.ice.spacing:g} puts {layers:.3g} particles through "
                       f"the {self.ice.thickness:g} m ice: below {PEAK_LAYERS} the crushing "
                       "peak is not resolution-converged (the smooth column's at 2 particles "
                       "is 31 % above the one at 4, its steady mean within 7 %; "
                       "docs/resolution): read the steady mean, or refine for the peak")
        sw = self.self_weight_stress()
        tension = self.ice.failure.max_principal_stress
        if sw is not None and 2.0 * sw >= SELF_WEIGHT_WARNING * tension:
            across = self.ice.width ** 2 <= 6.0 * self.ice.length ** 2
            span = (f"a strip clamped across its {self.ice.width:g} m width" if across else
                    f"a cantilever from its back edge, {self.ice.length:g} m long")
            out.append(f"the dry sheet (no water) hangs in its drive band on three edges: its "
                       f"own weight bends it to about {sw / 1e6:.2g} MPa ({span}; up to twice "
                       f"that, {2 * sw / 1e6:.2g} MPa, as it first sags), "
                       f"{2 * sw / tension:.0%} of the tensile "
                       "failure stress: it may crack with no contact at all; for a crushing "
                       "load use environment.gravity = 0 (as the validation runs do) or a "
                       "narrower sheet")
        return out

    def _mass_scale_warnings(self) -> list[str]:
        """Where the SPH mass scaling was measured to move the loads (docs/time-step.md)."""
        s = self.method.mass_scale
        if s == 1.0:
            return []
        out = []
        shape = self.structure.shape
        if shape is not StructureShape.CYLINDER:
            out.append(f"method.mass_scale = {s:g} with structure.shape = {shape.value!r}: on "
                       "the study's add-ons the scaling moved the loads already at 4 (the "
                       "ring's steady mean +13 %, its peak up to +32 %, the pyramids' up to "
                       "+65 %; docs/time-step.md): where the ice bends, rides up and splits, "
                       "those motions carry its inertia; compare with an unscaled run")
        elif s > MASS_SCALE_TESTED:
            out.append(f"method.mass_scale = {s:g} is above {MASS_SCALE_TESTED:g}, the largest "
                       "factor at which the smooth column's loads were measured unchanged "
                       "(the steady mean rose 7 % at 9; docs/time-step.md): the extruded "
                       "crushed ice carries s times its inertia")
        if self.environment.water:
            out.append(f"method.mass_scale = {s:g} in water: weight and buoyancy stay the "
                       "physical ones, but the sheet's heave and its flexural waves are "
                       f"{s ** 0.5:.3g} times slower")
        return out

    def self_weight_stress(self) -> float | None:
        """Bending stress (Pa) of a dry 3D sheet under its own weight, held on its back and
        side edges and free at the front: the smaller of a strip clamped across the width,
        rho g W^2 / (2 h) (M = q W^2 / 12, sigma = 6 M / h^2), and a cantilever from the back,
        3 rho g L^2 / h; None in 2D, in water or without gravity. Gravity is on from t = 0
        with the sheet flat, so the first sag reaches about twice this (a suddenly applied
        load)."""
        g = self.environment.gravity
        if self.case.dimension != 3 or self.environment.water or g <= 0.0:
            return None
        rho, h = self.ice.material.density, self.ice.thickness
        return min(rho * g * self.ice.width ** 2 / (2.0 * h),
                   3.0 * rho * g * self.ice.length ** 2 / h)

    # convenience -----------------------------------------------------------------
    @property
    def relative_drift(self) -> tuple[float, float, float]:
        """The ice's drift relative to the structure (m/s): ice.drift_velocity less
        structure.motion.velocity. Every figure that reads "the drift" (the travel, the
        reference's width across it, the steady window, the time-step estimate, the speed
        warning) reads this one."""
        return tuple(float(a - b) for a, b in zip(self.ice.drift_velocity,
                                                   self.structure.motion.velocity))

    @property
    def static_friction(self) -> float:
        s = self.structure.static_friction
        return self.structure.friction if s < 0 else s

    @property
    def smoothing_length(self) -> float:
        """h of the chosen kernel (m): cubic h = f*dx (support 2h), quartic h = 2 f dx (support h)."""
        h = self.method.smoothing_factor * self.ice.spacing
        return 2.0 * h if self.method.kernel is KernelName.QUARTIC else h

