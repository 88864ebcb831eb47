"""Builder: validated CaseConfig (+ optional particle set) -> Setup (what every method shares),
then the SPH methods' Model, initial State and Control (FEM builds its own from the Setup:
fem/builder.py)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config.schema import CaseConfig
from ..constitutive.failure import failed_mode_code
from ..contact.penalty import penalty_stiffness
from ..errors import CaseError
from ..geometry.ice_sheet import sample_sheet
from ..geometry.shapes import build_structure, front_x
from ..structure.structure import build_structure_model
from ..sph.kernels import kernel_code, kernel_w, support_factor
from ..constitutive.materials import IceMaterial, pack_table
from .model import ContactLaw, Control, Model, SPHSettings, State, Surroundings


def ice_bottom(case: CaseConfig) -> float:
    """z of the sheet's underside: centred on z = 0, or at the hydrostatic draft in water."""
    ice = case.ice
    if case.case.dimension == 3 and case.environment.water:
        return -ice.material.density / case.environment.water_density * ice.thickness
    return -0.5 * ice.thickness


def ice_sheet_particles(case: CaseConfig, geometry=None):
    """Lattice of the case's ice field, its front edge ``ice.gap`` in front of the point of
    the structure that the drifting ice reaches first (docs/physics.md section 1)."""
    ice = case.ice
    z0 = ice_bottom(case)
    if geometry is None or case.case.dimension == 2:
        front = -0.5 * case.structure.diameter
    else:
        front = front_x(geometry, z0, z0 + ice.thickness, 0.5 * ice.width)
    lat = sample_sheet(ice.length, ice.width, ice.thickness, ice.spacing,
                       x_front=front - ice.gap, z_bottom=z0,
                       boundary_layers=ice.boundary_layers, dim=case.case.dimension)
    return lat.position, lat.boundary


@dataclass
class Setup:
    """What every method builds alike from a case, before it has points of its own: the ice's
    lattice cells (centres clear of the structure, the drive band), the structure, the
    material, the drive and the domain. SPH puts a particle on each centre (``build``); FEM
    makes each cell a hexahedron (fem/builder.build_fem)."""
    case: CaseConfig
    dim: int
    centres: np.ndarray          # (N, 3) lattice cell centres (m)
    boundary: np.ndarray         # (N,) uint8: the cell is in the drive band
    velocity: np.ndarray | None  # (N, 3) initial velocities given by the caller, or None
    structure: object            # structure.structure.StructureModel
    material: IceMaterial        # the sheet's own ice, material id 0
    control: Control
    gravity: np.ndarray          # (3,) m/s^2
    bounds: np.ndarray           # (2, 3) box outside which a point has escaped
    removed: int                 # lattice cells removed inside the structure
    materials: tuple = ()        # IceMaterial per id: the sheet's, then ice.regions'
    ids: np.ndarray | None = None  # (N,) uint8: each centre's material id


