"""Ice material: hypoelastic (Jaumann), J2 plasticity, failure criteria and modes."""
from .elastic import jaumann_update, lame_constants, p_wave_speed
from .failure import (KEEP, PRESSURE_ONLY, REMOVE, ZERO_STRESS, apply_failed_mode,
                      failed_mode_code, has_failed, max_principal)
from .plasticity import plastic_modulus, radial_return, von_mises

__all__ = ["jaumann_update", "lame_constants", "p_wave_speed", "KEEP", "PRESSURE_ONLY", "REMOVE", "ZERO_STRESS", "apply_failed_mode", "failed_mode_code", "has_failed", "max_principal", "plastic_modulus", "radial_return", "von_mises"]
