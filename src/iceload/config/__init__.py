from .loader import (builtin_cases, case_to_toml, load_case, parse_override, validate_case,
                     with_overrides)
from .schema import CaseConfig, FailedParticles, KernelName, MethodName

CaseConfig.with_overrides = with_overrides  # type: ignore[attr-defined]

__all__ = ["CaseConfig", "FailedParticles", "KernelName", "MethodName", "builtin_cases",
           "case_to_toml", "load_case", "parse_override", "validate_case", "with_overrides"]
