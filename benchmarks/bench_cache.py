"""The same kernels, freshly compiled and loaded from Numba's cache, vectorised or not: each pass's cost.

For each setting of LLVM's loop vectoriser (--vectorize, default both: NUMBA_LOOP_VECTORIZE
= 0, iceload's default (src/iceload/jit.py), and 1), each method runs twice, each time in a
new process on 1 thread (the study's workers' mode):
1. "fresh": NUMBA_CACHE_DIR set to a new, empty folder, so every kernel is compiled in the
   process (and written to that folder);
2. "cached": the same folder again, so every kernel is loaded from the cache, as in every
   run after the first.
The child builds the case (default paper-smooth at its own 0.125 m, the half model), advances
--advance steps, then profiles --steps steps (cProfile) and prints the milliseconds per step
of the step and of each pass (the Numba kernels are single calls, so their own time is the
pass). The two processes run the same machine code on the same data; a ratio far from 1 is
the placement of that code in memory, not the arithmetic (benchmarks/README.md, "Vectorised
against scalar pair loops"). The first process also pays the compilation (minutes), outside
the timed steps.

    python benchmarks/bench_cache.py [--methods symmetric,total_lagrangian,mls]
        [--vectorize 0,1] [--case paper-smooth] [--spacing S] [--advance 30] [--steps 40]
    --smoke: both processes on the machine's own cache, a tiny model (checks the script runs;
    with --vectorize 0 only, as the cache does not record the setting)
"""
from __future__ import annotations

import argparse
import cProfile
import io
import itertools
import json
import os
import pstats
import sys
import tempfile

import common


def child(args):
    import numba
    import iceload
    from iceload.simulation.runner import build_solver
    numba.set_num_threads(1)
    over = {"case.symmetry": "xz", "method.name": args.method}
    if args.spacing:
        over["ice.spacing"] = args.spacing
    case = iceload.load_case(args.case, over)
    model, state, control, structure, solver = build_solver(case)
    dt = solver.stable_dt(state, case.time.cfl, 1.5)
    solver.initialize(state, control, dt)
    common.time_steps(solver, state, control, dt, args.advance)
    prof = cProfile.Profile()
    prof.enable()
    wall = common.time_steps(solver, state, control, dt, args.steps)
    prof.disable()
    stats = pstats.Stats(prof, stream=io.StringIO()).stats
    passes = {}
    for (path, _line, name), (_cc, _nc, tottime, _ct, _callers) in stats.items():
        if name.endswith("_pass") and "iceload" in path:
            passes[f"{os.path.basename(path)}:{name}"] = 1e3 * tottime / args.steps
    print(json.dumps({"step_ms": 1e3 * wall / args.steps, "passes": passes}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--methods", default="symmetric,total_lagrangian,mls",
                    help="comma list of SPH methods (default %(default)s)")
    ap.add_argument("--vectorize", default="0,1",
                    help="comma list of NUMBA_LOOP_VECTORIZE values (default %(default)s)")
    ap.add_argument("--case", default="paper-smooth")
    ap.add_argument("--spacing", type=float, default=None, help="ice.spacing (default: the case's)")
    ap.add_argument("--advance", type=int, default=30, help="steps before the timed ones")
    ap.add_argument("--steps", type=int, default=40, help="timed steps")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--method", default="symmetric", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args)
    if args.smoke:
        args.spacing = args.spacing or 0.25
    common.header(1, f"; {args.case}, half model, {args.advance} steps advanced, "
                     f"{args.steps} profiled, each in a new process")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for method, vec in itertools.product(args.methods.split(","),
                                             args.vectorize.split(",")):
            env = dict(os.environ)
            env["NUMBA_LOOP_VECTORIZE"] = vec
            if not args.smoke:     # the cache does not record the setting: one folder each
                env["NUMBA_CACHE_DIR"] = os.path.join(tmp, f"cache-{method}-{vec}")
            argv = [sys.executable, __file__, "--child", "--method", method, "--case", args.case,
                    "--advance", str(args.advance), "--steps", str(args.steps)]
            if args.spacing:
                argv += ["--spacing", str(args.spacing)]
            fresh, _ = common.run_child(argv, env=env)
            cached, _ = common.run_child(argv, env=env)
            rows.append([method, vec, "step", f"{fresh['step_ms']:.1f}",
                         f"{cached['step_ms']:.1f}", f"{cached['step_ms'] / fresh['step_ms']:.2f}"])
            for name in sorted(fresh["passes"], key=lambda k: -fresh["passes"][k]):
                a, b = fresh["passes"][name], cached["passes"].get(name, float("nan"))
                rows.append(["", "", name, f"{a:.1f}", f"{b:.1f}", f"{b / a:.2f}" if a else "-"])
    common.print_table(["method", "vectorize", "pass", "fresh ms", "cached ms", "cached / fresh"],
                       rows)


if __name__ == "__main__":
    sys.exit(main())
