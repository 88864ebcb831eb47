"""Compile the kernels the suite uses once, before its worker processes start.

Most of a fresh suite's time is Numba compiling kernels. Left to the workers, both start on
test files that need the same kernels (every SPH test needs the symmetric passes) and both
compile them; the one that finishes first writes the cache, the other's work is lost. Here
the kernels are split into groups, each group compiled by a few steps of tiny runs in a
process of its own, the groups side by side (tests/conftest.py starts them, one per worker,
before the workers start). With a warm cache each group only loads what it needs.

``python tests/compile_once.py GROUP`` compiles one group; ``--list`` names them.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

# the demo's smooth column at the suite's coarse spacing, 16 x 16 x 2 particles, no ramp: by
# step 700 the ice is crushing, so every pass of the formulation (the crushed ones too), the
# neighbour list's rebuild, the contact and the writers have run
_TINY = {"ice.spacing": 0.25, "time.ramp": 0.0, "time.max_steps": 700,
         "time.output_interval": 5e-4, "time.snapshot_interval": 0.01}
_FEW = {"time.max_steps": 4}

# (case, overrides) per group; the groups take about the same compile time (about 100 s
# each on the development machine, cold)
GROUPS = {
    "symmetric-fem": [
        ("demo", {}),
        ("demo", {**_FEW, "case.symmetry": "xz"}),
        ("paper-smooth", {**_FEW, "ice.length": 4.0, "ice.width": 4.0,
                          "case.symmetry": "xz"}),
        ("demo-ring", _FEW),
        ("demo", {**_FEW, "case.dimension": 2, "method.artificial_stress": 0.3}),
        ("demo", {"method.name": "fem"}),
    ],
    "mls-total-lagrangian": [
        ("demo", {"method.name": "mls"}),
        ("demo", {"method.name": "total_lagrangian"}),
    ],
}


def compile_group(name: str, verbose: bool = False) -> None:
    import iceload
    from iceload.simulation.runner import run_case
    with tempfile.TemporaryDirectory(prefix="iceload-compile-") as tmp:
        for k, (case, overrides) in enumerate(GROUPS[name]):
            t0 = time.perf_counter()
            run_case(iceload.load_case(case, {**_TINY, **overrides}), Path(tmp) / str(k),
                     threads=1)
            if verbose:
                print(f"{name}: {case} {overrides} {time.perf_counter() - t0:.1f} s",
                      flush=True)


if __name__ == "__main__":
    if sys.argv[1:] == ["--list"]:
        print(" ".join(GROUPS))
    else:
        for group in sys.argv[1:]:
            compile_group(group, verbose=True)