def setup(case: CaseConfig, position: np.ndarray | None = None,
          boundary: np.ndarray | None = None, velocity: np.ndarray | None = None) -> Setup:
    """The case's Setup. Without ``position`` the case's ice sheet is sampled; ``velocity``
    (N,3) overrides the initial drift velocity (verification cases). Cells whose centre is
    within the contact distance of the structure are removed (a mesh placed inside the ice
    field cuts its hole)."""
    dim = case.case.dimension
    geometry = build_structure(case.structure) if dim == 3 else None
    if geometry is not None and case.structure.shape.value == "mesh":
        check_mesh_size(geometry, case)
    symmetric = case.case.symmetry == "xz"
    if symmetric and position is not None:
        raise CaseError("case.symmetry = 'xz' halves the case's own ice sheet; it cannot "
                        "be combined with particle positions given by the caller")
    if symmetric and geometry is not None:
        check_symmetric(geometry)
    if position is None:
        position, boundary = ice_sheet_particles(case, geometry)
        if symmetric:
            # the half y > 0 (no cell lies on the plane: the schema asks for an even count)
            half = position[:, 1] > 0.0
            position, boundary = position[half], boundary[half]
            if velocity is not None:
                velocity = np.asarray(velocity)[half]
    position = np.ascontiguousarray(position, dtype=np.float64)
    if boundary is None:
        boundary = np.zeros(position.shape[0], dtype=np.uint8)
    structure = build_structure_model(case, geometry, position.min(axis=0),
                                      position.max(axis=0), dim)
    keep = clear_of_structure(structure, position, case.contact.thickness * case.ice.spacing)
    removed = int((~keep).sum())
    if removed > MAX_OVERLAP * keep.size:
        raise CaseError(f"the structure overlaps the ice at t = 0: {removed} of {keep.size} "
                        f"particles ({removed / keep.size:.0%}) lie inside it or within the "
                        "contact distance; move the structure or the ice (structure.mesh.offset, "
                        "ice.gap)")
    if not keep.all():
        position = np.ascontiguousarray(position[keep])
        boundary = boundary[keep]
        if velocity is not None:
            velocity = velocity[keep]
    if position.shape[0] == 0:
        raise CaseError("no ice particle lies outside the structure")
    mat = IceMaterial.from_config(case.ice.material, case.ice.failure, case.ice.crushed,
                                  case.ice.spacing)
    materials = (mat,) + tuple(IceMaterial.from_config(*case.ice.region_sections(k),
                                                       spacing=case.ice.spacing)
                               for k in range(len(case.ice.regions)))
    ids = region_ids(case.ice.regions, position, dim)
    g = case.environment.gravity
    gravity = np.array([0.0, -g, 0.0]) if dim == 2 else np.array([0.0, 0.0, -g])
    lo = position.min(axis=0)
    hi = position.max(axis=0)
    # the domain outside which a particle counts as flung out by a blow-up: crushed ice the
    # contact throws off at up to EJECTA_SPEED (the speed above which the summary warns)
    # stays inside it for the whole run (without gravity nothing brings it back: a 4.5 s
    # run stopped when two particles thrown off at 6 m/s left a 10 m margin)
    speed = float(np.linalg.norm(case.relative_drift))
    margin = max(float((hi - lo).max()), 10.0,
                 max(EJECTA_SPEED_FACTOR * speed, EJECTA_SPEED_FLOOR) * case.time.end)
    lo = lo - margin
    hi = hi + margin
    if g > 0.0 and not case.environment.water:
        # without water, loose rubble falls freely below the sheet: the domain reaches as far
        # down as free fall goes within the run, so that falling ice is not taken for a
        # particle flung out by a blow-up (a 2 s run without it stopped at 1.64 s)
        lo[dim - 1] -= 0.5 * g * case.time.end ** 2
    drift = np.array(case.ice.drift_velocity, dtype=np.float64)
    moving = np.array(case.structure.motion.velocity, dtype=np.float64)
    if dim == 2:
        drift = np.array([drift[0], drift[2], 0.0])
        moving = np.array([moving[0], moving[2], 0.0])
    control = Control(drift_velocity=drift, ramp=case.time.ramp, structure_velocity=moving)
    return Setup(case=case, dim=dim, centres=position,
                 boundary=np.ascontiguousarray(boundary, dtype=np.uint8), velocity=velocity,
                 structure=structure, material=mat, control=control, gravity=gravity,
                 bounds=np.stack([lo, hi]), removed=removed, materials=materials, ids=ids)


def region_ids(regions, position: np.ndarray, dim: int) -> np.ndarray:
    """Each point's material id: 0, or k + 1 where its centre lies in ice.regions[k] (the
    last region holding it wins); in 2D the points' (x, y) are the case's (x, z)."""
    ids = np.zeros(position.shape[0], dtype=np.uint8)
    axes = (0, 2) if dim == 2 else (0, 1, 2)
    for k, r in enumerate(regions):
        inside = np.ones(position.shape[0], dtype=bool)
        for col, ax in enumerate(axes):
            inside &= (position[:, col] >= r.lower[ax]) & (position[:, col] <= r.upper[ax])
        ids[inside] = k + 1
    return ids


