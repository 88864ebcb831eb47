"""iceload's kernels are compiled with LLVM's loop vectoriser off (iceload/jit.py), whether
numba is imported before iceload or after, and a value the user set is kept. Each case runs
in a fresh interpreter (the setting is read from the environment)."""
import json
import os
import subprocess
import sys

import pytest

# a gather loop of the pair kernels' shape: neighbour data read through an index, no branch,
# no store in the loop; with the vectoriser on, LLVM builds it of AVX2 gathers
PROBE = r"""
import json, os, sys
first = sys.argv[1]
if first == "numba":
    import numba
    import iceload  # noqa: F401
else:
    import iceload  # noqa: F401
    import numba
import numpy as np
from numba.core import config

@numba.njit(fastmath=True)
def gather_sum(x, idx):
    s = 0.0
    for p in range(idx.shape[0]):
        j = idx[p]
        s += x[j, 0] * x[j, 1] + x[j, 2]
    return s

x = np.ones((64, 3))
idx = np.arange(64, dtype=np.int32)
assert gather_sum(x, idx) == 128.0
asm = gather_sum.inspect_asm(gather_sum.signatures[0])
print(json.dumps({"env": os.environ.get("NUMBA_LOOP_VECTORIZE"),
                  "config": int(config.LOOP_VECTORIZE),
                  "gathers": asm.count("vgather")}))
"""


def probe(first: str, env_value: str | None) -> dict:
    env = dict(os.environ)
    env.pop("NUMBA_LOOP_VECTORIZE", None)
    if env_value is not None:
        env["NUMBA_LOOP_VECTORIZE"] = env_value
    r = subprocess.run([sys.executable, "-c", PROBE, first], env=env, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("first", ["iceload", "numba"])
def test_loop_vectoriser_is_off_for_the_kernels(first):
    out = probe(first, None)
    assert out["env"] == "0"
    assert out["config"] == 0          # what the compiler used (it re-reads the environment)
    assert out["gathers"] == 0


def test_a_value_the_user_set_is_kept():
    out = probe("iceload", "1")
    assert out["env"] == "1" and out["config"] == 1
    # the vectoriser really is what makes the gathers (where the CPU has them: AVX2)
    flags = open("/proc/cpuinfo").read() if os.path.exists("/proc/cpuinfo") else ""
    if " avx2" in flags:
        assert out["gathers"] > 0
