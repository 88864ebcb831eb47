"""Throughput of one full symmetric-renormalized SPH step (the step optimisation's reference lattice).

Lattice NX x NY x NZ at dx = 0.1 m, h = 1.2 dx, cubic kernel, float64; the full step
(kick, drift, neighbor check, deformation+stress pass, corrected-stress pass, momentum pass,
contact, kick) with plasticity and failure active, on the threads numba is given.
Prints particle-steps/s, neighbor pairs/s (pairs within the support, each i-j counted once per
direction), a per-pass profile and memory per particle.

    python benchmarks/bench_step.py [--threads 2] [--steps 200] [--sizes 30,60,90]
"""
from __future__ import annotations

import argparse
import time

import numba
import numpy as np

import common
import iceload


def profile(model, state, control, form, solver, dt, steps):
    """Seconds per step of each pass, measured by calling the passes one by one with the
    records the symmetric formulation gives them (sph/formulations/symmetric.py)."""
    from iceload.records import ArtificialStress, Gradients, Pairs, Particles, Rates
    from iceload.sph.generated import symmetric as loops
    from iceload.sph.support import fill_support_list
    skip = form.skip_mask(state)
    nl = solver.nlist
    pj, pn = form.support.update(state.position, nl, skip)
    m = model
    pts = Particles(state.position, state.velocity, m.mass, state.density, state.volume, skip)
    pairs = Pairs(nl.offsets, pj, pn)
    kern = m.sph.kernel_record
    law = m.law_record
    art = ArtificialStress(m.sph.artificial_stress, m.sph.artificial_stress_exponent,
                           m.sph.w_spacing, state.art_stress)
    out = {}

    def clock(name, fn):
        t0 = time.perf_counter()
        for _ in range(steps):
            fn()
        out[name] = (time.perf_counter() - t0) / steps

    clock("deformation+stress", lambda: loops.deformation_stress_pass(
        pts, pairs, kern, state.ice_fields(), law, dt,
        Gradients(state.correction, state.velocity_gradient), state.work_record()))
    clock("corrected stress", lambda: loops.corrected_stress_pass(
        state.stress, state.correction, state.velocity_gradient, state.position,
        state.velocity, m.mass, state.density, 0.0, state.corrected_stress, state.volume,
        form._no_tensor, form.neighbour_record))
    clock("momentum", lambda: loops.momentum_pass(
        form.neighbour_record, state.corrected_stress, pairs, kern, law, m.viscosity_record,
        art, Rates(state.acceleration, state.visc_power)))
    clock("contact (exact cylinder)", lambda: solver._contact(state, dt))
    clock("contact (SDF grid, ring)", grid_contact(model, state, dt))
    clock("kick x2 + drift", lambda: (solver._kick(state, control.drift_velocity, 0.5 * dt, True),
                                      solver._kick(state, control.drift_velocity, 0.5 * dt, False)))
    sl = form.support
    clock("support list fill", lambda: fill_support_list(
        state.position, nl.offsets, nl.indices, skip, skip, sl.radius, sl.tie_lo, sl.tie_hi,
        sl.positive, sl.pair_j, sl.pair_n, sl.tie_n))
    clock("neighbor rebuild", lambda: solver.search.allocate(state.position))
    return out


def grid_contact(model, state, dt):
    """The contact pass of the same particles against the ring add-on's signed-distance grid,
    the lattice centred on the column so that every particle does the trilinear lookup."""
    from iceload.contact.loops import contact_pass, sdf_arrays, surface_record
    from iceload.records import ContactOut, Penalty
    from iceload.geometry.shapes import build_structure
    from iceload.structure.structure import build_structure_model
    case = iceload.load_case("demo", {"structure.shape": "ring", "ice.spacing": model.spacing})
    x = state.position - state.position.mean(axis=0)
    geom = build_structure(case.structure)
    structure = build_structure_model(case, geom, x.min(axis=0), x.max(axis=0), 3)
    grid = sdf_arrays(structure)
    ignore = np.zeros(len(x), dtype=np.uint8)
    face = np.zeros(len(x), dtype=np.int32)
    force = np.zeros_like(x)
    point = np.zeros_like(x)

    def run():
        contact_pass(x, state.velocity, model.mass, ignore, surface_record(structure, grid),
                     Penalty(model.contact.stiffness, 0.1, 0.01, 0.01, model.contact.distance),
                     dt, ContactOut(force, point, face))
    return run


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=numba.config.NUMBA_NUM_THREADS)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--sizes", default="30,60,90", help="NX = NY values; NZ = 5")
    ap.add_argument("--profile-size", type=int, default=60,
                    help="the NX = NY of --sizes whose lattice the per-pass profile is taken on")
    args = ap.parse_args()
    numba.set_num_threads(args.threads)
    print(f"iceload {iceload.__version__}, numba {numba.__version__}, threads {args.threads}")
    print(f"{'lattice':>12} {'N':>7} {'nbrs':>6} {'builds':>6} {'Mpart-step/s':>13} "
          f"{'Mpairs/s':>9} {'B/particle':>10}")
    ref = None
    for n in (int(s) for s in args.sizes.split(",")):
        bench = common.make_bench(common.lattice_case(n, n, 5))   # 0.05 m/s random velocity
        model, state, solver = bench.model, bench.state, bench.solver
        common.warm_up(bench, 5)
        b0 = solver.nlist.builds
        wall = bench.step(args.steps)
        npart = model.num_particles
        nbrs = common.pairs_in_support(state.position, solver.nlist.offsets,
                                       solver.nlist.indices, model.sph.support) / npart
        rate = npart * args.steps / wall
        print(f"{n}x{n}x5".rjust(12), f"{npart:7d} {nbrs:6.1f} {solver.nlist.builds - b0:6d} "
              f"{rate / 1e6:13.3f} {rate * nbrs / 1e6:9.1f} "
              f"{common.memory_per_point(bench)[0]:10.0f}")
        if n == args.profile_size:
            ref = (model, state, bench.control, solver.formulation, solver, bench.dt)
    if ref is not None:
        prof = profile(*ref, steps=max(20, args.steps // 4))
        sph = prof["deformation+stress"] + prof["corrected stress"] + prof["momentum"]
        size = f"{args.profile_size}x{args.profile_size}x5"
        print(f"\nprofile of one step, {size} lattice, as a share of the SPH passes "
              "(support list fill and neighbor rebuild: per build):")
        for k, v in prof.items():
            print(f"  {k:26s} {v * 1e3:8.3f} ms  {100 * v / sph:6.1f} %")


if __name__ == "__main__":
    main()
