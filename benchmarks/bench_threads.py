"""Thread scaling of the symmetric step on the reference lattice: speed-up and efficiency.

One NX x NY x NZ lattice (default 60 x 60 x 5 at dx = 0.1 m, h = 1.2 dx, demo column,
plasticity and failure active, random velocity 0.05 m/s) is built once; for each thread count
(numba.set_num_threads; default 1, 2, ..., all cores, capped by NUMBA_NUM_THREADS) it is
warmed up and then timed over --steps steps, rounds of all counts repeated --rounds times
(best kept, which damps the noise of a shared machine). Speed-up = t(1 thread) / t(n);
parallel efficiency = speed-up / n. Without 1 in the list, t(1 thread) is taken as
n0 x t(n0) of the smallest count n0 (n0 assumed perfectly efficient).

    python benchmarks/bench_threads.py [--threads 1,2] [--steps 50] [--rounds 2]
        [--lattice 60,60,5] [--dx 0.1]
"""
from __future__ import annotations

import argparse
import os

import numba

import common


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap, many=True)
    common.lattice_arg(ap)
    ap.add_argument("--steps", type=int, default=50, help="timed steps per count (default 50)")
    ap.add_argument("--rounds", type=int, default=2, help="rounds over the counts (best kept)")
    args = ap.parse_args()
    top = numba.config.NUMBA_NUM_THREADS
    if args.threads:
        counts = [int(s) for s in args.threads.split(",")]
    else:
        counts = sorted({1, 2, os.cpu_count() or 1})
    counts = sorted({min(c, top) for c in counts if c >= 1})
    lattice = common.parse_lattice(args.lattice)
    common.header(top, f" (NUMBA_NUM_THREADS pool); counts {counts}, {args.steps} steps x "
                       f"{args.rounds} rounds")
    bench = common.make_bench(common.lattice_case(*lattice, dx=args.dx, h_factor=args.h_factor))
    best = {}
    for _ in range(args.rounds):
        for c in counts:
            common.set_threads(c)
            common.warm_up(bench, 2)
            t = bench.step(args.steps) / args.steps
            best[c] = min(best.get(c, t), t)
    ref_n = counts[0]
    ref = best[ref_n] * ref_n          # ideal one-thread time if 1 is not measured
    n = bench.num_points
    rows = [(c, 1e3 * best[c], n / best[c] / 1e6, ref / best[c], ref / best[c] / c)
            for c in counts]
    print(f"lattice {'x'.join(map(str, lattice))}, N {n}")
    common.print_table(("threads", "ms/step", "M p-steps/s", "speed-up", "efficiency"),
                       rows, ("d", ".2f", ".3f", ".2f", ".2f"))


if __name__ == "__main__":
    main()
