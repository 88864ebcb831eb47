"""The optimisation history: the same lattice step timed at several commits, side by side.

Each commit is checked out in a git worktree (under --workdir, kept for reuse) and timed in a
child process with that worktree's ``src`` first on the path (its own kernels, compiled into
its own Numba cache); the commits take turns for --rounds rounds and each keeps its best.
The step is that of bench_formulations.py's lattice case: the 60 x 60 x 5 lattice at
dx = 0.1 m, h = 1.2 dx, the demo's physics (plasticity and failure on), a random velocity of
0.05 m/s, 20 steps a round per formulation, through the API every commit has (load_case,
build, make_formulation, SPHSolver).

    python benchmarks/bench_history.py 91bd930 HEAD [--rounds 2] [--workdir DIR]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import common

CHILD = r"""
import json, sys, time
import numba, numpy as np
numba.set_num_threads(int(sys.argv[1]))
import iceload
from iceload.model.builder import build
from iceload.sph.formulations import make_formulation
from iceload.sph.solver import SPHSolver
out = {}
size, steps = float(sys.argv[3]), int(sys.argv[4])
for name in sys.argv[2].split(","):
    case = iceload.load_case("demo", {"ice.spacing": 0.1, "ice.length": size, "ice.width": size,
                                      "ice.thickness": 0.5, "environment.gravity": 9.81})
    model, state, control, structure = build(case)
    form = make_formulation(name, model)
    solver = SPHSolver(model, form, case.method.neighbor_skin, structure)
    state.velocity += np.random.default_rng(0).normal(0.0, 0.05, state.velocity.shape)
    dt = form.stable_dt(state, 0.3, 2.0)
    solver.initialize(state, control, dt)
    for _ in range(3):
        solver.step(state, control, dt)
    best = 1e9
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(steps):
            solver.step(state, control, dt)
        best = min(best, (time.perf_counter() - t0) / steps)
    out[name] = best
print(json.dumps(out))
"""

FORMS = "symmetric,total_lagrangian,mls"


def worktree(repo: Path, commit: str, workdir: Path) -> Path:
    if commit == ".":                  # the working tree itself, as it is
        return repo
    sha = subprocess.run(["git", "-C", str(repo), "rev-parse", "--short", commit],
                         capture_output=True, text=True, check=True).stdout.strip()
    path = workdir / sha
    if not path.exists():
        subprocess.run(["git", "-C", str(repo), "worktree", "add", "-f", "--detach", str(path),
                        sha], check=True, capture_output=True)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("commits", nargs="+", help="commits to time ('.': the working tree)")
    common.thread_arg(ap)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "iceload-worktrees"))
    ap.add_argument("--smoke", action="store_true",
                    help="a 1 x 1 m sheet and 1 step: does the script still run (CI)")
    args = ap.parse_args()
    size, steps = ("1.0", "1") if args.smoke else ("6.0", "20")
    repo = Path(__file__).resolve().parent.parent
    workdir = Path(args.workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    trees = {c: worktree(repo, c, workdir) for c in args.commits}
    common.header(args.threads, f", {args.rounds} rounds")
    best = {c: {} for c in args.commits}
    for _ in range(args.rounds):
        for c, path in trees.items():
            env = dict(os.environ, PYTHONPATH=str(path / "src"))
            p = subprocess.run([sys.executable, "-c", CHILD, str(args.threads), FORMS, size, steps],
                               cwd=path, env=env, capture_output=True, text=True)
            if p.returncode != 0:
                raise SystemExit(f"{c}: the child failed\n{p.stderr[-2000:]}")
            for name, t in json.loads(p.stdout.strip().splitlines()[-1]).items():
                best[c][name] = min(best[c].get(name, 1e9), t)
            print(f"  done: {c} {path.name}", flush=True)
    n_particles = 18000 if not args.smoke else 500     # 60 x 60 x 5 (10 x 10 x 5)
    rows = []
    for c in args.commits:
        b = best[c]
        rows.append((c, trees[c].name, *(f"{1e3 * b[f]:.2f}" for f in FORMS.split(",")),
                     f"{n_particles / b['symmetric'] / 1e6:.3f}"))
    common.print_table(("commit", "sha", "symmetric ms", "TL ms", "MLS ms", "sym M p-steps/s"),
                       rows)


if __name__ == "__main__":
    main()
