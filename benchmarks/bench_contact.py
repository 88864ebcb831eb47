"""Cost of the contact pass per step: exact smooth column vs signed-distance grid (ring add-on).

For the demo and paper geometries (built-in cases demo, demo-ring, paper-smooth, paper-ring)
the ice sheet is moved --advance m towards the structure (default 0.25 m, about 0.17 s of
drift) and the particles that would then be inside the structure are dropped, so that a
crushing front touches it. The particles are split by their signed distance d to the surface:
- contact: d < contact distance r_c (penalty force and friction are evaluated);
- in grid: inside the box of the structure's signed-distance grid, not in contact (the grid
  kind does its trilinear lookup there; the exact cylinder one square root);
- outside: beyond the grid box (the grid kind returns at its bounds test).
The contact pass (motion.points.PointKinematics._contact_pass, i.e. contact.loops.
contact_pass with the solver's arguments) is timed on all particles and on each group alone
(a group smaller than --min-group tiled to that size); ns/particle of a group = (its time -
the time of the pass on no particle, i.e. the parallel-launch overhead) / its size. There is
no near-structure restriction in the code: every particle of the set is visited every step,
so the cost of the particles away from the structure is (ns/particle of "in grid" or
"outside") x their number - linear in N.
Also timed per step over all particles: the structure's load bookkeeping
(structure.structure.record_structure_loads: faces and panels, serial) and the support reaction
(structure.reaction, serial), and - unless --step-steps 0 - a full symmetric step of the
case at t = 0 for scale.

    python benchmarks/bench_contact.py [--threads 2]
        [--cases demo,demo-ring,paper-smooth,paper-ring] [--advance 0.25] [--repeat 50]
        [--min-group 20000] [--step-steps 3]
"""
from __future__ import annotations

import argparse
import dataclasses
from types import SimpleNamespace

import numpy as np

import common
from iceload.contact.loops import ANALYTIC, sdf_arrays, signed_distances
from iceload.model.builder import build
from iceload.motion.points import PointKinematics
from iceload.records import ContactOut
from iceload.structure.structure import record_structure_loads
from iceload.sph.formulations import make_formulation


def subset(model, structure, x, v, idx):
    """A stand-in solver and state holding the particles ``idx`` (what _contact_pass and
    record_structure_loads read)."""
    n = len(idx)
    solver = SimpleNamespace(model=dataclasses.replace(model, position0=x[idx],
                                                       mass=model.mass[idx]),
                             structure=structure, _grid=sdf_arrays(structure))
    state = SimpleNamespace(position=np.ascontiguousarray(x[idx]),
                            velocity=np.ascontiguousarray(v[idx]),
                            contact_force=np.zeros((n, 3)), contact_point=np.zeros((n, 3)),
                            contact_face=np.full(n, -1, dtype=np.int32))
    # the contact's view of the State (model.State.contact_record)
    state.contact_record = lambda: ContactOut(state.contact_force, state.contact_point,
                                              state.contact_face)
    return solver, state, np.zeros(n, dtype=np.uint8)


def in_grid_box(structure, x):
    sdf = structure.sdf
    if sdf is None:
        return np.zeros(len(x), dtype=bool)
    hi = sdf.origin + sdf.spacing * (np.array(sdf.shape) - 1)
    return ((x >= sdf.origin) & (x < hi)).all(axis=1)


