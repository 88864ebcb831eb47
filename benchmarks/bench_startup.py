"""Start-up of ``iceload run demo``: empty Numba cache (everything compiled) vs warm cache.

Runs, each in a fresh process, with NUMBA_CACHE_DIR set to a new temporary folder:
1. cold: the CLI's own entry point (``iceload.cli.main(["run", CASE, "--out", TMP, "--quiet",
   "--set", "time.max_steps=STEPS"])``) with an empty cache - every kernel is compiled;
2. warm: the same again with the cache the cold run filled;
3. the real command ``iceload run CASE --out TMP --quiet --set time.max_steps=STEPS`` (the
   console script) with the warm cache - the wall time a user sees;
4. with --full, the real command on the whole case (the demo: 0.3 s of ice, minutes), warm.
In 1 and 2 the child (this script with --child) times its stages on CLOCK_MONOTONIC from the
moment the parent spawned it: Python start + ``import iceload.cli, iceload.simulation.runner``;
case loaded, solver built and initialised (SPHSolver/FEMSolver.initialize returned: lattice,
signed-distance grid, neighbour list, the first force evaluation - and the compilation of
their kernels); first step done; all STEPS steps done; exit (the writers' last frame, the
plots, summary.json). The step methods are wrapped in the child only to read the clock.

    python benchmarks/bench_startup.py [--threads 2] [--case demo] [--steps 10] [--full]
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

import common


def child(args):
    spawn = float(os.environ["BENCH_SPAWN"])
    import iceload.cli
    import iceload.simulation.runner  # noqa: F401  (imported by `iceload run` itself, lazily)
    from iceload.fem.solver import FEMSolver
    from iceload.sph.solver import SPHSolver
    marks = {"import": common.monotonic(), "steps": 0}

    def wrap(cls, name):
        orig = getattr(cls, name)

        def timed(self, *a, **kw):
            out = orig(self, *a, **kw)
            now = common.monotonic()
            if name == "initialize":
                marks["init"] = now
            else:
                marks["steps"] += 1
                marks.setdefault("first", now)
                marks["last"] = now
            return out
        setattr(cls, name, timed)
    for cls in (SPHSolver, FEMSolver):
        wrap(cls, "initialize")
        wrap(cls, "step")
    argv = ["run", args.case, "--out", args.out, "--quiet", "--threads", str(args.threads)]
    if args.steps:
        argv += ["--set", f"time.max_steps={args.steps}"]
    rc = iceload.cli.main(argv)
    marks["end"] = common.monotonic()
    print(json.dumps({"rc": rc, "steps": marks["steps"],
                      **{k: marks[k] - spawn for k in ("import", "init", "first", "last", "end")
                         if k in marks}}))


def spawn_child(args, cache, out):
    extra = {"NUMBA_CACHE_DIR": cache} if cache else {}
    env = common.child_env(args.threads, BENCH_SPAWN=repr(common.monotonic()), **extra)
    argv = [sys.executable, __file__, "--child", "--case", args.case, "--out", out,
            "--threads", str(args.threads), "--steps", str(args.steps)]
    return common.run_child(argv, env)


def real_command(args, cache, out, full):
    """(wall s, summary.json) of the console script ``iceload run``; None if not installed."""
    exe = shutil.which("iceload")
    if exe is None:
        return None
    argv = [exe, "run", args.case, "--out", out, "--quiet", "--threads", str(args.threads)]
    if not full:
        argv += ["--set", f"time.max_steps={args.steps}"]
    _, wall = common.run_child(argv, common.child_env(args.threads, NUMBA_CACHE_DIR=cache))
    return wall, json.loads((Path(out) / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap)
    ap.add_argument("--case", default="demo", help="built-in case or TOML file (default demo)")
    ap.add_argument("--steps", type=int, default=10, help="step limit of the runs (default 10)")
    ap.add_argument("--full", action="store_true", help="also the whole case, warm cache")
    ap.add_argument("--smoke", action="store_true",
                    help="only the warm-cache child on the project's own Numba cache, no "
                         "cold compile: does the script still run (CI)")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--out", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args)
    args.threads = common.set_threads(args.threads)
    common.header(args.threads, f", case {args.case}, {args.steps} steps")
    rows = []
    with tempfile.TemporaryDirectory(prefix="iceload-startup-") as tmp:
        cache = None if args.smoke else str(Path(tmp) / "numba-cache")
        for label in ("warm cache",) if args.smoke else ("cold cache", "warm cache"):
            r, wall = spawn_child(args, cache, str(Path(tmp) / label.replace(" ", "-")))
            steps = max(r["steps"] - 1, 1)
            rows.append((label, r["import"], r["init"] - r["import"], r["first"] - r["init"],
                         1e3 * (r["last"] - r["first"]) / steps, r["end"] - r["last"], wall))
            print(f"  done: {label} ({wall:.1f} s)", flush=True)
        runs = [] if args.smoke else [("iceload run, warm", False)] + (
            [("iceload run, full, warm", True)] if args.full else [])
        real = []
        for label, full in runs:
            out = Path(tmp) / label.replace(",", "").replace(" ", "-")
            res = real_command(args, cache, str(out), full)
            if res is None:
                print("  (no iceload console script on PATH: real command skipped)")
                break
            wall, s = res
            real.append((label, s["steps"], s["particles"], s["wall_time_s"], wall))
            print(f"  done: {label} ({wall:.1f} s)", flush=True)
    print()
    common.print_table(("run", "import s", "build+init s", "first step s", "ms/step after",
                        "outputs+exit s", "total s"),
                       rows, ("", ".2f", ".2f", ".2f", ".1f", ".2f", ".2f"))
    print("times from the spawn of the process; build+init includes the compilation (cold) or "
          "the cache load (warm) of the kernels it calls; first step likewise")
    if real:
        print()
        common.print_table(("command", "steps", "particles", "run_case wall s", "process s"),
                           real, ("", "d", "d", ".2f", ".2f"))
        print("run_case wall: summary.json wall_time_s (build to last step); process: spawn to "
              "exit, as the user waits")


if __name__ == "__main__":
    main()
