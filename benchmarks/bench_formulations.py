"""One full step of each formulation (symmetric, total_lagrangian, mls, fem), case by case.

Cases: ``lattice`` - the reference NX x NY x NZ lattice (default 60 x 60 x 5 at dx = 0.1 m,
h = 1.2 dx, the demo's smooth rigid column, elastic-plastic ice with failure active, a random
velocity of 0.05 m/s so the lattice deforms) - and ``paper-smooth`` at its own spacing
(0.125 m, 43 264 particles). Each (case, formulation) is built with the package's solver
factory, warmed up (Numba compile or cache load, first rebuild) and then timed over --steps
full steps (solver.step: kicks, drift, neighbour check, the formulation's passes, contact,
structure loads); the formulations of a case take turns for --rounds rounds and each keeps its
best round (the machine's noise comes in bursts of tens of percent: interleaved best-of rounds
keep the ratios honest).

Columns: N = particles (SPH) or hexahedral elements (FEM, its nodes are more); ms/step;
M point-steps/s (particle-steps, element-steps for fem); ratio = ms/step over the symmetric
formulation's on the same case.

    python benchmarks/bench_formulations.py [--threads 2] [--steps 30]
        [--cases lattice,paper-smooth] [--formulations symmetric,total_lagrangian,mls,fem]
        [--lattice 60,60,5] [--dx 0.1]
"""
from __future__ import annotations

import argparse

import common


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap)
    common.lattice_arg(ap)
    ap.add_argument("--steps", type=int, default=30, help="timed steps per run (default 30)")
    ap.add_argument("--warmup", type=int, default=3, help="untimed steps first (default 3)")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    ap.add_argument("--cases", default="lattice,paper-smooth",
                    help="comma list: lattice and/or built-in case names")
    ap.add_argument("--formulations", default=",".join(common.FORMULATIONS))
    args = ap.parse_args()
    threads = common.set_threads(args.threads)
    lattice = common.parse_lattice(args.lattice)
    forms = args.formulations.split(",")
    for f in forms:
        if f not in common.FORMULATIONS:
            raise SystemExit(f"--formulations {f!r}: allowed {', '.join(common.FORMULATIONS)}")
    common.header(threads, f", best of {args.rounds} rounds of {args.steps} steps after "
                           f"{args.warmup}")
    rows = []
    for token in args.cases.split(","):
        label = common.case_label(token, lattice)
        benches = {}
        for form in forms:
            benches[form] = common.make_bench(common.case_for(token, form, lattice, args.dx,
                                                              args.h_factor))
            common.warm_up(benches[form], args.warmup)
        best = {form: float("inf") for form in forms}
        for _ in range(args.rounds):
            for form, bench in benches.items():
                best[form] = min(best[form], bench.step(args.steps) / args.steps)
        ref = 1e3 * best["symmetric"] if "symmetric" in best else None
        for form, bench in benches.items():
            ms = 1e3 * best[form]
            n = bench.num_points
            ratio = f"{ms / ref:.2f}" if ref else "-"
            rows.append((form, label, n, ms, n / best[form] / 1e6, ratio))
            print(f"  done: {form:16s} {label:14s} N {n:7d}  {ms:9.2f} ms/step", flush=True)
        del benches
    print()
    common.print_table(("formulation", "case", "N", "ms/step", "M pt-steps/s", "ratio"),
                       rows, ("", "", "d", ".2f", ".3f", ""))
    print("N: particles (SPH) or elements (fem); ratio: ms/step over symmetric, same case")


if __name__ == "__main__":
    main()
