"""The structure during a run: a body with its geometry, signed-distance grid, pose and
support reaction, one class per structure model, registered by name (STRUCTURE_MODELS,
the names of ``structure.model``).

Every model owns a pose (geometry/pose.py: where its own frame is and how it moves), which is
all the contact pass reads, and answers two calls of the coupler (simulation/coupler.py),
which steps it beside the ice: ``place(control, t)`` puts it where a prescribed motion has it
at time t, before the ice step; ``advance(state, dt)`` moves it under the contact forces of the
step just taken.

``RigidStructure`` is fixed, or moved at the prescribed velocity of ``structure.motion``; its
support reaction is the sum of the contact forces (moments about the base point).
``BeamStructure`` carries the same surface on an elastic Timoshenko column (structure/beam.py)
clamped at the base: the contact forces load the column, the surface moves with the column's
axis at the waterline, and the support reaction is the column's base reaction, so the
column's vibration appears in the load history. ``OscillatorStructure`` carries it on one
degree of freedom, a mass on a linear spring and damper moving along the drift.
"""
from __future__ import annotations

import math

import numpy as np

from ..contact.loops import ANALYTIC, GRID, accumulate_faces, accumulate_panels, support_reaction
from ..geometry.pose import identity_pose, set_axis_pose, to_world
from ..geometry.sdf import build_sdf
from ..geometry.shapes import waterline_segments

PANEL = 0.5          # m, side of the local-pressure panels


def whole_reaction(half: np.ndarray) -> np.ndarray:
    """The reaction of the whole structure from the half y > 0's, for a problem symmetric
    about the plane y = 0 (moments about a point on it): the mirror half adds (Fx, -Fy, Fz,
    -Mx, My, -Mz), so Fx, Fz and My double and Fy, Mx, Mz vanish."""
    return np.array([2.0 * half[0], 0.0, 2.0 * half[2], 0.0, 2.0 * half[4], 0.0])


def record_structure_loads(structure, state, dt):
    """After the contact pass of a step: impulses per face and per panel (mesh structures),
    then the structure's own step under them (a beam column bends, an oscillator swings).
    The coupler calls it after every ice step, whatever the method."""
    if structure.mesh is not None:
        accumulate_faces(state.contact_force, state.contact_face, dt, structure.face_impulse)
        accumulate_panels(state.contact_force, state.contact_point, state.contact_face,
                          structure.panel_origin, structure.panel_size, dt,
                          structure.panel_impulse)
    structure.advance(state, dt)


def ice_load(structure, state) -> np.ndarray:
    """(Fx, Fy, Fz, Mx, My, Mz): the ice's load on the structure, minus the sum of the contact
    forces on the ice, moments about the base point; with a symmetry plane, the whole
    structure's (whole_reaction)."""
    r = support_reaction(state.contact_force, state.contact_point, structure.base_point)
    return whole_reaction(r) if structure.symmetric else r


