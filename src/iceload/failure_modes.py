"""What failed ice becomes: the registry of failure modes, one entry per mode.

Every mode shares the onset (constitutive/failure.has_failed: the largest principal stress
reaches ``ice.failure.max_principal_stress`` or the von Mises stress sqrt(3) x
``ice.failure.max_shear_stress``) and differs in what the failed point does afterwards. An
entry owns everything the rest of the code asks of its mode:

- ``code``: the integer the compiled stress update branches on (constitutive/failure.py,
  constitutive/ice.py);
- ``stress_rule``: what the failed point's stress does, in words (the docs' table);
- ``leaves_sums``: which failed particles leave the SPH sums ("never"; "failed": every
  failed particle; "rubble": the failed particles that have loosened, constitutive/crushed.
  rubble); the formulations' skip masks read it (constitutive/failure.leaving_sums);
- ``fem``: what a failed FEM element does, by the name of a mode (FEM's one-point hexahedra
  go on as crushed ice or are only flagged, then eroded when distorted);
- ``ierod``: the LS-DYNA ``*CONTROL_SPH`` IEROD the deck export writes (io/lsdyna.py), and
  ``lsdyna_note``, what the export says where LS-DYNA has no equivalent.

``method.failed_particles`` takes the names (config/schema.FailedParticles is made from this
table), so a new mode is one entry here and its branch in the stress update.

Pure data: the bottom layer, read by the schema, the laws, the formulations, FEM and the
export alike.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class FailureMode:
    name: str
    code: int
    stress_rule: str
    leaves_sums: str          # "never" | "failed" | "rubble"
    fem: str                  # the mode a failed FEM element follows
    ierod: int
    lsdyna_note: str = ""


FAILURE_MODES = (
    FailureMode("keep", 0, "flagged only: the stress goes on as before", "never", "keep", 0),
    FailureMode("zero_stress", 1, "no stress; the particle stays in the sums", "never", "keep",
                1),
    FailureMode("remove", 2, "no stress, and the particle leaves every SPH sum", "failed",
                "keep", 2),
    FailureMode("pressure_only", 3, "a compressive pressure p = max(0, p - K tr(D) dt) only: "
                "no deviatoric or tensile stress", "never", "keep", 3,
                "IEROD = 3 keeps the volumetric response only with an EOS, which "
                "MAT_PLASTIC_KINEMATIC has not"),
    FailureMode("crushed", 4, "crushed ice: a granular solid without tension whose strength "
                "rises with the pressure (constitutive/crushed.py, [ice.crushed])", "rubble",
                "crushed", 1, "no equivalent; written as IEROD = 1, the study's zero_stress"),
)

BY_NAME = {m.name: m for m in FAILURE_MODES}
BY_CODE = {m.code: m for m in FAILURE_MODES}
LEAVES_SUMS = ("never", "failed", "rubble")


def failure_mode(name) -> FailureMode:
    """The entry of a mode given by its name or its schema enum member."""
    return BY_NAME[getattr(name, "value", name)]
