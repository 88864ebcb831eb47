"""Throughput of iceload against PySPH on the same 3D elastic case, both timed in this one run.

The case is PySPH's two colliding elastic balls (benchmarks/pysph/elastic_balls3d.py, a 3D
analogue of Gray, Monaghan & Swift 2001): two balls of radius 10 mm on a cubic lattice of
dx = 0.625 mm (34,154 particles), 4 dx apart, approaching each other at 0.059 times the bulk
sound speed sqrt(K / rho); cubic spline, h = 1.5 dx (support 2h = 3 dx).

- PySPH runs the case in benchmarks/.pysph-venv (made by benchmarks/pysph/setup_venv.sh) as
  ``elastic_balls3d.py --openmp --max-steps STEPS --disable-output`` with OMP_NUM_THREADS =
  THREADS; its own "Run took" time is the wall time (setup and code generation excluded).
- iceload runs the same particle positions shifted by (-5, -5, 0) m, clear of the column, with
  h = 1.5 dx (method.smoothing_factor = 1.5), the same Mach number of approach, elastic ice
  (plasticity and failure unreachable), no gravity and no water, Monaghan viscosity
  alpha = beta = 1 and artificial stress eps = 0.3 as in the PySPH case, ``symmetric``
  formulation, on THREADS numba threads after a warm-up. Its time step is by default PySPH's
  in units of h/c (``--dt pysph``: the same motion per step, so the neighbour list is rebuilt
  as often relative to the motion as it would be in PySPH's run); ``--dt cfl`` uses iceload's
  own CFL step (cfl 0.3, about 6 times larger: rebuilds every few steps at this speed).

Neighbors per particle are counted alike for both codes on their t = 0 positions with a k-d
tree: the other particles j != i with r_ij < 2h, i.e. with a nonzero kernel weight. On this
lattice 2h falls exactly on a shell of 30 lattice neighbors (W = 0 there); pairs within a
relative 1e-9 of 2h are counted as outside, so the count does not depend on rounding. (PySPH's
LinkedListNNPS keeps r^2 < (2h)^2 in floating point and itself: a part of that shell, as the
rounding falls, and i; that count is printed too.) Pair throughput = particle-steps/s times
neighbors per particle. PySPH's step (EPEC) evaluates the equations twice, iceload's leapfrog
once; both are counted per time step.

    python benchmarks/bench_pysph.py [--threads 2] [--steps 200] [--pysph-steps 200]
                                     [--skip-pysph [MPART_STEPS_PER_S]] [--json OUT]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numba
import numpy as np
from scipy.spatial import cKDTree

import iceload
from iceload.constitutive.elastic import p_wave_speed
from iceload.constitutive.materials import IceMaterial
from iceload.verification.common import base_case, make_solver

import common

HERE = Path(__file__).resolve().parent
CASE_SCRIPT = HERE / "pysph" / "elastic_balls3d.py"
SETUP_SCRIPT = HERE / "pysph" / "setup_venv.sh"
VENV_PYTHON = HERE / ".pysph-venv" / "bin" / "python"

# The PySPH case's geometry (ElasticBalls3D.initialize/create_particles), mirrored here so that
# iceload gets the same particles without PySPH; run_pysph checks the particle count it reports.
RADIUS = 0.01            # m, ball radius
DX = 0.000625            # m, lattice spacing
HDX = 1.5                # h / dx
GAP = 2 * DX             # m, each ball's centre is RADIUS + GAP off x = 0
MACH = 0.059             # approach speed of each ball / sqrt(K / rho)
PYSPH_DT = 1e-8          # s, the case's fixed time step
PYSPH_C = p_wave_speed(1e7, 0.3975, 1.0)   # m/s, P-wave speed of its E, nu, rho0

PEER_PYSPH_RATE = 0.09  # M particle-steps/s: PySPH 1.0b2, OpenMP, 2 threads (measured when the target was set)
SHIFT = np.array([-5.0, -5.0, 0.0])   # m, iceload's balls, clear of the 2 m column at x = y = 0
TIE = 1e-9               # relative: pairs this close to r = 2h count as at the support (W = 0)
NEIGHBOR_RULE = "j != i with r_ij < 2h (W_ij > 0), 2h = 3 dx, at t = 0"


def ball_positions():
    """(N, 3) positions of the two balls, as ElasticBalls3D.create_particles makes them."""
    r, dx = RADIUS, DX
    x, y, z = np.mgrid[-r:r + 1e-9:dx, -r:r + 1e-9:dx, -r:r + 1e-9:dx]
    x, y, z = x.ravel(), y.ravel(), z.ravel()
    keep = np.flatnonzero(x * x + y * y + z * z <= r * r)
    x, y, z = x[keep], y[keep], z[keep]
    off = r + GAP
    return np.stack([np.concatenate([x - off, x + off]), np.concatenate([y, y]),
                     np.concatenate([z, z])], axis=1)


def neighbor_counts(x, support):
    """Mean neighbors per particle by NEIGHBOR_RULE, and as PySPH's LinkedListNNPS counts them
    (r^2 < support^2 in floating point, i itself included)."""
    pairs = cKDTree(x).query_pairs(support * (1.0 + 1e-6), output_type="ndarray")
    d = x[pairs[:, 0]] - x[pairs[:, 1]]
    r2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]
    n = len(x)
    inside = 2.0 * np.count_nonzero(r2 < (support * (1.0 - TIE)) ** 2) / n
    nnps = 1.0 + 2.0 * np.count_nonzero(r2 < support * support) / n
    return inside, nnps


def pysph_version():
    """PySPH's version in the venv, or None when the venv or PySPH in it is missing."""
    if not VENV_PYTHON.exists():
        return None
    p = subprocess.run([str(VENV_PYTHON), "-c", "import pysph; print(pysph.__version__)"],
                       capture_output=True, text=True)
    return p.stdout.strip() if p.returncode == 0 else None


