"""Material parameter records and their packing into float64 tables for compiled loops.

The column indices are generated from the dataclass field order (one source of truth);
``unpack`` inverts ``pack`` and a unit test checks the round trip.
"""
from __future__ import annotations

import math
from dataclasses import astuple, dataclass, fields, replace

import numpy as np
from numba import njit

from .crushed_parameters import drucker_prager_slope, softening_strain
from .elastic import lame_constants, p_wave_speed
from .plasticity import plastic_modulus


@dataclass(frozen=True)
class IceMaterial:
    density: float               # kg/m^3
    shear_modulus: float         # Pa
    bulk_modulus: float          # Pa
    yield_stress: float          # Pa
    plastic_modulus: float       # Pa, E E_t / (E - E_t)
    max_principal_stress: float  # Pa, failure in tension
    max_von_mises: float         # Pa, failure in shear (sqrt(3) * max shear)
    sound_speed: float           # m/s, P-wave speed
    crushed_strength: float = 0.0   # Pa, q_r: von Mises strength of crushed ice at p = 0
    crushed_slope: float = 0.0      # M = sqrt(3) sin(phi) of the crushed envelope
    softening_strain: float = 0.0   # kappa_s of the crack band (0 = immediate)
    crushed_cap: float = math.inf   # Pa, the crushed envelope's cap under confinement

    @classmethod
    def from_config(cls, mat, fail, crushed=None, spacing: float = 0.0) -> "IceMaterial":
        """From the case's ice.material, ice.failure and (optional) ice.crushed sections;
        ``spacing`` is the crack band's width l_c (the particle spacing or element size)."""
        G, K = lame_constants(mat.youngs_modulus, mat.poisson_ratio)
        vm = math.sqrt(3.0) * fail.max_shear_stress
        extra = {}
        if crushed is not None:
            extra = {"crushed_strength": crushed.residual_strength,
                     "crushed_slope": drucker_prager_slope(crushed.friction_angle),
                     "softening_strain": softening_strain(
                         crushed.fracture_energy, vm, crushed.residual_strength, spacing),
                     "crushed_cap": crushed.max_strength}
        return cls(density=mat.density, shear_modulus=G, bulk_modulus=K,
                   yield_stress=mat.yield_stress,
                   plastic_modulus=plastic_modulus(mat.youngs_modulus, mat.tangent_modulus),
                   max_principal_stress=fail.max_principal_stress,
                   max_von_mises=vm,
                   sound_speed=p_wave_speed(mat.youngs_modulus, mat.poisson_ratio, mat.density),
                   **extra)

    def mass_scaled(self, scale: float) -> "IceMaterial":
        """The material of a mass-scaled model: density ``scale`` times, the P-wave speed
        1/sqrt(scale) times (c = sqrt(M / rho)); the stiffnesses and strengths unchanged."""
        if scale == 1.0:
            return self
        return replace(self, density=self.density * scale,
                       sound_speed=self.sound_speed / math.sqrt(scale))

    def pack(self) -> np.ndarray:
        return np.array(astuple(self), dtype=np.float64)

    @classmethod
    def unpack(cls, table: np.ndarray) -> "IceMaterial":
        return cls(*(float(v) for v in table))


def pack_table(materials) -> np.ndarray:
    """The materials' rows, (n_materials, n_columns), C-contiguous; row k is material id k."""
    return np.ascontiguousarray(np.stack([m.pack() for m in materials]))


_COLUMNS = {f.name: k for k, f in enumerate(fields(IceMaterial))}
MAT_DENSITY = _COLUMNS["density"]
MAT_G = _COLUMNS["shear_modulus"]
MAT_K = _COLUMNS["bulk_modulus"]
MAT_YIELD = _COLUMNS["yield_stress"]
MAT_EP = _COLUMNS["plastic_modulus"]
MAT_FAIL_P1 = _COLUMNS["max_principal_stress"]
MAT_FAIL_VM = _COLUMNS["max_von_mises"]
MAT_C = _COLUMNS["sound_speed"]
MAT_CRUSH_QR = _COLUMNS["crushed_strength"]
MAT_CRUSH_M = _COLUMNS["crushed_slope"]
MAT_CRUSH_SOFT = _COLUMNS["softening_strain"]
MAT_CRUSH_CAP = _COLUMNS["crushed_cap"]


@njit(cache=True)
def max_sound_speed(table: np.ndarray) -> float:
    """The largest P-wave speed of a table's materials (the viscosity's and the CFL's c)."""
    c = 0.0
    for k in range(table.shape[0]):
        c = max(c, table[k, MAT_C])
    return c
