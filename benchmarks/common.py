"""Shared helpers of the benchmark scripts (benchmarks/bench_*.py); not a benchmark itself.

- cases: ``lattice_case`` (the NX x NY x NZ reference lattice at dx, from the demo case),
  ``named_case`` (a built-in case such as paper-smooth), ``case_for`` (a --cases token);
- solvers: ``make_bench`` builds any formulation's solver for a case (symmetric,
  total_lagrangian, mls through the SPH factory, fem through the FEM factory) and returns a
  ``Bench`` ready to step;
- timing: ``time_steps`` (perf_counter around N solver steps), ``time_call``, ``warm_up``;
- figures: ``pairs_in_support``, ``array_bytes`` / ``memory_per_point``, ``current_rss``,
  ``peak_rss``; ``print_table``; ``run_child`` (a subprocess that prints one JSON line).

Run the scripts from the repository root, e.g. ``python benchmarks/bench_step.py``; they
import this module as ``common`` (their own folder is on sys.path).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from dataclasses import dataclass

import numba
import numpy as np

import iceload
from iceload.config.methods import METHOD_NAMES

FORMULATIONS = METHOD_NAMES          # every registered method (iceload.config.methods)
DEFAULT_LATTICE = (60, 60, 5)
DEFAULT_DX = 0.1


# ----------------------------------------------------------------------------- arguments
def thread_arg(ap: argparse.ArgumentParser, default=None, many: bool = False):
    """--threads: one count (numba.set_num_threads), or with ``many`` a comma list."""
    if many:
        ap.add_argument("--threads", default=default,
                        help="comma list of thread counts (default: 1, 2, ..., all cores)")
    else:
        ap.add_argument("--threads", type=int, default=default or numba.config.NUMBA_NUM_THREADS,
                        help="numba threads (default: NUMBA_NUM_THREADS = "
                             f"{numba.config.NUMBA_NUM_THREADS})")


def lattice_arg(ap: argparse.ArgumentParser, default=DEFAULT_LATTICE):
    ap.add_argument("--lattice", default=",".join(str(v) for v in default),
                    help="NX,NY,NZ of the reference lattice (default %(default)s)")
    ap.add_argument("--dx", type=float, default=DEFAULT_DX, help="lattice spacing, m")
    ap.add_argument("--h-factor", type=float, default=1.2, help="h / dx (default 1.2)")


def parse_lattice(text: str) -> tuple[int, int, int]:
    v = [int(s) for s in text.split(",")]
    if len(v) == 1:
        v = [v[0], v[0], 5]
    if len(v) != 3 or min(v) < 1:
        raise SystemExit(f"--lattice {text!r}: expected NX,NY,NZ")
    return tuple(v)


def set_threads(n: int) -> int:
    """numba.set_num_threads(n), clamped to NUMBA_NUM_THREADS (the pool size of the process);
    returns the count in use."""
    top = numba.config.NUMBA_NUM_THREADS
    if n > top:
        print(f"(threads {n} > NUMBA_NUM_THREADS = {top}: using {top})", file=sys.stderr)
    n = max(1, min(int(n), top))
    numba.set_num_threads(n)
    return n


def header(threads: int, extra: str = "") -> None:
    print(f"iceload {iceload.__version__}, numba {numba.__version__}, numpy {np.__version__}, "
          f"threads {threads} of {os.cpu_count()} cores{extra}")


# ----------------------------------------------------------------------------- cases
def lattice_case(nx: int, ny: int, nz: int, dx: float = DEFAULT_DX, method: str = "symmetric",
                 h_factor: float = 1.2, overrides: dict | None = None):
    """The demo case (smooth rigid column, elastic-plastic ice with failure) with its ice sheet
    replaced by an NX x NY x NZ lattice at spacing dx (the step-optimisation reference lattice for
    60 x 60 x 5 at 0.1 m), formulation ``method``."""
    return iceload.load_case("demo", {"ice.spacing": dx, "ice.length": nx * dx,
                                      "ice.width": ny * dx, "ice.thickness": nz * dx,
                                      "environment.gravity": 9.81, "method.name": method,
                                      "method.smoothing_factor": h_factor,
                                      **(overrides or {})})


def named_case(name: str, method: str = "symmetric", overrides: dict | None = None):
    """A built-in case (e.g. paper-smooth) at its own spacing, formulation ``method``."""
    return iceload.load_case(name, {"method.name": method, **(overrides or {})})


def case_for(token: str, method: str, lattice=DEFAULT_LATTICE, dx=DEFAULT_DX, h_factor=1.2):
    """A --cases token: ``lattice`` (the reference lattice) or a built-in case name."""
    if token == "lattice":
        return lattice_case(*lattice, dx=dx, method=method, h_factor=h_factor)
    return named_case(token, method)


def case_label(token: str, lattice=DEFAULT_LATTICE) -> str:
    return "x".join(str(v) for v in lattice) if token == "lattice" else token


# ----------------------------------------------------------------------------- solvers
@dataclass
class Bench:
    """A solver ready to step: what the scripts time."""
    case: object
    model: object
    state: object
    control: object
    structure: object
    solver: object
    dt: float
    method: str

    @property
    def num_points(self) -> int:
        """Particles (SPH) or elements (FEM): the N of the per-point rates."""
        mesh = getattr(self.solver, "mesh", None)
        return mesh.num_elements if mesh is not None else self.model.num_particles

    @property
    def unit(self) -> str:
        return "element" if self.method == "fem" else "particle"

    def step(self, steps: int = 1) -> float:
        return time_steps(self.solver, self.state, self.control, self.dt, steps)


def make_bench(case, perturb: float = 0.05, seed: int = 0, position=None) -> Bench:
    """Build the case's solver with the package's own factories (FEM: fem.solver.make_fem_solver;
    SPH: verification.common.make_solver, i.e. model.builder.build + make_formulation +
    SPHSolver + initialize), then add a random velocity of ``perturb`` m/s (std) so that the
    lattice deforms (the stress update, plasticity and failure checks do real work).
    ``position`` (SPH only): particles of one's own instead of the case's ice sheet.
    dt = the solver's stable step at the perturbed speed."""
    from iceload.motion.integrator import max_speed
    method = case.method.name
    if method == "fem":
        from iceload.fem.solver import make_fem_solver
        model, state, control, structure, solver, dt = make_fem_solver(case)
    else:
        from iceload.verification.common import make_solver
        model, state, control, solver, dt = make_solver(case, position)
        structure = solver.structure
    if perturb > 0.0:
        rng = np.random.default_rng(seed)
        state.velocity += rng.normal(0.0, perturb, state.velocity.shape)
    dt = solver.stable_dt(state, case.time.cfl, float(max_speed(state.velocity)))
    return Bench(case, model, state, control, structure, solver, dt, method)


