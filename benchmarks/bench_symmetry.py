"""Half against whole (case.symmetry = "xz", docs/symmetry.md): the cost of a step, side by side.

The case (default paper-smooth at its own 0.125 m, the elastic column and the crushed-ice
model) is built three times with the runner's own factory: the whole model, the half with
its mirror particles as the engine runs it (the mirror particles are neighbours but form no
sums of their own), and the same half with the mirror particles' own sums formed, as before
that change (``ghost sums``: the formulation's model told it has no mirror rows, so every
row is summed; the sync then overwrites the ghosts' rows, so the answer is the same). Each
is advanced --advance steps at the whole model's stable step (the ice in contact and
crushing), then the three are timed over --steps steps in turn, --rounds times (the best
round kept: the host is shared). Printed: ms per step, particles (real + mirror), half /
whole. The whole model's cost is the reference: the target set for it is half / whole <= 0.55.

    python benchmarks/bench_symmetry.py [--case paper-smooth] [--method symmetric]
        [--advance 1000] [--steps 100] [--rounds 3] [--threads 2]
"""
from __future__ import annotations

import argparse
import dataclasses

import iceload
from iceload.simulation.runner import build_solver

import common


def build(case, ghost_sums: bool = False):
    model, state, control, structure, solver = build_solver(case)
    if ghost_sums:
        form = solver.formulation
        form.model = dataclasses.replace(form.model, mirror_rows=0)
    return model, state, control, solver


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="paper-smooth")
    ap.add_argument("--method", default="symmetric", choices=["symmetric", "total_lagrangian",
                                                              "mls"])
    ap.add_argument("--spacing", type=float, default=None, help="ice.spacing (default: the case's)")
    ap.add_argument("--advance", type=int, default=1000, help="steps before timing")
    ap.add_argument("--steps", type=int, default=100, help="timed steps per round")
    ap.add_argument("--rounds", type=int, default=3)
    common.thread_arg(ap)
    args = ap.parse_args()
    threads = common.set_threads(args.threads)
    over = {"method.name": args.method}
    if args.spacing:
        over["ice.spacing"] = args.spacing
    whole_case = iceload.load_case(args.case, over)
    half_case = iceload.load_case(args.case, {**over, "case.symmetry": "xz"})
    common.header(threads, f"; {args.case}, {args.method}, {args.advance} steps advanced, "
                           f"{args.steps} timed x {args.rounds} rounds")
    runs = {"whole": build(whole_case), "half": build(half_case),
            "half, ghost sums": build(half_case, ghost_sums=True)}
    _, wstate, _, wsolver = runs["whole"]
    dt = wsolver.stable_dt(wstate, whole_case.time.cfl, 1.5)
    for model, state, control, solver in runs.values():
        solver.initialize(state, control, dt)
        common.time_steps(solver, state, control, dt, args.advance)
    best = {k: float("inf") for k in runs}
    for _ in range(args.rounds):
        for k, (model, state, control, solver) in runs.items():
            best[k] = min(best[k], common.time_steps(solver, state, control, dt, args.steps))
    rows = []
    for k, (model, state, control, solver) in runs.items():
        plane = getattr(solver, "plane", None)
        ghosts = plane.num_ghosts if plane is not None else 0
        rows.append([k, f"{model.num_particles:,} + {ghosts:,}",
                     f"{1e3 * best[k] / args.steps:.2f}",
                     f"{best[k] / best['whole']:.3f}", f"{float(state.failed.mean()):.4f}"])
    common.print_table(["model", "particles + mirror", "ms / step", "/ whole", "failed"], rows)


if __name__ == "__main__":
    main()
