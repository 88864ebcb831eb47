"""The case schema's ground: the base of every section (unknown keys refused, frozen, every
number finite) and the ranges of the physical inputs (docs/contract.md, "Ranges"), shared by
config/schema.py and config/ice_sections.py."""
from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, use_enum_values=False,
                              validate_default=True, allow_inf_nan=False)


# The ranges of the physical inputs (docs/contract.md, "Ranges"): finite, and wide enough for
# every material and structure the tool is meant for (ice, water, steel, the soft beams of
# the verification cases), so that no value can reach compiled code as a length, time or
# speed that its arithmetic cannot hold (gravity 1e100 segfaulted the neighbour search; a
# drift of 1e300 m/s divided by zero in the step estimate). The work a case asks for is
# bounded separately, in particle-steps (simulation/estimate.py, --force).
MAX_TIME = 1.0e5          # s of simulated time (a day is 8.6e4 s)
CFL_MIN = 1.0e-3          # below it the run is all steps and no time
MIN_DENSITY, MAX_DENSITY = 10.0, 3.0e4          # kg/m^3: foam to tungsten
MIN_MODULUS, MAX_MODULUS = 1.0e3, 2.0e12        # Pa: soft rubber to diamond
MAX_STRESS = 1.0e30       # Pa: failure and yield stresses; 1e12 and above mean "off"
MAX_LENGTH = 1.0e4        # m: ice sheet length, width, gap
MAX_THICKNESS = 100.0     # m: ice thickness and spacing (an iceberg's draft)
MIN_SPACING = 1.0e-4      # m
MAX_SPEED = 100.0         # m/s: each component of the drift (0 allowed: a still sheet)
MAX_GRAVITY = 100.0       # m/s^2 (10 g)
MAX_DIAMETER = 1.0e3      # m: the structure's and add-ons' sizes
MAX_HEIGHT = 1.0e4        # m: heights, offsets
MAX_FRICTION = 5.0        # Coulomb coefficient (ice on steel: 0.01-0.3)
MAX_MASS_SCALE = 100.0    # SPH mass scaling: 10x the step; the ice's rho v^2 still far below its strength
MASS_SCALE_TESTED = 4.0   # the largest at which the smooth column's loads held (docs/time-step.md)
Speed = Annotated[float, Field(ge=-MAX_SPEED, le=MAX_SPEED)]
Height = Annotated[float, Field(ge=-MAX_HEIGHT, le=MAX_HEIGHT)]
