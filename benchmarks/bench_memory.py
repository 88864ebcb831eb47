"""Memory per particle of a process that builds and steps a case (target < 2 KB/particle).

Each size runs in a fresh subprocess (this script with --child), so that its peak RSS
(resource.getrusage ru_maxrss) belongs to that size alone. The child records
- RSS after the imports (iceload and the solver modules);
- RSS after a warm-up: a tiny lattice of the same formulation built and stepped, so that every
  Numba kernel is compiled or loaded from the cache (the machine code and LLVM state are a
  fixed cost, not per particle);
- the peak RSS after building the case and stepping it --steps steps (this includes the
  transient peaks of the build: lattice, signed-distance grid, neighbour list, FEM mesh);
- the bytes of the distinct numpy arrays the run holds (state, state.own, model, solver,
  neighbour list, formulation and FEM buffers; the structure's grid apart).
Columns: (peak - after imports) / N, (peak - after warm-up) / N (the per-particle figure the
target applies to) and arrays / N, in bytes per particle (per element for fem); grid: the
structure's signed-distance grid (a fixed cost, in the peak but not in arrays), in MB and per
particle.

    python benchmarks/bench_memory.py [--threads 2] [--sizes 30,60,120] [--nz 5]
        [--cases lattice,paper-smooth] [--formulations symmetric] [--steps 5]
"""
from __future__ import annotations

import argparse
import gc
import json
import sys

import common

TARGET = 2048     # bytes per particle


def child(args):
    import iceload.fem.solver          # noqa: F401  (what make_bench imports, in the baseline)
    import iceload.verification.common  # noqa: F401
    rss_import = common.current_rss()
    tiny = common.make_bench(common.lattice_case(6, 6, 3, args.dx, args.formulation))
    common.warm_up(tiny, 2)
    del tiny
    gc.collect()
    rss_warm = common.current_rss()
    kind, _, size = args.child.partition(":")
    if kind == "lattice":
        case = common.lattice_case(int(size), int(size), args.nz, args.dx, args.formulation)
    else:
        case = common.named_case(kind, args.formulation)
    bench = common.make_bench(case)
    bench.step(args.steps)
    per_point, structure_bytes = common.memory_per_point(bench)
    print(json.dumps({"N": bench.num_points, "rss_import": rss_import, "rss_warm": rss_warm,
                      "peak": common.peak_rss(), "rss_end": common.current_rss(),
                      "arrays_per_point": per_point, "structure_bytes": structure_bytes}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap)
    ap.add_argument("--sizes", default="30,60,120", help="lattice NX = NY values")
    ap.add_argument("--nz", type=int, default=5)
    ap.add_argument("--dx", type=float, default=common.DEFAULT_DX)
    ap.add_argument("--cases", default="lattice,paper-smooth",
                    help="lattice (at each of --sizes) and/or built-in case names")
    ap.add_argument("--formulations", default="symmetric",
                    help=f"comma list of {', '.join(common.FORMULATIONS)}")
    ap.add_argument("--steps", type=int, default=5, help="steps after the build (default 5)")
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--formulation", default="symmetric", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        common.set_threads(args.threads)
        return child(args)
    threads = common.set_threads(args.threads)
    common.header(threads, ", one subprocess per row")
    specs = []
    for token in args.cases.split(","):
        if token == "lattice":
            specs += [(f"lattice:{s}", f"{s}x{s}x{args.nz}") for s in args.sizes.split(",")]
        else:
            specs.append((token, token))
    rows = []
    mb = 1.0 / 2 ** 20
    for form in args.formulations.split(","):
        for spec, label in specs:
            argv = [sys.executable, __file__, "--child", spec, "--formulation", form,
                    "--threads", str(threads), "--steps", str(args.steps), "--dx", str(args.dx),
                    "--nz", str(args.nz)]
            r, wall = common.run_child(argv, common.child_env(threads))
            n = r["N"]
            per_warm = (r["peak"] - r["rss_warm"]) / n
            rows.append((label, form, n, r["rss_import"] * mb, r["rss_warm"] * mb,
                         r["peak"] * mb, (r["peak"] - r["rss_import"]) / n, per_warm,
                         r["arrays_per_point"], r["structure_bytes"] * mb,
                         r["structure_bytes"] / n, "yes" if per_warm < TARGET else "NO"))
            print(f"  done: {label} {form} ({wall:.1f} s)", flush=True)
    print()
    common.print_table(("case", "formulation", "N", "imports MB", "warm MB", "peak MB",
                        "B/p vs imports", "B/p vs warm", "arrays B/p", "grid MB", "grid B/p",
                        "< 2 KB"),
                       rows, ("", "", "d", ".0f", ".0f", ".0f", ".0f", ".0f", ".0f", ".1f", ".0f",
                              ""))
    print("B/p: bytes per particle (per element for fem); warm = after the kernels are loaded; "
          "arrays: allocated bytes, without the structure's signed-distance grid (grid, a "
          "fixed cost, is in the peak); < 2 KB applies to B/p vs warm")


if __name__ == "__main__":
    main()
