"""Exceptions that the CLI turns into one-line messages (no traceback)."""


class IceloadError(Exception):
    """Base class of the errors a user can cause or must be told about."""


class CaseError(IceloadError):
    """A case file or override is invalid: names the key, the value and what is allowed."""


class SimulationBlowup(IceloadError):
    """The simulation went unstable (NaN, escaping particles, runaway energy)."""
