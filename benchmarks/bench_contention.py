"""The demo on a shared machine: wall time with one competing busy process, against 1 thread
and against the quiet machine.

Each variant runs ``iceload run demo`` in a child process (warm Numba cache), with or without
a busy-looping competitor process started just before it, with the thread count and the
OpenMP wait policy given; the variants are run in alternating rounds and the best round of
each is printed.

    python benchmarks/bench_contention.py [--end 0.3] [--rounds 2]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BUSY = "while True: pass"

# (name, busy competitor, threads (None: iceload's default, chosen while it runs), environment)
VARIANTS = [
    ("quiet, iceload's default (threads chosen while running)", False, None, {}),
    ("quiet, 2 threads", False, 2, {}),
    ("quiet, 1 thread", False, 1, {}),
    ("quiet, 2 threads, passive waits (OMP_WAIT_POLICY=PASSIVE)", False, 2,
     {"OMP_WAIT_POLICY": "PASSIVE"}),
    ("busy, iceload's default (threads chosen while running)", True, None, {}),
    ("busy, 2 threads", True, 2, {}),
    ("busy, 2 threads, spinning waits (OMP_WAIT_POLICY=ACTIVE)", True, 2,
     {"OMP_WAIT_POLICY": "ACTIVE"}),
    ("busy, 2 threads, passive waits (OMP_WAIT_POLICY=PASSIVE)", True, 2,
     {"OMP_WAIT_POLICY": "PASSIVE"}),
    ("busy, 1 thread", True, 1, {}),
]


def run_demo(end: float, threads, env_extra: dict, busy: bool):
    """(wall s, the run's thread summary)."""
    env = dict(os.environ)
    for k in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT"):
        env.pop(k, None)
    env.update(env_extra)
    competitor = subprocess.Popen([sys.executable, "-c", BUSY]) if busy else None
    try:
        time.sleep(0.5 if busy else 0.0)
        with tempfile.TemporaryDirectory() as d:
            cmd = [sys.executable, "-m", "iceload.cli", "run", "demo", "--quiet", "--out", d,
                   "--set", f"time.end={end}", "--set", "time.snapshot_interval=0"]
            if threads:
                cmd += ["--threads", str(threads)]
            t = time.perf_counter()
            subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            wall = time.perf_counter() - t
            s = json.loads((Path(d) / "summary.json").read_text())
            info = (f"at end {s.get('threads_at_end')}, {s.get('thread_switches')} switches"
                    if threads is None else "")
            return wall, info
    finally:
        if competitor is not None:
            competitor.kill()
            competitor.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end", type=float, default=0.3, help="simulated time of the demo (s)")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--only", nargs="+", default=None, metavar="NAME",
                    help="only these variants (their names as printed)")
    args = ap.parse_args()
    variants = [v for v in VARIANTS if not args.only or v[0] in args.only]
    run_demo(0.002, 1, {}, False)                   # compile / load the cache
    best = {name: float("inf") for name, *_ in variants}
    for r in range(args.rounds):
        for name, busy, threads, env in variants:
            w, info = run_demo(args.end, threads, env, busy)
            best[name] = min(best[name], w)
            print(f"round {r + 1}: {name:58s} {w:7.1f} s {info}", flush=True)
    quiet = best.get("quiet, 2 threads", float("nan"))
    print(f"\ndemo to t = {args.end:g} s, best of {args.rounds} rounds, {os.cpu_count()} CPUs")
    print("| variant | wall (s) | vs quiet 2 threads |\n|---|---|---|")
    for name, *_ in variants:
        print(f"| {name} | {best[name]:.1f} | {best[name] / quiet:.2f}x |")


if __name__ == "__main__":
    main()
