"""Weak scaling in N: symmetric step time per particle-step from ~10^3 to ~10^6 particles.

NX x NX x NZ lattices at dx (default NX = 14, 45, 141, 447 with NZ = 5 at 0.1 m: 980 to
999 045 particles; h = 1.2 dx; the demo's column, plasticity and failure active, a random
velocity of 0.05 m/s). For each size: build, warm up, time one step, then enough steps to fill
about --seconds (at least 2, at most 200), and time one neighbour-list build
(VerletSearch.allocate on the current positions) separately. ns/particle-step should stay
flat as N grows (no O(N log N) or O(N^2) part, no cache cliff); "rebuilds" are the neighbour
rebuilds that happened inside the timed steps (their cost is in ms/step).
Sizes above --max-particles are skipped (a 10^6 lattice needs about 2.5 GB and a minute or
two).

    python benchmarks/bench_scaling.py [--threads 2] [--sizes 14,45,141,447] [--nz 5]
        [--max-particles 1100000] [--seconds 3]
"""
from __future__ import annotations

import argparse

import common


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap)
    ap.add_argument("--sizes", default="14,45,141,447", help="NX = NY values (default %(default)s)")
    ap.add_argument("--nz", type=int, default=5)
    ap.add_argument("--dx", type=float, default=common.DEFAULT_DX)
    ap.add_argument("--max-particles", type=int, default=1_100_000)
    ap.add_argument("--seconds", type=float, default=3.0, help="timed seconds per size (about)")
    args = ap.parse_args()
    threads = common.set_threads(args.threads)
    common.header(threads)
    rows = []
    for nx in (int(s) for s in args.sizes.split(",")):
        if nx * nx * args.nz > args.max_particles:
            print(f"  skip {nx}x{nx}x{args.nz}: {nx * nx * args.nz} > --max-particles")
            continue
        bench = common.make_bench(common.lattice_case(nx, nx, args.nz, args.dx))
        common.warm_up(bench, 2)
        one = bench.step(1)
        steps = common.steps_for(one, args.seconds)
        b0 = bench.solver.nlist.builds
        wall = bench.step(steps)
        rebuilds = bench.solver.nlist.builds - b0
        search, x = bench.solver.search, bench.state.position
        t_build = common.time_call(lambda: search.allocate(x), 1 if nx > 200 else 3)
        n = bench.num_points
        entries = bench.solver.nlist.num_pairs / n
        rows.append((f"{nx}x{nx}x{args.nz}", n, steps, rebuilds, 1e3 * wall / steps,
                     1e9 * wall / (steps * n), n * steps / wall / 1e6, entries,
                     1e3 * t_build, 1e9 * t_build / n))
        print(f"  done: {rows[-1][0]} N {n} ({steps} steps, {wall:.1f} s)", flush=True)
        del bench
    print()
    common.print_table(("lattice", "N", "steps", "rebuilds", "ms/step", "ns/p-step",
                        "M p-steps/s", "entries/p", "nbr build ms", "ns/p build"),
                       rows, ("", "d", "d", "d", ".2f", ".0f", ".3f", ".1f", ".1f", ".0f"))
    if len(rows) > 1:
        r = [row[5] for row in rows]
        print(f"ns/particle-step, largest over smallest N: {r[-1] / r[0]:.2f} "
              f"(1.00 = flat; the smallest lattices are mostly surface and launch overhead)")


if __name__ == "__main__":
    main()