def point_model(s: Setup, position0: np.ndarray, mass: np.ndarray, boundary: np.ndarray,
                contact_distance: float, mesh_length: float | None = None,
                material_ids: np.ndarray | None = None) -> Model:
    """The Model of a method's points on the Setup ``s``: the points, their masses, drive
    flags, contact distance and CFL length are the method's; the rest (material, environment,
    contact law, viscosity) is the case's. ``mesh_length`` None: SPH particles, with the
    case's kernel settings (Model.sph) and half the kernel support as the CFL length; a length:
    the nodes of a mesh with elements of that size (FEM), no kernel, the CFL length given."""
    case = s.case
    dim = s.dim
    dx = case.ice.spacing
    sph = None
    scale = 1.0
    materials = s.materials or (s.material,)
    if mesh_length is None:
        # SPH mass scaling (method.mass_scale): every particle's mass and its material's
        # density s times, so the P-wave speed and with it the step's limit go as 1/sqrt(s)
        scale = float(case.method.mass_scale)
        materials = tuple(m.mass_scaled(scale) for m in materials)
        mass = np.asarray(mass, dtype=np.float64) * scale
        kind = kernel_code(case.method.kernel)
        h = case.smoothing_length
        sph = SPHSettings(dim=dim, kernel=kind, h=h, support=support_factor(kind) * h,
                          artificial_stress=case.method.artificial_stress,
                          artificial_stress_exponent=case.method.artificial_stress_exponent,
                          w_spacing=kernel_w(dx, h, kind, dim))
    return Model(
        dim=dim, dt_length=0.5 * sph.support if sph is not None else mesh_length,
        spacing=dx, position0=np.ascontiguousarray(position0, dtype=np.float64),
        mass=np.ascontiguousarray(mass, dtype=np.float64), density0=materials[0].density,
        boundary=np.ascontiguousarray(boundary, dtype=np.uint8),
        material=materials[0],
        material_table=pack_table(materials),
        material_ids=np.ascontiguousarray(material_ids if material_ids is not None else
                                          np.zeros(position0.shape[0], np.uint8)),
        failed_mode=failed_mode_code(case.method.failed_particles),
        failed_contact=case.method.failed_contact,
        contact=ContactLaw(
            stiffness=penalty_stiffness(case.contact.penalty_scale,
                                        case.ice.material.youngs_modulus, dx)
            * (1.0 if dim == 3 else 1.0 / dx),
            damping=case.contact.damping, distance=contact_distance,
            friction=case.structure.friction, static_friction=case.static_friction),
        surroundings=Surroundings(gravity=s.gravity, water=case.environment.water,
                                  water_density=case.environment.water_density),
        viscosity_alpha=case.method.viscosity_alpha,
        viscosity_beta=case.method.viscosity_beta,
        bounds=s.bounds,
        removed_at_start=s.removed,
        sph=sph,
        symmetry=case.case.symmetry == "xz",
        mass_scale=scale,
    )


def build(case: CaseConfig, position: np.ndarray | None = None,
          boundary: np.ndarray | None = None, velocity: np.ndarray | None = None):
    """Return (model, state, control, structure) of the SPH methods: a particle on every cell
    centre of the Setup (``setup``: the same arguments), of the cell's mass."""
    s = setup(case, position, boundary, velocity)
    n = s.centres.shape[0]
    density = np.array([m.density for m in s.materials])[s.ids]
    model = point_model(s, s.centres, density * case.ice.spacing ** s.dim, s.boundary,
                        case.contact.thickness * case.ice.spacing, material_ids=s.ids)
    v0 = s.control.band_velocity(0.0) if s.velocity is None else s.velocity
    state = State.initial(model, v0)
    return model, state, s.control, s.structure


