"""Builder: validated CaseConfig (+ optional particle set) -> Model, initial State, Control."""
from __future__ import annotations

import numpy as np

from ..config.schema import CaseConfig
from ..constitutive.failure import failed_mode_code
from ..contact.penalty import penalty_stiffness
from ..geometry.ice_sheet import sample_sheet
from ..sph.kernels import kernel_code, kernel_w, support_factor
from .materials import IceMaterial
from .model import Control, Model, State


def ice_sheet_particles(case: CaseConfig):
    """Lattice of the case's ice field in front of the column (PHYSICS.md section 1)."""
    ice = case.ice
    radius = 0.5 * case.structure.diameter
    if case.case.dimension == 2:
        z_bottom = -0.5 * ice.thickness
    elif case.environment.water:
        z_bottom = -ice.material.density / case.environment.water_density * ice.thickness
    else:
        z_bottom = -0.5 * ice.thickness
    lat = sample_sheet(ice.length, ice.width, ice.thickness, ice.spacing,
                       x_front=-radius - ice.gap,
                       z_bottom=z_bottom, boundary_layers=ice.boundary_layers,
                       dim=case.case.dimension)
    return lat.position, lat.boundary


def build(case: CaseConfig, position: np.ndarray | None = None,
          boundary: np.ndarray | None = None, velocity: np.ndarray | None = None):
    """Return (model, state, control). Without ``position`` the case's ice sheet is sampled;
    ``velocity`` (N,3) overrides the initial drift velocity (verification cases)."""
    if position is None:
        position, boundary = ice_sheet_particles(case)
    position = np.ascontiguousarray(position, dtype=np.float64)
    n = position.shape[0]
    if boundary is None:
        boundary = np.zeros(n, dtype=np.uint8)
    dim = case.case.dimension
    dx = case.ice.spacing
    mat = IceMaterial.from_config(case.ice.material, case.ice.failure)
    kind = kernel_code(case.method.kernel)
    h = case.smoothing_length
    support = support_factor(kind) * h
    cell_volume = dx ** dim
    g = case.environment.gravity
    gravity = np.array([0.0, -g, 0.0]) if dim == 2 else np.array([0.0, 0.0, -g])
    lo = position.min(axis=0)
    hi = position.max(axis=0)
    margin = max(float((hi - lo).max()), 10.0)
    model = Model(
        dim=dim, kernel=kind, h=h, support=support, dt_length=0.5 * support, spacing=dx,
        position0=position, mass=np.full(n, mat.density * cell_volume),
        density0=mat.density, boundary=np.ascontiguousarray(boundary, dtype=np.uint8),
        material=mat, material_table=mat.pack(),
        failed_mode=failed_mode_code(case.method.failed_particles),
        failed_contact=case.method.failed_contact,
        gravity=gravity, water=case.environment.water,
        water_density=case.environment.water_density,
        column_radius=0.5 * case.structure.diameter,
        base_point=np.array([0.0, 0.0, case.structure.base_z]),
        contact_stiffness=penalty_stiffness(case.contact.penalty_scale,
                                            case.ice.material.youngs_modulus, dx)
        * (1.0 if dim == 3 else 1.0 / dx),
        contact_damping=case.contact.damping,
        contact_distance=case.contact.thickness * dx,
        friction=case.structure.friction,
        viscosity_alpha=case.method.viscosity_alpha,
        viscosity_beta=case.method.viscosity_beta,
        artificial_stress=case.method.artificial_stress,
        artificial_stress_exponent=case.method.artificial_stress_exponent,
        w_spacing=kernel_w(dx, h, kind, dim),
        bounds=np.stack([lo - margin, hi + margin]),
    )
    drift = np.array(case.ice.drift_velocity, dtype=np.float64)
    if dim == 2:
        drift = np.array([drift[0], drift[2], 0.0])
    v0 = drift if velocity is None else velocity
    state = State.initial(model, v0)
    return model, state, Control(drift_velocity=drift)