def parse_particles(text):
    """Total particle count from PySPH's "No of particles:" block ("  name: N" lines)."""
    block = text.split("No of particles:", 1)[1].split("-" * 10, 1)[0]
    return sum(int(n) for name, n in re.findall(r"(\w+): (\d+)", block) if name != "Total")


def run_pysph(threads, steps):
    """Run the case in the venv; returns (particles, wall seconds of PySPH's "Run took")."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    with tempfile.TemporaryDirectory(prefix="pysph-bench-") as out:
        cmd = [str(VENV_PYTHON), str(CASE_SCRIPT), "--openmp", "--max-steps", str(steps),
               "--disable-output", "-d", out]
        p = subprocess.run(cmd, env=env, cwd=out, capture_output=True, text=True)
    text = p.stdout + p.stderr
    took = re.search(r"Run took: ([0-9.]+) secs", text)
    if p.returncode != 0 or took is None or "No of particles:" not in text:
        sys.exit(f"PySPH run failed (rc {p.returncode}): {' '.join(cmd)}\n{text[-3000:]}")
    return parse_particles(text), float(took.group(1))


def iceload_solver(position):
    """iceload's version of the case on ``position``: model, state, control, solver, dt."""
    case = base_case("symmetric", {
        "ice.spacing": DX, "method.smoothing_factor": HDX,
        "method.viscosity_alpha": 1.0, "method.viscosity_beta": 1.0,
        "method.artificial_stress": 0.3, "method.artificial_stress_exponent": 4.0,
        "environment.water": False})
    mat = IceMaterial.from_config(case.ice.material, case.ice.failure)
    velocity = np.zeros_like(position)
    velocity[:, 0] = MACH * np.sqrt(mat.bulk_modulus / mat.density) * np.sign(
        SHIFT[0] - position[:, 0])
    return make_solver(case, position, None, velocity)


def run_iceload(steps, dt_c_over_h=None, warmup=5):
    """Time ``steps`` iceload steps after ``warmup`` (compilation is done by then), on the
    threads numba is set to; dt = dt_c_over_h h / c if given, else iceload's CFL step."""
    model, state, control, solver, dt = iceload_solver(ball_positions() + SHIFT)
    if dt_c_over_h is not None:
        dt = dt_c_over_h * model.sph.h / model.material.sound_speed
    nbrs, nnps = neighbor_counts(state.position, model.sph.support)
    common.time_steps(solver, state, control, dt, warmup)
    builds = solver.nlist.builds
    wall = common.time_steps(solver, state, control, dt, steps)
    if not (np.isfinite(state.velocity).all() and np.isfinite(state.stress).all()):
        sys.exit("iceload's run blew up (non-finite velocity or stress): its time is no rate")
    return dict(particles=int(model.num_particles), neighbors=nbrs, nnps_neighbors=nnps,
                steps=steps, wall_s=wall, neighbor_builds=solver.nlist.builds - builds,
                dt_c_over_h=dt * model.material.sound_speed / model.sph.h)