class RigidStructure:
    model_name = "rigid"

    def __init__(self, case, geometry, sdf, dim):
        self.case = case
        self.geometry = geometry
        self.sdf = sdf
        self.dim = dim
        self.kind = ANALYTIC if geometry.analytic_cylinder else GRID
        self.radius = geometry.radius
        self.base_point = np.array([0.0, 0.0, case.structure.base_z])
        self.pose = identity_pose()     # geometry/pose.py: where the structure's frame is
        self.acceleration = np.zeros(3)  # of the frame's origin (the coupler's difference)
        self.symmetric = case.case.symmetry == "xz"
        mesh = geometry.merged()
        self.mesh = mesh
        self.face_area = np.asarray(mesh.area_faces, dtype=np.float64)
        self.face_normal = np.asarray(mesh.face_normals, dtype=np.float64)
        self.face_impulse = np.zeros((len(mesh.faces), 3))
        self.face_peak_pressure = np.zeros(len(mesh.faces))
        self._face_interval = np.zeros((len(mesh.faces), 3))
        lo = sdf.origin
        hi = sdf.origin + sdf.spacing * (np.array(sdf.shape) - 1)
        self.panel_origin = lo
        self.panel_size = PANEL
        self.panel_impulse = np.zeros(tuple(int(v) for v in np.ceil((hi - lo) / PANEL)) + (3,))

    def stable_dt(self) -> float:
        return np.inf

    def waterline_outline(self, z: float = 0.0) -> np.ndarray:
        """Segments (k, 2, 2) of the structure's section at height z (for plan views)."""
        segs = [waterline_segments(m, z)[:, :, :2] for m in self.geometry.components]
        return np.concatenate(segs) if segs else np.zeros((0, 2, 2))

    # structure.csv (io/csv.STRUCTURE_COLUMNS): written where the structure moves
    extra_columns = ()

    @property
    def moves(self) -> bool:
        """Whether the structure can move (structure.csv is written): an elastic or
        oscillating model, or a prescribed motion."""
        return self.model_name != "rigid" or any(self.case.structure.motion.velocity)

    def kinematics(self) -> dict:
        """structure.csv's motion values at this moment: the pose's translation, twist
        about z (from its rotation), their rates, the translation's acceleration."""
        p = self.pose
        return {"ux": p[0], "uy": p[1], "uz": p[2], "rz": float(np.arctan2(p[6], p[3])),
                "vx": p[12], "vy": p[13], "vz": p[14], "wz": p[17],
                "ax": self.acceleration[0], "ay": self.acceleration[1],
                "az": self.acceleration[2]}

    def world_vertices(self) -> np.ndarray:
        """The surface mesh's vertices where the structure now is (m, (k, 3))."""
        return to_world(self.pose, np.asarray(self.mesh.vertices))

    def place(self, control, t: float) -> None:
        """Where a prescribed motion has the structure at time t (the Control's): a rigid
        structure translates at structure.motion.velocity, ramped in as the drift is."""
        set_axis_pose(self.pose, control.structure_displacement(t), 0.0,
                      control.structure_velocity_at(t), 0.0)

    def advance(self, state, dt) -> None:
        """Move the structure over dt under the current contact forces (rigid: nothing)."""

    def reaction(self, state) -> np.ndarray:
        """(Fx, Fy, Fz, Mx, My, Mz) on the structure, moments about the base point; with a
        symmetry plane, of the whole structure (whole_reaction)."""
        return ice_load(self, state)

    def ice_load(self, state) -> np.ndarray:
        """The ice's load on the structure (the contact forces): for a rigid structure its
        support reaction, for a compliant one what drives it."""
        return ice_load(self, state)

    def summary(self) -> dict:
        """The structure model's own summary.json fields: for a rigid structure moved at a
        prescribed velocity, that velocity and how far it went (none for a fixed one)."""
        velocity = self.case.structure.motion.velocity
        if not any(velocity):
            return {}
        return {"motion": {"velocity_m_per_s": [float(v) for v in velocity],
                           "displacement_m": [float(v) for v in self.pose[0:3]]}}

    def interval_face_pressure(self, interval: float) -> np.ndarray:
        """Mean normal contact pressure (Pa, compression positive) on each face over the last
        output interval; updates the running peak and resets the interval accumulator."""
        fi = self.face_impulse - self._face_interval
        self._face_interval[:] = self.face_impulse
        p = -(fi * self.face_normal).sum(axis=1) / (self.face_area * max(interval, 1e-300))
        np.maximum(self.face_peak_pressure, p, out=self.face_peak_pressure)
        return p