# ----------------------------------------------------------------------------- timing
def time_steps(solver, state, control, dt: float, steps: int) -> float:
    """Seconds (perf_counter) for ``steps`` calls of solver.step."""
    t0 = time.perf_counter()
    for _ in range(steps):
        solver.step(state, control, dt)
    return time.perf_counter() - t0


def warm_up(bench: Bench, steps: int = 3) -> float:
    """A few steps before timing: every kernel compiled (or loaded from the cache) and the
    buffers that grow on the first rebuild allocated. Returns their seconds."""
    return bench.step(steps)


def time_call(fn, repeat: int = 5, min_time: float = 0.0) -> float:
    """Median seconds of one call of ``fn`` over ``repeat`` calls (at least ``min_time`` s in
    all: more calls are made for fast functions). Call it once before, to compile."""
    times = []
    t_all = time.perf_counter()
    while len(times) < repeat or time.perf_counter() - t_all < min_time:
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        if len(times) > 100000:
            break
    return float(np.median(times))


def steps_for(seconds_per_step: float, budget_s: float, lo: int = 2, hi: int = 200) -> int:
    """Steps that fill about ``budget_s`` seconds, within [lo, hi]."""
    if seconds_per_step <= 0.0:
        return hi
    return int(min(hi, max(lo, round(budget_s / seconds_per_step))))