def row(code, r):
    """Fill in the rates of result ``r`` (particles, neighbors, steps, wall_s or rate)."""
    if "wall_s" in r:
        r["mpart_steps_per_s"] = r["particles"] * r["steps"] / r["wall_s"] / 1e6
    r["mpairs_per_s"] = r["mpart_steps_per_s"] * r["neighbors"]
    steps = f"{r['steps']:6d}" if "steps" in r else f"{'-':>6}"
    wall = f"{r['wall_s']:8.2f}" if "wall_s" in r else f"{'-':>8}"
    print(f"{code:16s} {r['particles']:9d} {r['neighbors']:10.1f} {steps} {wall} "
          f"{r['mpart_steps_per_s']:13.4f} {r['mpairs_per_s']:9.3f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threads", type=int, default=2,
                    help="OpenMP threads for PySPH and numba threads for iceload (default 2)")
    ap.add_argument("--steps", type=int, default=200, help="iceload steps timed (default 200)")
    ap.add_argument("--pysph-steps", type=int, default=200, help="PySPH steps (default 200)")
    ap.add_argument("--skip-pysph", type=float, nargs="?", const=PEER_PYSPH_RATE,
                    metavar="MPART_STEPS_PER_S",
                    help="do not run PySPH; take its M particle-steps/s as given "
                         f"(default {PEER_PYSPH_RATE}, the PySPH 1.0b2 rate on 2 threads measured when the target was set)")
    ap.add_argument("--dt", choices=("pysph", "cfl"), default="pysph",
                    help="iceload's step: PySPH's dt c/h (default) or its own CFL step")
    ap.add_argument("--json", metavar="OUT", help="write the numbers to this JSON file")
    args = ap.parse_args()
    threads = common.set_threads(args.threads)     # at most NUMBA_NUM_THREADS; PySPH gets as many

    pysph_nbrs, pysph_nnps = neighbor_counts(ball_positions(), 2.0 * HDX * DX)
    pysph = dict(neighbors=pysph_nbrs, nnps_neighbors=pysph_nnps,
                 dt_c_over_h=PYSPH_DT * PYSPH_C / (HDX * DX))
    if args.skip_pysph is None:
        version = pysph_version()
        if version is None:
            sys.exit(f"no PySPH in {VENV_PYTHON.parent.parent}: create it with\n"
                     f"    bash {SETUP_SCRIPT.relative_to(HERE.parent)}\n"
                     "or run iceload only with --skip-pysph [MPART_STEPS_PER_S]")
        particles, wall = run_pysph(threads, args.pysph_steps)
        if particles != len(ball_positions()):
            sys.exit(f"PySPH reports {particles} particles, ball_positions() makes "
                     f"{len(ball_positions())}: the case script and this file disagree")
        pysph.update(version=version, particles=particles, steps=args.pysph_steps, wall_s=wall)
    else:
        pysph.update(version="given", particles=len(ball_positions()),
                     mpart_steps_per_s=args.skip_pysph)
    ice = run_iceload(args.steps, pysph["dt_c_over_h"] if args.dt == "pysph" else None)

    print(f"iceload {iceload.__version__} (numba {numba.__version__}) vs PySPH "
          f"{pysph['version']}, {threads} threads, {platform.machine()} "
          f"{os.cpu_count()} CPUs")
    print(f"neighbors/particle: {NEIGHBOR_RULE}")
    print(f"{'code':16s} {'particles':>9} {'nbrs/part':>10} {'steps':>6} {'wall s':>8} "
          f"{'Mpart-step/s':>13} {'Mpairs/s':>9}")
    row(f"PySPH {pysph['version']}", pysph)
    row(f"iceload {iceload.__version__}", ice)
    ratio = ice["mpairs_per_s"] / pysph["mpairs_per_s"]
    print(f"iceload / PySPH pair throughput: {ratio:.2f}x (target >= 8x)")
    print(f"PySPH's LinkedListNNPS count (r^2 < (2h)^2 in floating point, i included): "
          f"{pysph_nnps:.1f}/particle")
    print(f"step: PySPH dt = {pysph['dt_c_over_h']:.3f} h/c (fixed), iceload "
          f"{ice['dt_c_over_h']:.3f} h/c ({args.dt}), c = P-wave speed; iceload rebuilt its "
          f"neighbor list {ice['neighbor_builds']} times in {args.steps} steps")
    if args.json:
        Path(args.json).write_text(json.dumps(dict(
            threads=threads, neighbor_rule=NEIGHBOR_RULE, machine=platform.platform(),
            cpus=os.cpu_count(), pysph=pysph, iceload=dict(ice, version=iceload.__version__),
            ratio_pairs_per_s=ratio), indent=2) + "\n")


if __name__ == "__main__":
    main()