class BeamStructure(RigidStructure):
    model_name = "beam"

    def __init__(self, case, geometry, sdf, dim):
        from .beam import BeamColumn, BeamProperties
        super().__init__(case, geometry, sdf, dim)
        st = case.structure
        props = BeamProperties.from_config(st.beam, st.diameter)
        self.column = BeamColumn(props, st.base_z, st.top_z, st.beam.elements,
                                 st.beam.damping_ratio)
        self.beam_state = self.column.initial_state()
        self._nodal = np.zeros((self.column.n_nodes, 6))
        self.peak_offset = 0.0          # largest horizontal displacement of the axis at z = 0
        # structure.beam.subcycle: steps of its own within the ice's step
        self.subcycle = bool(st.beam.subcycle)
        self.max_substeps = 1

    def place(self, control, t: float) -> None:
        """Nothing: the column's base is clamped where it stands (its pose is its bending)."""

    extra_columns = ("top_ux", "top_uy", "top_vx", "top_vy")

    def kinematics(self) -> dict:
        """The waterline section's, and the column top's lateral displacement and velocity."""
        out = super().kinematics()
        top = self.column.top_z
        ux, uy, _ = self.column.lateral_offset(self.beam_state, top)
        vx, vy, _ = self.column.lateral_velocity(self.beam_state, top)
        out.update(top_ux=float(ux), top_uy=float(uy), top_vx=float(vx), top_vy=float(vy))
        return out

    def stable_dt(self) -> float:
        """The column's explicit limit, or none when it subcycles (it then takes
        ceil(dt / limit) steps of its own in each of the ice's)."""
        return np.inf if self.subcycle else self.column.stable_dt()

    def advance(self, state, dt) -> None:
        touching = state.contact_face >= 0
        points = state.contact_point[touching]
        forces = -state.contact_force[touching]
        if self.symmetric:
            # the modelled half's contact forces and their mirror images (y -> -y): the
            # whole column is loaded, so it bends in x and twists not at all, as the whole
            # model's would
            flip = np.array([1.0, -1.0, 1.0])
            points = np.concatenate([points, points * flip])
            forces = np.concatenate([forces, forces * flip])
        loads = self.column.distribute(points, forces)
        n = max(1, math.ceil(dt / self.column.stable_dt())) if self.subcycle else 1
        self.max_substeps = max(self.max_substeps, n)
        for _ in range(n):            # the ice's load held over its step
            self.column.step(self.beam_state, loads, dt / n)
        ux, uy, rz = self.column.lateral_offset(self.beam_state, 0.0)
        vx, vy, wz = self.column.lateral_velocity(self.beam_state, 0.0)
        set_axis_pose(self.pose, (ux, uy, 0.0), rz, (vx, vy, 0.0), wz)
        self.peak_offset = max(self.peak_offset, float(np.hypot(ux, uy)))

    def reaction(self, state) -> np.ndarray:
        """The clamp's: the load the column transmits to its foundation (beam.base_reaction),
        which carries the column's vibration."""
        return self.column.base_reaction(self.beam_state)

    def summary(self) -> dict:
        """The column: its section and length, its lowest natural frequencies (Hz, clamped,
        undamped: two bending pairs, then torsion or axial, from beam.natural_frequencies;
        the add-ons' own mass is not in it) and the largest horizontal displacement of its
        axis at the waterline over the run."""
        c = self.column
        return {"column": {"length_m": c.length, "outer_diameter_m": c.props.outer_diameter,
                           "wall_thickness_m": c.props.wall_thickness,
                           "elements": c.elements, "damping_ratio": c.damping_ratio,
                           "mass_t": c.props.mass_per_length * c.length / 1e3,
                           "natural_frequencies_hz": [float(f) for f in
                                                      c.natural_frequencies(6)],
                           "subcycle": self.subcycle, "max_substeps": self.max_substeps,
                           "peak_waterline_displacement_m": self.peak_offset}}


class OscillatorStructure(RigidStructure):
    """The whole structure, rigid, on one degree of freedom: a mass m on a linear spring k
    and a viscous damper c at the waterline, moving along the unit vector e of the ice's
    drift relative to the structure (x where the ice is still),

        m x'' + c x' + k x = e . F_ice,   k = m (2 pi f)^2,  c = 2 zeta sqrt(k m),

    F_ice the ice's load on the structure (the contact forces; with a symmetry plane, the
    whole structure's). Central differences with the damping centred, as the beam column's
    (structure/beam.py): (m + c dt/2) v[n+1/2] = (m - c dt/2) v[n-1/2] + dt (F[n] - k x[n]),
    x[n+1] = x[n] + dt v[n+1/2]; its frequency error is (omega dt)^2 / 24, below 1e-6 at any
    step the ice allows. The support reaction is what the spring and the damper pass to the
    foundation, (k x + c v) e at the waterline, moments about the base point: at rest under a
    steady load it equals the load, and while the structure swings it is what the
    foundation carries (the ice's load on the structure is summary's and loads' other
    figure)."""
    model_name = "oscillator"

    def __init__(self, case, geometry, sdf, dim):
        super().__init__(case, geometry, sdf, dim)
        osc = case.structure.oscillator
        self.mass = osc.mass
        self.frequency = osc.frequency
        self.damping_ratio = osc.damping_ratio
        omega = 2.0 * np.pi * osc.frequency
        self.stiffness = osc.mass * omega ** 2
        self.damping = 2.0 * osc.damping_ratio * np.sqrt(self.stiffness * osc.mass)
        drift = np.asarray(case.relative_drift, dtype=float)
        speed = float(np.linalg.norm(drift))
        self.direction = drift / speed if speed > 0.0 else np.array([1.0, 0.0, 0.0])
        self.displacement = 0.0          # x (m) along the direction
        self.velocity = 0.0              # x' (m/s), at the half step
        self.peak_displacement = 0.0
        self.peak_velocity = 0.0

    def place(self, control, t: float) -> None:
        """Nothing: the oscillator's base stands still (its pose is its swing)."""

    def stable_dt(self) -> float:
        """0.9 of the explicit limit 2 / omega (never the binding one beside the ice's)."""
        return 0.9 * 2.0 / (2.0 * np.pi * self.frequency)

    def start(self, displacement: float, velocity: float = 0.0) -> None:
        """Set the oscillator's state (m, m/s), e.g. the free-decay check's initial offset."""
        self.displacement, self.velocity = float(displacement), float(velocity)
        self._update_pose()

    def advance(self, state, dt) -> None:
        force = float(self.direction @ ice_load(self, state)[:3])
        m, c, k = self.mass, self.damping, self.stiffness
        self.velocity = ((m - 0.5 * c * dt) * self.velocity
                         + dt * (force - k * self.displacement)) / (m + 0.5 * c * dt)
        self.displacement += dt * self.velocity
        self._update_pose()
        self.peak_displacement = max(self.peak_displacement, abs(self.displacement))
        self.peak_velocity = max(self.peak_velocity, abs(self.velocity))

    def _update_pose(self) -> None:
        set_axis_pose(self.pose, self.displacement * self.direction, 0.0,
                      self.velocity * self.direction, 0.0)

    def reaction(self, state) -> np.ndarray:
        """The foundation's load: (k x + c v) e at the waterline, moments about the base."""
        f = (self.stiffness * self.displacement + self.damping * self.velocity) * self.direction
        r = -self.base_point            # from the base point to the waterline on the axis
        return np.concatenate([f, np.cross(r, f)])

    def summary(self) -> dict:
        """The oscillator: its parameters, its direction and its largest excursion."""
        return {"oscillator": {"mass_kg": self.mass, "frequency_hz": self.frequency,
                               "damping_ratio": self.damping_ratio,
                               "stiffness_n_per_m": self.stiffness,
                               "direction": [float(v) for v in self.direction],
                               "peak_displacement_m": self.peak_displacement,
                               "peak_velocity_m_per_s": self.peak_velocity}}


