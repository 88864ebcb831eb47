"""Write the built-in bow's hull (src/iceload/config/cases/bow.stl): the fore body of a
ship-like hull, pointing to -x, as the convex hull of its stem, shoulders and aft section.

Waterline entrance half-angle atan(B / 2 / L_e) = 26.6 deg (B = 2 m beam, L_e = 2 m entrance
at the keel), stem raked 60 deg from the horizontal (the top further forward, so level ice
meeting the stem is pushed down), 3 m deep from z = -1.5 to +1.5 m, a 2 m parallel body behind
the shoulders. Run: python scripts/make_bow_mesh.py
"""
from pathlib import Path

import numpy as np
import trimesh

BEAM, ENTRANCE, PARALLEL = 2.0, 2.0, 2.0
Z_LO, Z_HI = -1.5, 1.5
STEM_RAKE = np.radians(60.0)          # from the horizontal


def bow_points() -> np.ndarray:
    rake = (Z_HI - Z_LO) / np.tan(STEM_RAKE)
    half = 0.5 * BEAM
    pts = []
    for z in (Z_LO, Z_HI):
        tip = -ENTRANCE - (z - Z_LO) / (Z_HI - Z_LO) * rake
        pts += [(tip, 0.0, z), (0.0, half, z), (0.0, -half, z),
                (PARALLEL, half, z), (PARALLEL, -half, z)]
    return np.array(pts)


def main():
    hull = trimesh.convex.convex_hull(bow_points())
    assert hull.is_watertight and hull.is_winding_consistent and hull.volume > 0
    out = Path(__file__).resolve().parents[1] / "src" / "iceload" / "config" / "cases" / "bow.stl"
    hull.export(out)
    print(f"{out.name}: {len(hull.faces)} faces, volume {hull.volume:.3f} m^3, bounds "
          f"{hull.bounds.round(3).tolist()}")


if __name__ == "__main__":
    main()