def measure(name, args):
    case = common.named_case(name)
    model, state, control, structure = build(case)
    x = model.position0 + np.array([args.advance, 0.0, 0.0])
    keep = signed_distances(structure, x) >= 0.0
    x = np.ascontiguousarray(x[keep])
    v = np.ascontiguousarray(state.velocity[keep])
    d = signed_distances(structure, x)
    contact = d < model.contact.distance
    grid = in_grid_box(structure, x) & ~contact
    outside = ~contact & ~grid
    dt = make_formulation("symmetric", model).stable_dt(state, case.time.cfl, 1.5)
    out = {"case": name, "kind": "exact" if structure.kind == ANALYTIC else "grid",
           "N": len(x), "n_contact": int(contact.sum()), "n_grid": int(grid.sum()),
           "n_out": int(outside.sum())}
    groups = {"empty": np.zeros(0, dtype=np.int64), "all": np.arange(len(x)),
              "contact": np.nonzero(contact)[0], "grid": np.nonzero(grid)[0],
              "out": np.nonzero(outside)[0]}
    for key, idx in groups.items():
        if key not in ("all", "empty"):
            if len(idx) == 0:
                out[key] = float("nan")
                continue
            idx = np.resize(idx, max(len(idx), args.min_group))   # tiled: a timeable size
        solver, st, ignore = subset(model, structure, x, v, idx)

        def run():
            PointKinematics._contact_pass(solver, st, dt, ignore)
        run()
        t = common.time_call(run, args.repeat, 0.05)
        if key in ("all", "empty"):
            out[key] = t
        else:
            out[key] = max(t - out["empty"], 0.0) / len(idx)     # s per particle, net
        if key == "all":
            out["touching"] = int((np.abs(st.contact_force).sum(axis=1) > 0.0).sum())
            record_structure_loads(structure, st, dt)
            out["loads"] = common.time_call(lambda: record_structure_loads(structure, st, dt),
                                            args.repeat, 0.05)
            structure.reaction(st)
            out["reaction"] = common.time_call(lambda: structure.reaction(st), args.repeat,
                                               0.05)
    out["step"] = 0.0
    if args.step_steps > 0:
        bench = common.make_bench(case, perturb=0.0)
        common.warm_up(bench, 2)
        out["step"] = bench.step(args.step_steps) / args.step_steps
        out["N_step"] = bench.num_points
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.thread_arg(ap)
    ap.add_argument("--cases", default="demo,demo-ring,paper-smooth,paper-ring")
    ap.add_argument("--advance", type=float, default=0.25,
                    help="m the ice is moved into the structure (default 0.25)")
    ap.add_argument("--repeat", type=int, default=50, help="timed calls per figure (median)")
    ap.add_argument("--min-group", type=int, default=20000,
                    help="groups are tiled to at least this many particles (default 20000)")
    ap.add_argument("--step-steps", type=int, default=3,
                    help="full symmetric steps timed for scale (0 = skip)")
    args = ap.parse_args()
    threads = common.set_threads(args.threads)
    common.header(threads, f", ice advanced {args.advance:g} m into the structure")
    res = [measure(name, args) for name in args.cases.split(",")]
    print("\ncontact pass: all particles, and ns per particle of each group timed alone")
    rows = []
    for r in res:
        parts = {g: r[f"n_{g}"] * r[g] for g in ("contact", "grid", "out") if r[f"n_{g}"]}
        model_all = sum(parts.values())
        away = parts.get("grid", 0.0) + parts.get("out", 0.0)
        rows.append((r["case"], r["kind"], r["N"], r["n_contact"], r["n_grid"], r["n_out"],
                     1e6 * r["all"], 1e6 * r["empty"], 1e9 * (r["all"] - r["empty"]) / r["N"],
                     1e9 * r["contact"], 1e9 * r["grid"], 1e9 * r["out"],
                     model_all / max(r["all"] - r["empty"], 1e-30),
                     100.0 * away / max(model_all, 1e-30)))
    common.print_table(
        ("case", "kind", "N", "contact", "in grid", "outside", "all us", "call us",
         "ns/p all", "ns/p contact", "ns/p in grid", "ns/p outside", "sum/all", "away %"),
        rows, ("", "", "d", "d", "d", "d", ".1f", ".1f", ".2f", ".1f", ".2f", ".2f", ".2f",
               ".1f"))
    print("call: the pass on no particle (launch overhead, subtracted from the per-particle "
          "figures); groups smaller than --min-group are tiled to it; sum/all = sum of "
          "n_group x ns/p group over the measured net time of all; away % = share of that "
          "sum spent on the particles not in contact")
    print("\nper step over all particles: contact pass, structure loads (faces, panels) and "
          "support reaction vs a full symmetric step")
    rows = []
    for r in res:
        per = r["all"] + r["loads"] + r["reaction"]
        rows.append((r["case"], r["kind"], r["N"], r["touching"],
                     1e3 * r["all"], 1e3 * r["loads"], 1e3 * r["reaction"],
                     1e9 * per / r["N"], 1e6 * per / max(r["n_contact"], 1),
                     1e3 * r["step"] if r["step"] else float("nan"),
                     100.0 * per / r["step"] if r["step"] else float("nan")))
    common.print_table(("case", "kind", "N", "with force", "contact ms", "loads ms",
                        "reaction ms", "ns/p total", "us/p in contact", "step ms",
                        "share of step %"),
                       rows, ("", "", "d", "d", ".3f", ".3f", ".3f", ".2f", ".2f", ".2f",
                              ".1f"))
    print("step: solver.step of the case as built (t = 0, ice not advanced; its N may differ)")


if __name__ == "__main__":
    main()
