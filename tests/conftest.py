import importlib.util
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from iceload.verification.impact import bar_on_wall


def bar_impact(dim=3, spacing=0.025, overrides=None):
    """Elastic ice bar (1 m, 0.1 m wide, 1 m/s) on a flat rigid wall; see
    iceload.verification.impact.bar_on_wall. Returns (model, state, times, Fx, energy balance
    errors, c_expected)."""
    method = (overrides or {}).get("method.name", "symmetric")
    r = bar_on_wall(method, dim, spacing=spacing)
    return r["model"], r["state"], r["time"], r["fx"], r["balance"], r["c"]


@pytest.fixture(scope="session")
def bar3d():
    return bar_impact(dim=3)


@pytest.fixture
def poison_velocity(monkeypatch):
    """poison_velocity(step, particle): after that SPH step, that particle's x velocity is
    NaN (a blow-up the run must catch)."""
    from iceload.sph.solver import SPHSolver
    original = SPHSolver.step

    def arm(at_step, particle):
        def step(self, state, control, dt):
            original(self, state, control, dt)
            if state.step == at_step:
                state.velocity[particle, 0] = np.nan
        monkeypatch.setattr(SPHSolver, "step", step)
    return arm


def pytest_configure(config):
    """On a run of the whole suite (no paths given), compile the kernels once before the
    workers start: tests/compile_once.py's groups, each in a process of its own, side by side
    (with a warm cache each group only loads). An xdist worker, or a run of chosen files,
    skips this."""
    if hasattr(config, "workerinput") or config.option.file_or_dir:
        return
    script = Path(__file__).with_name("compile_once.py")
    spec = importlib.util.spec_from_file_location("compile_once", script)
    compile_once = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(compile_once)
    t0 = time.perf_counter()
    procs = {g: subprocess.Popen([sys.executable, str(script), g], stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True)
             for g in compile_once.GROUPS}
    outputs = {g: p.communicate()[0] for g, p in procs.items()}
    line = (f"kernels compiled once, {len(procs)} groups side by side: "
            f"{time.perf_counter() - t0:.0f} s")
    for g, p in procs.items():   # the tests that need these kernels show the failure itself
        if p.returncode != 0:
            line += (f"\ncompile group {g} failed (its tests compile for themselves):\n"
                     + outputs[g][-2000:])
    print(line, file=sys.stderr, flush=True)