# ----------------------------------------------------------------------------- figures
def pairs_in_support(position: np.ndarray, offsets: np.ndarray, indices: np.ndarray,
                     support: float, chunk: int = 20000) -> int:
    """Entries of a CSR neighbour list with |x_i - x_j| < support (each i-j counted once per
    direction); chunked so that a 10^6-particle list needs no 10^8-row temporaries."""
    n = len(offsets) - 1
    total = 0
    for a in range(0, n, chunk):
        b = min(n, a + chunk)
        lo, hi = offsets[a], offsets[b]
        i = np.repeat(np.arange(a, b), np.diff(offsets[a:b + 1]))
        d = position[i] - position[indices[lo:hi]]
        total += int((np.einsum("ij,ij->i", d, d) < support * support).sum())
    return total


def _arrays(obj, out: dict, seen: set, depth: int) -> None:
    """ndarrays reachable from ``obj`` (attributes, dict values, list/tuple items), keyed by
    the id of the memory that owns them (views are not counted twice)."""
    if id(obj) in seen or depth < 0:
        return
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        base = obj
        while isinstance(base.base, np.ndarray):
            base = base.base
        out[id(base)] = base.nbytes
        return
    if isinstance(obj, dict):
        items = obj.values()
    elif isinstance(obj, (list, tuple)):
        items = obj
    elif hasattr(obj, "__dict__") and not isinstance(obj, type):
        items = vars(obj).values()
    else:
        return
    for v in items:
        _arrays(v, out, seen, depth - 1)


def array_bytes(*objects, exclude=(), depth: int = 4) -> int:
    """Bytes of the distinct numpy arrays held by ``objects`` (walked ``depth`` levels), less
    those held by ``exclude`` (e.g. the structure: its grid is not per particle)."""
    held, skip = {}, {}
    for o in exclude:
        _arrays(o, skip, set(), depth)
    for o in objects:
        _arrays(o, held, set(), depth)
    return sum(v for k, v in held.items() if k not in skip)


def memory_per_point(bench: Bench) -> tuple[float, float]:
    """(bytes of the run's arrays per particle/element, bytes of the structure's arrays):
    state (with state.own), model, solver (neighbour list, formulation, FEM mesh and
    element scratch), the structure's signed-distance grid and panels apart."""
    total = array_bytes(bench.state, bench.model, bench.solver, exclude=(bench.structure,))
    return total / bench.num_points, float(array_bytes(bench.structure))


def current_rss() -> int:
    """Resident set size of this process now (bytes), from /proc/self/statm."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def peak_rss() -> int:
    """Peak resident set size of this process so far (bytes; Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def monotonic() -> float:
    """CLOCK_MONOTONIC seconds: one clock for every process on the machine."""
    return time.clock_gettime(time.CLOCK_MONOTONIC)


# ----------------------------------------------------------------------------- output
def print_table(headers, rows, formats=None) -> None:
    """Plain right-aligned table; ``formats`` (one per column) are format specs, e.g. '.3f'."""
    formats = formats or [""] * len(headers)
    cells = [[h for h in headers]]
    for r in rows:
        cells.append([v if isinstance(v, str) else format(v, f) for v, f in zip(r, formats)])
    width = [max(len(c[k]) for c in cells) for k in range(len(headers))]
    for k, c in enumerate(cells):
        print("  ".join(s.rjust(w) for s, w in zip(c, width)))
        if k == 0:
            print("  ".join("-" * w for w in width))


def run_child(argv, env=None, timeout=None) -> tuple[dict, float]:
    """Run ``argv`` (a child that prints one JSON object as its last stdout line); returns
    (that object, wall seconds from spawn to exit). Raises with the child's stderr if it fails."""
    t0 = time.perf_counter()
    p = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} exited {p.returncode}:\n{p.stderr[-4000:]}")
    lines = [s for s in p.stdout.splitlines() if s.startswith("{")]
    return (json.loads(lines[-1]) if lines else {}), wall


def child_env(threads: int | None = None, **extra) -> dict:
    """This process's environment for a child, with NUMBA_NUM_THREADS and ``extra`` set."""
    env = dict(os.environ)
    if threads is not None:
        env["NUMBA_NUM_THREADS"] = str(threads)
    env.update({k: str(v) for k, v in extra.items()})
    return env