# crushed ice thrown off by the contact moves at up to this many times the drift speed (and at
# least EJECTA_SPEED_FLOOR m/s); a faster particle is a local instability (the summary warns)
EJECTA_SPEED_FACTOR = 20.0
EJECTA_SPEED_FLOOR = 10.0
MAX_OVERLAP = 0.5     # a structure that would take more than this share of the ice is misplaced


def check_symmetric(geometry, tolerance: float = 1e-6) -> None:
    """CaseError unless the structure's surface is its own mirror image in the plane y = 0:
    every vertex mirrored (y -> -y) lands on a vertex, within ``tolerance`` of the
    structure's size."""
    from scipy.spatial import cKDTree
    mesh = geometry.merged()
    v = np.asarray(mesh.vertices, dtype=np.float64)
    size = float(np.ptp(v, axis=0).max()) if len(v) else 1.0
    mirrored = v * np.array([1.0, -1.0, 1.0])
    dist, _ = cKDTree(v).query(mirrored)
    worst = int(np.argmax(dist)) if len(dist) else 0
    if len(dist) and dist[worst] > tolerance * size:
        raise CaseError(f"case.symmetry = 'xz': the structure is not symmetric about the plane "
                        f"y = 0 (its vertex at {np.round(v[worst], 4).tolist()} has no mirror "
                        f"image; the nearest is {dist[worst]:.3g} m away); model it whole "
                        "(case.symmetry = 'none') or turn it (e.g. structure.pyramids.phase, "
                        "structure.mesh.rotation_z)")


def check_mesh_size(geometry, case: CaseConfig) -> None:
    """A mesh structure smaller than the ice thickness is almost surely in the wrong unit."""
    ext = max(float(np.max(c.extents)) for c in geometry.components)
    if ext < case.ice.thickness:
        raise CaseError(f"structure.mesh.file = {case.structure.mesh.file!r}: the mesh is "
                        f"{ext:.3g} m across (after structure.mesh.scale = "
                        f"{case.structure.mesh.scale:g}), smaller than the ice thickness "
                        f"{case.ice.thickness:g} m; lengths are in metres: a mesh drawn in "
                        "millimetres needs scale = 0.001, one scaled down by mistake a larger "
                        "scale")


def check_drive_band(case: CaseConfig, width: float) -> None:
    """The free part of the sheet (outside the ``ice.boundary_layers`` driven along its back
    and side edges) must be what the structure meets: wider than the structure, and long
    enough that the structure does not reach the back band within the run. Otherwise the
    drive pushes its prescribed motion straight into the structure (100 layers on a small
    sheet gave 114 MN against 1.6 MN, "completed")."""
    ice = case.ice
    layers, dx = ice.boundary_layers, ice.spacing
    if layers == 0:
        return
    travel = abs(case.relative_drift[0]) * max(case.time.end - 0.5 * case.time.ramp, 0.0)
    nx = max(1, round(ice.length / dx))
    free_x = (nx - layers) * dx
    if free_x <= 0.0 or travel - ice.gap >= free_x:
        raise CaseError(f"ice.boundary_layers = {layers}: {max(free_x, 0.0):.3g} m of the "
                        f"sheet's {ice.length:g} m length lie ahead of the driven back band, "
                        f"and the ice travels {travel:.3g} m into the structure in "
                        f"{case.time.end:g} s: the structure would reach the drive; a longer "
                        "ice.length, fewer layers or a shorter time.end")
    if case.case.dimension == 3:
        ny = max(1, round(ice.width / dx))
        free_y = (ny - 2 * layers) * dx
        if free_y < width and travel > ice.gap:     # the ice reaches the structure
            raise CaseError(f"ice.boundary_layers = {layers}: the sheet's free width between "
                            f"its driven side bands is {max(free_y, 0.0):.3g} m, not wider than "
                            f"the structure ({width:.3g} m): the bands would drive into it; a "
                            "wider ice.width or fewer layers")


def clear_of_structure(structure, position, distance):
    """Mask of the particles farther than ``distance`` from the structure's surface."""
    from ..contact.loops import signed_distances
    d = signed_distances(structure, position)
    return d >= distance
