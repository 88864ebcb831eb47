"""iceload: ice loads on marine structures by SPH.

Public API::

    case = iceload.load_case("paper-smooth").with_overrides({"ice.spacing": 0.25})
    result = iceload.run(case, out_dir="results/x")
    result.loads["Fx"], result.summary["peak_horizontal_force"]
"""
from . import jit

jit.configure()     # before any kernel is compiled (iceload/jit.py says why)

from ._version import __version__  # noqa: E402
from .config import CaseConfig, load_case  # noqa: E402
from .errors import CaseError, IceloadError, RunInterrupted, SimulationBlowup  # noqa: E402

version = __version__


def run(case, out_dir="results/run", progress=False, threads=None, overwrite=False,
        force=False):
    """Run a case (CaseConfig, built-in name or path) and return a RunResult. A folder that
    already holds a run is refused (CaseError) unless ``overwrite``; a case whose work exceeds
    the limit in particle-steps (or whose outputs do not fit on the disk) unless ``force``."""
    from .simulation.runner import run_case
    if not isinstance(case, CaseConfig):
        case = load_case(case)
    return run_case(case, out_dir, progress=progress, threads=threads, overwrite=overwrite,
                    force=force)


__all__ = ["CaseConfig", "CaseError", "IceloadError", "RunInterrupted", "SimulationBlowup",
           "__version__",
           "load_case", "run", "version"]
