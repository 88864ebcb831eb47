"""The crushed-ice law's derived parameters (docs/crushing.md), apart from its compiled update
(crushed.py) so that the material table (materials.py) can build them without a circle:
crushed.py reads the table's columns, the table reads these."""
from __future__ import annotations

import math


def drucker_prager_slope(friction_angle_deg: float) -> float:
    """M = sqrt(3) sin(phi): the Drucker-Prager slope that matches Mohr-Coulomb in plane
    strain with isochoric plastic flow (q = sqrt(3) (c cos phi + p sin phi))."""
    return math.sqrt(3.0) * math.sin(math.radians(friction_angle_deg))


def softening_strain(fracture_energy: float, failure_vm: float, residual: float,
                     length: float) -> float:
    """kappa_s = 2 G_f / ((q_f - q_r) l_c): the crack band's softening strain (0 = at once)."""
    drop = failure_vm - residual
    if fracture_energy <= 0.0 or drop <= 0.0 or length <= 0.0 or not math.isfinite(drop):
        return 0.0
    return 2.0 * fracture_energy / (drop * length)
