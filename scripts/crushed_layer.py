"""Where the crushed ice of a finished run is: in the sheet's plane and at the structure, or not.

Reads the particle frames (`vtk/particles_*.vtu`) of one run folder and prints, per frame:
the failed (crushed) particles, the share of them inside the sheet's plane (|z| within half
the thickness plus one spacing of the sheet's mid-plane in the first frame), their
out-of-plane speed |v_z| (median, 95th and 99th percentile, largest), the particles touching
the structure and the share of those that are crushed and that lie in the sheet's plane;
and, for a column (``structure.shape = "cylinder"``, its axis at x = y = 0), the thickness
of the crushed layer in front of it: the mean distance from the column's surface of the five
nearest intact particles of the sheet's plane within half a radius of the drift axis
(``intact front``, m and in particle spacings). A layer whose thickness scales with the
spacing is a numerical length, not a physical one (docs/crushing.md).

The summary's `max_out_of_plane_speed` is the largest |v_z| of any ice particle after the
start-up window; in the study's cases (no water) it is reached by loose rubble falling
freely below the sheet (g t), which this table tells apart from ice squirting out of the
contact.

    python scripts/crushed_layer.py RUN_DIR [--every 4]
"""
from __future__ import annotations

import argparse
import glob
import os
import sys
import tomllib

import meshio
import numpy as np


def frame_stats(path: str, mid: float, half_band: float, radius: float | None = None) -> dict:
    m = meshio.read(path)
    z = m.points[:, 2] - mid
    vz = np.abs(m.point_data["velocity"][:, 2])
    failed = m.point_data["failed"] > 0
    touching = np.linalg.norm(m.point_data["contact_force"], axis=1) > 0.0
    in_plane = np.abs(z) <= half_band
    row = dict(frame=os.path.basename(path), failed=int(failed.sum()),
               failed_in_plane=float(in_plane[failed].mean()) if failed.any() else float("nan"),
               touching=int(touching.sum()),
               touching_crushed=float(failed[touching].mean()) if touching.any() else float("nan"),
               touching_in_plane=float(in_plane[touching].mean()) if touching.any()
               else float("nan"))
    q = np.percentile(vz[failed], [50, 95, 99, 100]) if failed.any() else [float("nan")] * 4
    row.update(vz_p50=q[0], vz_p95=q[1], vz_p99=q[2], vz_max=q[3])
    front = float("nan")
    if radius:
        p = m.points
        ahead = ~failed & in_plane & (np.abs(p[:, 1]) < 0.5 * radius)
        gap = np.sort(np.hypot(p[ahead, 0], p[ahead, 1]) - radius)
        if len(gap):
            front = float(gap[:5].mean())
    row["intact_front"] = front
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--every", type=int, default=4, help="every n-th frame (the last always)")
    args = ap.parse_args(argv)
    frames = sorted(glob.glob(os.path.join(args.run_dir, "vtk", "particles_*.vtu")))
    case_file = os.path.join(args.run_dir, "case.toml")
    if not frames or not os.path.exists(case_file):
        print(f"error: {args.run_dir} holds no run (case.toml and vtk/particles_*.vtu)",
              file=sys.stderr)
        return 2
    with open(case_file, "rb") as fh:
        case = tomllib.load(fh)
    ice = case["ice"]
    st = case.get("structure", {})
    radius = 0.5 * st["diameter"] if st.get("shape") == "cylinder" and case.get(
        "case", {}).get("dimension", 3) == 3 else None
    half_band = 0.5 * ice["thickness"] + ice["spacing"]
    mid = float(np.median(meshio.read(frames[0]).points[:, 2]))
    picked = frames[args.every - 1::args.every] if args.every > 1 else frames
    if frames[-1] not in picked:
        picked.append(frames[-1])
    print(f"{args.run_dir}: in plane = |z - {mid:.3f}| <= {half_band:g} m")
    print(f"{'frame':22s} {'failed':>6s} {'in plane':>8s} {'|vz| p50':>8s} {'p95':>6s} "
          f"{'p99':>6s} {'max':>6s} {'touching':>8s} {'crushed':>7s} {'in plane':>8s} "
          f"{'intact front':>12s} {'/ spacing':>9s}")
    for f in picked:
        r = frame_stats(f, mid, half_band, radius)
        print(f"{r['frame']:22s} {r['failed']:6d} {r['failed_in_plane']:8.1%} {r['vz_p50']:8.2f} "
              f"{r['vz_p95']:6.2f} {r['vz_p99']:6.2f} {r['vz_max']:6.2f} {r['touching']:8d} "
              f"{r['touching_crushed']:7.1%} {r['touching_in_plane']:8.1%} "
              f"{r['intact_front']:10.3f} m {r['intact_front'] / ice['spacing']:9.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
