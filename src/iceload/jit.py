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
"""
from __future__ import annotations

import os

VECTORIZE_ENV = "NUMBA_LOOP_VECTORIZE"


def configure() -> None:
    """Scalar pair loops: NUMBA_LOOP_VECTORIZE = 0 unless it is already set."""
    os.environ.setdefault(VECTORIZE_ENV, "0")