# the structure models by the name of structure.model (config/schema.StructureModel)
STRUCTURE_MODELS = {"rigid": RigidStructure, "beam": BeamStructure,
                    "oscillator": OscillatorStructure}


def build_structure_model(case, geometry, ice_lo, ice_hi, dim):
    """SDF grid over the region the ice can reach and the column model (rigid or beam).

    The region is the ice's initial box swept by its drift over the run (drift velocity x
    time.end) plus a margin, cut to the structure's box plus margin: the ice that drifts past
    its initial front onto the structure must find the grid there."""
    if dim == 2:
        return Wall2D(case)
    dx = case.ice.spacing
    band = max(2.0 * case.smoothing_length, 4.0 * dx)
    margin = band + 2.0 * dx
    sweep = np.asarray(case.relative_drift, dtype=float) * case.time.end
    lo = np.array(ice_lo, dtype=float) + np.minimum(sweep, 0.0) - margin
    hi = np.array(ice_hi, dtype=float) + np.maximum(sweep, 0.0) + margin
    # the ice can ride up and down the structure: give the grid room above and below
    reach = 2.0 + case.ice.thickness
    lo[2] = min(lo[2], -reach)
    hi[2] = max(hi[2], reach)
    b_lo = np.min([m.bounds[0] for m in geometry.components], axis=0) - margin
    b_hi = np.max([m.bounds[1] for m in geometry.components], axis=0) + margin
    lo = np.maximum(lo, b_lo)
    hi = np.maximum(np.minimum(hi, b_hi), lo + dx)
    # the exact column's distance is analytic: its grid holds the face map alone
    sdf = build_sdf(geometry.components, lo, hi, case.contact.sdf_resolution * dx, band,
                    face_only=geometry.analytic_cylinder)
    return STRUCTURE_MODELS[case.structure.model.value](case, geometry, sdf, dim)


class Wall2D:
    """Plane strain: the column is its front face, a rigid flat wall at x = -D/2."""
    model_name = "rigid"
    kind = ANALYTIC

    extra_columns = ()

    def __init__(self, case):
        self.case = case
        self.radius = 0.5 * case.structure.diameter
        self.acceleration = np.zeros(3)
        self.dim = 2
        self.base_point = np.array([0.0, 0.0, case.structure.base_z])
        self.pose = identity_pose()
        self.sdf = None
        self.mesh = None

    def waterline_outline(self, z: float = 0.0):
        """None: a plane-strain wall has no waterline section (full width from the start)."""
        return None

    def stable_dt(self):
        return np.inf

    place = RigidStructure.place
    moves = RigidStructure.moves
    kinematics = RigidStructure.kinematics

    def advance(self, state, dt):
        pass

    def reaction(self, state):
        return support_reaction(state.contact_force, state.contact_point, self.base_point)

    ice_load = reaction

    def summary(self) -> dict:
        return {}
