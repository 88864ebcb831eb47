"""How Numba compiles iceload's kernels: LLVM's loop vectoriser off, unless the user says.

The pair loops (every SPH pass's sum over a particle's neighbours) read their neighbours'
data through an index, so a vectorised loop is built of AVX2 gathers. Measured on the 2-core
development machine (Xeon, Skylake-AVX512; benchmarks/README.md, "Vectorised against scalar
pair loops"; benchmarks/bench_cache.py):

- the vectorised loops were no faster than the scalar ones at their best, and 1.8-3.7 times
  slower at their worst (the MLS force pass 80 against 21 ms a step at 0.125 m);
- their speed depended on where the machine code landed in memory: the same code, loaded from
  Numba's on-disk cache, ran the symmetric momentum pass and TL's force pass at 2.2 and 2.5
  times the time it took freshly compiled. Every run after the first loads from the cache;
  the benchmarks that had justified vectorisation (bench_history.py) compiled afresh in each
  worktree and never saw it;
- the scalar loops took the same time from the cache as freshly compiled.

So ``NUMBA_LOOP_VECTORIZE`` is set to 0 before any kernel is compiled (Numba reads its
environment again before each compilation, so this holds even if numba was imported first).
A value the user set is left alone. Numba's cache does not record this setting: after
changing it, clear the cache (the ``*.nbi`` / ``*.nbc`` files under ``src/iceload``, or use
a new NUMBA_CACHE_DIR), or the old code is loaded.

Where the compiled kernels are cached: next to the package's sources (Numba's own choice)
when that folder is writable; otherwise (a package installed by root, run by another user)
a per-user folder, ``$XDG_CACHE_HOME/iceload/numba`` (``~/.cache/iceload/numba``), or where
the home is not writable either, ``iceload-numba-<uid>`` in the temporary folder. Before,
such a user got Numba's "cannot cache function" traceback. A ``NUMBA_CACHE_DIR`` the user
(or the test suite) set is left alone.
"""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

VECTORIZE_ENV = "NUMBA_LOOP_VECTORIZE"
CACHE_ENV = "NUMBA_CACHE_DIR"


def _writable(folder: Path) -> bool:
    """Whether files can be made in ``folder`` (or, where it does not exist yet, in the
    nearest folder above it that does)."""
    from .system import nearest_existing
    p = nearest_existing(folder)
    return p.is_dir() and os.access(p, os.W_OK | os.X_OK)


def cache_folder(package: Path | None = None, environ=os.environ) -> str | None:
    """The folder for Numba's cache where it must be set, else None (the user's
    NUMBA_CACHE_DIR, or the package's own writable folder)."""
    if environ.get(CACHE_ENV):
        return None
    package = package or Path(__file__).resolve().parent
    if _writable(package / "__pycache__") and _writable(package):
        return None
    base = Path(environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    user = base / "iceload" / "numba"
    if _writable(user):
        return str(user)
    uid = os.getuid() if hasattr(os, "getuid") else os.getpid()
    return str(Path(tempfile.gettempdir()) / f"iceload-numba-{uid}")


def configure() -> None:
    """Scalar pair loops: NUMBA_LOOP_VECTORIZE = 0 unless it is already set; Numba's cache
    in a writable folder (cache_folder)."""
    os.environ.setdefault(VECTORIZE_ENV, "0")
    try:
        folder = cache_folder()
    except (OSError, RuntimeError):          # no home folder at all: Numba's own choice
        folder = None
    if folder is not None:
        os.environ[CACHE_ENV] = folder
        if "numba" in sys.modules:            # imported first: let it read the setting now
            from numba.core import config
            config.reload_config()
