"""Exceptions that the CLI turns into one-line messages (no traceback)."""


class IceloadError(Exception):
    """Base class of the errors a user can cause or must be told about."""


class CaseError(IceloadError):
    """A case file or override is invalid: names the key, the value and what is allowed."""


class SimulationBlowup(IceloadError):
    """The simulation went unstable (NaN, escaping particles, runaway energy)."""


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by SIGINT or SIGTERM after writing its outputs and a checkpoint.

    A KeyboardInterrupt, so that a loop of runs (a script, a sweep) stops too instead of
    going on to the next case; ``result`` is the stopped run's RunResult and ``exit_code``
    the shell's convention (130 for SIGINT, 143 for SIGTERM)."""

    def __init__(self, message: str, result):
        super().__init__(message)
        self.message = message
        self.result = result

    @property
    def exit_code(self) -> int:
        return 143 if self.result.summary.get("status") == "terminated" else 130


class OutputWriteFailed(IceloadError):
    """Writing a row, a frame or a checkpoint failed (disk full, quota, file-size limit): the
    run stopped with status ``write_failed``, its previous checkpoint kept (exit 4)."""


class SymmetryLost(SimulationBlowup):
    """A half model (case.symmetry) can no longer stand for the whole: ice without a mirror
    image came near the symmetry plane. The run stops with its outputs, as after a blow-up."""
