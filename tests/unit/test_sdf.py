"""Signed-distance grid of the built shapes against analytic distances."""
import math

import numpy as np
import pytest
import trimesh

import iceload
from iceload.geometry.sdf import build_sdf, closest_point_triangle, nearest_face, sample
from iceload.geometry.shapes import build_structure, front_x

DX = 0.125            # particle spacing the tolerances refer to


def _grid(shape, lo=(-2.2, -2.2, -1.2), hi=(2.2, 2.2, 1.2), band=0.45, **ov):
    case = iceload.load_case("demo", {"structure.shape": shape, **ov})
    geom = build_structure(case.structure)
    return case, geom, build_sdf(geom.components, lo, hi, DX / 4, band)


def _query(sdf, pts):
    out = np.array([sample(sdf.origin, sdf.spacing, sdf.distance, sdf.gradient, sdf.face, *p)[:4]
                    for p in pts])
    return out[:, 0], out[:, 1:4]


def test_cylinder_distance_and_normal():
    case, geom, sdf = _grid("cylinder")
    rng = np.random.default_rng(3)
    r = rng.uniform(0.75, 1.3, 3000)
    phi = rng.uniform(0, 2 * np.pi, 3000)
    z = rng.uniform(-1.0, 1.0, 3000)
    pts = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    d, n = _query(sdf, pts)
    assert np.abs(d - (r - 1.0)).max() < 0.02 * DX
    assert np.abs(n - np.stack([np.cos(phi), np.sin(phi), 0 * phi], 1)).max() < 0.02


def test_face_only_grid_of_the_exact_column():
    """The smooth column's distance is analytic; its face-only grid must give the same face map
    as the full grid, and at a point next to the wall a face whose facet spans the point's
    angle (to within the node spacing)."""
    case, geom, full = _grid("cylinder")
    lo, hi = full.origin, full.origin + full.spacing * (np.array(full.shape) - 1)
    only = build_sdf(geom.components, lo, hi, DX / 4, 0.45, face_only=True)
    assert only.distance.size == 0 and only.gradient.size == 0
    assert only.shape == full.shape
    assert np.array_equal(only.face, full.face)
    rng = np.random.default_rng(5)
    r = rng.uniform(1.0, 1.05, 2000)
    phi = rng.uniform(-np.pi, np.pi, 2000)
    z = rng.uniform(-1.0, 1.0, 2000)
    mesh = geom.merged()
    centre = mesh.triangles_center
    for ri, pi, zi in zip(r, phi, z):
        p = (ri * math.cos(pi), ri * math.sin(pi), zi)
        f = nearest_face(only.origin, only.spacing, only.face, *p)
        assert f == sample(full.origin, full.spacing, full.distance, full.gradient, full.face,
                           *p)[4]
        off = math.remainder(math.atan2(centre[f, 1], centre[f, 0]) - pi, 2 * math.pi)
        assert abs(off) < 2 * math.pi / 256 + math.sqrt(3) * DX / 4
    assert nearest_face(only.origin, only.spacing, only.face, 5.0, 0.0, 0.0) == -1


def test_ring_cone_face_distance():
    """Points in front of the upper 45 deg face of the knife-edge collar (outer radius 1.5):
    the exact distance to the cone is that to the line through (1.5, 0) in the (rho, z) plane."""
    case, geom, sdf = _grid("ring")
    rng = np.random.default_rng(4)
    rho = rng.uniform(1.05, 1.4, 3000)
    along = rng.uniform(0.02, 0.3, 3000)            # distance off the face, outward
    phi = rng.uniform(0, 2 * np.pi, 3000)
    a = math.radians(45.0)
    # face point at radius rho: z_face = (1.5 - rho) tan a; outward normal (sin a, cos a)
    z = (1.5 - rho) * math.tan(a)
    pr = rho + along * math.sin(a)
    pz = z + along * math.cos(a)
    # in front of the face, and nearer to it than to the column wall (r = 1) above the collar
    keep = (pz < (1.5 - 0.9) * math.tan(a)) & (along < pr - 1.0 - 0.01)
    pts = np.stack([pr * np.cos(phi), pr * np.sin(phi), pz], 1)[keep]
    d, n = _query(sdf, pts)
    assert np.abs(d - along[keep]).max() < 0.05 * DX
    exp_n = np.stack([math.sin(a) * np.cos(phi), math.sin(a) * np.sin(phi),
                      math.cos(a) + 0 * phi], 1)[keep]
    # the normal is interpolated between nodes: away (2 cells) from the medial surface between
    # the cone face and the column wall it is the face normal
    clear = (along < pr - 1.0 - 0.07)[keep]
    assert np.abs(n - exp_n)[clear].max() < 0.05


