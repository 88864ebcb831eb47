"""What the crushed-ice model costs per step against the study's zero_stress, in crushing.

A lattice at rest fails nowhere, so the cost of a failed-particle mode shows only once ice is
crushing. Each mode's solver (symmetric, or --formulation) runs the demo case (the smooth
column, 4 x 4 m at 0.125 m, 4096 particles) from rest to --until (default 0.2 s: crushing
under way, a few hundred failed particles), then the two modes take turns for --rounds rounds
of --steps timed steps and each keeps its best round.

Columns: mode, failed particles at the timing, ms/step, M particle-steps/s, ratio to
zero_stress. The crushed mode's extra work per step: the crushed return of the failed
particles and the zero-energy control on the pairs that touch them (symmetric only).

    python benchmarks/bench_crushing.py [--threads 2] [--formulation symmetric]
        [--until 0.2] [--steps 200] [--rounds 3] [--set KEY=VALUE ...]
"""
from __future__ import annotations

import argparse
import time

import common

import iceload
from iceload.config import parse_override
from iceload.model.builder import build
from iceload.motion.integrator import max_speed
from iceload.sph.formulations import make_formulation
from iceload.sph.solver import SPHSolver

MODES = ("zero_stress", "crushed")


def solver_for(mode, formulation, overrides):
    case = iceload.load_case("demo", {"method.failed_particles": mode,
                                      "method.name": formulation, **overrides})
    model, state, control, structure = build(case)
    form = make_formulation(case.method.name, model, case.method)
    solver = SPHSolver(model, form, case.method.neighbor_skin, structure)
    solver.initialize(state, control, solver.stable_dt(state, case.time.cfl, 0.0))
    return case, model, state, control, solver


def advance(case, state, control, solver, until=None, steps=None):
    n = 0
    t0 = time.perf_counter()
    while (until is not None and state.t < until) or (steps is not None and n < steps):
        dt = solver.stable_dt(state, case.time.cfl, max_speed(state.velocity))
        solver.step(state, control, dt)
        n += 1
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap)
    ap.add_argument("--formulation", default="symmetric",
                    help="symmetric, total_lagrangian or mls")
    ap.add_argument("--until", type=float, default=0.2, help="simulated time before timing")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args()
    threads = common.set_threads(args.threads)
    overrides = dict(parse_override(s) for s in args.overrides)
    common.header(threads, f", {args.formulation}, demo case to t = {args.until:g} s, best of "
                           f"{args.rounds} rounds of {args.steps} steps")
    runs = {}
    for mode in MODES:
        case, model, state, control, solver = solver_for(mode, args.formulation, overrides)
        advance(case, state, control, solver, until=args.until)
        runs[mode] = (case, model, state, control, solver)
        print(f"  ready: {mode:12s} t = {state.t:.3f} s, failed {int(state.failed.sum())}",
              flush=True)
    best = {m: float("inf") for m in MODES}
    for _ in range(args.rounds):
        for mode, (case, model, state, control, solver) in runs.items():
            best[mode] = min(best[mode], advance(case, state, control, solver,
                                                 steps=args.steps) / args.steps)
    rows = []
    for mode, (case, model, state, control, solver) in runs.items():
        n = model.num_particles
        rows.append((mode, int(state.failed.sum()), 1e3 * best[mode], n / best[mode] / 1e6,
                     f"{best[mode] / best['zero_stress']:.2f}"))
    print()
    common.print_table(("mode", "failed", "ms/step", "M pt-steps/s", "ratio"), rows,
                       ("", "d", ".2f", ".3f", ""))
    print(f"particles: {runs['crushed'][1].num_particles}; ratio: ms/step over zero_stress "
          f"(failed: particles failed when the timing ended)")


if __name__ == "__main__":
    main()