def test_sign_inside_outside_box():
    """Pseudo-normal signs on a box (edges and corners included) against the box's exact SDF."""
    box = trimesh.creation.box(extents=(1.0, 0.6, 0.4))
    sdf = build_sdf([box], (-0.8, -0.6, -0.5), (0.8, 0.6, 0.5), 0.02, 0.15)
    rng = np.random.default_rng(5)
    pts = rng.uniform((-0.7, -0.5, -0.4), (0.7, 0.5, 0.4), (4000, 3))
    q = np.abs(pts) - np.array([0.5, 0.3, 0.2])
    exact = np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    d, _ = _query(sdf, pts)
    near = np.abs(exact) < 0.1
    # trilinear interpolation of the kinked SDF near edges: error below a grid cell
    assert np.abs(d[near] - exact[near]).max() < 0.02
    assert (np.sign(d[np.abs(exact) > 0.03]) == np.sign(exact[np.abs(exact) > 0.03])).all()


def test_closest_point_regions():
    tri = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.0, 1, 0]])
    q = closest_point_triangle(0.2, 0.2, 0.5, tri)
    assert q[:3] == pytest.approx((0.2, 0.2, 0.0)) and q[3] == 0          # face
    q = closest_point_triangle(-1.0, -1.0, 0.0, tri)
    assert q[:3] == pytest.approx((0.0, 0.0, 0.0))                        # vertex a
    q = closest_point_triangle(1.0, 1.0, 0.0, tri)
    assert q[:3] == pytest.approx((0.5, 0.5, 0.0))                        # hypotenuse


@pytest.mark.parametrize("shape", ["cylinder", "pyramids", "ring"])
def test_built_shapes_are_closed_and_reach_the_ice(shape):
    case = iceload.load_case("demo", {"structure.shape": shape})
    geom = build_structure(case.structure)
    for m in geom.components:
        assert m.is_watertight and m.volume > 0
    expected = {"cylinder": -1.0, "pyramids": -1.5, "ring": -1.5}[shape]
    assert front_x(geom, -0.25, 0.25, 2.0) == pytest.approx(expected, abs=1e-3)


@pytest.mark.parametrize("shape", ("ring", "pyramids"))
def test_structure_grid_covers_where_the_drifting_ice_goes(shape):
    """The built model's grid must reach the column and add-on surfaces that the ice drifts
    onto during the run, not only those near its initial front: points on the column at
    |y| = 0.9 m (x = -0.44 m) and behind it are found at their analytic distance."""
    from iceload.contact.loops import signed_distances
    from iceload.model.builder import build
    case = iceload.load_case("demo", {"structure.shape": shape, "time.end": 1.0})
    model, state, control, structure = build(case)
    assert state.position[:, 0].max() < -0.9          # the ice starts in front of the column
    phi = np.linspace(-0.6 * np.pi, 0.6 * np.pi, 41)
    r = 1.05                                           # just outside the column (radius 1)
    z = -1.0                                           # below the add-ons, on the bare column
    pts = np.stack([-r * np.cos(phi), r * np.sin(phi), np.full_like(phi, z)], axis=1)
    d = signed_distances(structure, pts)
    assert np.all(np.isfinite(d))
    np.testing.assert_allclose(d, r - 1.0, atol=0.05 * DX)
