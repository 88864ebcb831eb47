"""Verlet/cell-list neighbor search against O(N^2) brute force."""
from __future__ import annotations

import numpy as np
import pytest

from iceload.neighbors import NeighborList, VerletSearch, brute_force_pairs, build_csr


def csr_pairs(offsets, indices):
    pairs = set()
    for i in range(len(offsets) - 1):
        for j in indices[offsets[i]:offsets[i + 1]]:
            pairs.add((i, int(j)))
    return pairs


def exact_pairs(x, radius):
    """Independent reference: squared distances, strict inequality, i != j."""
    d = x[:, None, :] - x[None, :, :]
    d2 = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]
    i, j = np.nonzero(d2 < radius * radius)
    return {(int(a), int(b)) for a, b in zip(i, j) if a != b}


def check_csr(x, radius):
    offsets, indices = build_csr(x, radius)
    n = x.shape[0]
    assert offsets.shape == (n + 1,)
    assert offsets[0] == 0
    assert np.all(np.diff(offsets) >= 0)
    assert offsets[-1] == len(indices)
    pairs = csr_pairs(offsets, indices)
    # no duplicate entries and no self pairs
    assert len(pairs) == len(indices)
    assert all(i != j for i, j in pairs)
    ref = brute_force_pairs(x, radius)
    assert pairs == ref
    assert len(indices) == len(ref)
    return offsets, indices


def cloud(rng, n, dim, extent=1.0):
    x = rng.uniform(0.0, extent, size=(n, 3))
    if dim == 2:
        x[:, 2] = 0.0
    return x


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("n", (1, 2, 17, 150, 600))
@pytest.mark.parametrize("radius", (0.03, 0.11, 0.35, 2.0))
def test_random_cloud_matches_brute_force(dim, n, radius):
    rng = np.random.default_rng(1000 * dim + n)
    x = cloud(rng, n, dim) - 0.37  # negative coordinates too
    check_csr(x, radius)


@pytest.mark.parametrize("dim", (2, 3))
def test_clustered_points_match_brute_force(dim):
    rng = np.random.default_rng(5 + dim)
    centres = rng.uniform(-1.0, 1.0, size=(6, 3))
    parts = [c + rng.normal(scale=s, size=(80, 3)) for c, s in
             zip(centres, (1e-3, 0.01, 0.03, 0.1, 0.2, 0.3))]
    x = np.concatenate(parts + [rng.uniform(-1.5, 1.5, size=(40, 3))])
    if dim == 2:
        x[:, 2] = 1.25  # a plane not at z = 0
    for radius in (0.03, 0.08, 0.3, 1.0):
        check_csr(x, radius)


def test_coincident_points_are_all_neighbors():
    x = np.tile(np.array([[0.3, -0.2, 7.0]]), (9, 1))
    offsets, indices = check_csr(x, 0.1)
    assert offsets[-1] == 9 * 8


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("factor", (1.0, 0.5, 2.0))
def test_points_exactly_on_cell_boundaries(dim, factor):
    """Lattice with spacing = radius * factor (dyadic numbers, so distances are exact):
    points sit exactly on cell faces and pairs at exactly the radius must be excluded."""
    radius = 0.25
    s = radius * factor
    k = np.arange(7)
    if dim == 2:
        X, Y = np.meshgrid(k * s, k * s, indexing="ij")
        x = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    else:
        X, Y, Z = np.meshgrid(k * s, k * s, k[:4] * s, indexing="ij")
        x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    offsets, indices = check_csr(x, radius)
    ref = exact_pairs(x, radius)
    assert csr_pairs(offsets, indices) == ref
    if factor == 1.0:
        assert offsets[-1] == 0       # every distance >= radius
    if factor == 0.5:
        # neighbors at distance s (axis) and sqrt(2) s, sqrt(3) s < 2 s = radius
        interior = np.all((x > s * 1.5) & (x < s * 4.5), axis=1) if dim == 3 else \
            np.all((x[:, :2] > s * 1.5) & (x[:, :2] < s * 4.5), axis=1)
        expected = 26 if dim == 3 else 8
        counts = np.diff(offsets)
        z_ok = (x[:, 2] > 0.5 * s) & (x[:, 2] < 2.5 * s) if dim == 3 else True
        assert np.all(counts[interior & z_ok] == expected)


def test_non_dyadic_lattice_matches_squared_distance_reference():
    radius = 0.1
    k = np.arange(12)
    X, Y, Z = np.meshgrid(k * 0.1, k * 0.1 + 0.3, k[:5] * 0.1 - 0.7, indexing="ij")
    x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    for r in (radius, 1.5 * radius, 0.1 * np.sqrt(2.0)):
        offsets, indices = build_csr(x, r)
        assert offsets[-1] == len(indices)
        assert csr_pairs(offsets, indices) == exact_pairs(x, r)


def test_empty_point_set():
    x = np.zeros((0, 3))
    offsets, indices = build_csr(x, 0.5)
    assert offsets.tolist() == [0]
    assert len(indices) == 0


def test_allocate_fields_and_exact_capacity():
    rng = np.random.default_rng(3)
    x = cloud(rng, 400, 3)
    search = VerletSearch(support=0.1, skin=0.02)
    assert search.radius == pytest.approx(0.12)
    nl = search.allocate(x)
    assert isinstance(nl, NeighborList)
    assert nl.radius == pytest.approx(0.12)
    assert nl.skin == pytest.approx(0.02)
    assert nl.builds == 1
    assert nl.offsets.shape == (401,)
    ref = brute_force_pairs(x, 0.12)
    assert nl.offsets[-1] == len(nl.indices) == len(ref) == nl.num_pairs
    assert csr_pairs(nl.offsets, nl.indices) == ref
    for i in (0, 17, 399):
        assert set(nl.neighbors_of(i).tolist()) == {j for (a, j) in ref if a == i}
    # the reference position is a copy
    np.testing.assert_array_equal(nl.reference_position, x)
    x[0] += 1.0
    assert not np.array_equal(nl.reference_position[0], x[0])


def test_symmetric_pairs():
    rng = np.random.default_rng(11)
    x = cloud(rng, 300, 3)
    nl = VerletSearch(0.08, 0.01).allocate(x)
    pairs = csr_pairs(nl.offsets, nl.indices)
    assert pairs == {(j, i) for (i, j) in pairs}


def test_invalid_arguments():
    with pytest.raises(ValueError):
        VerletSearch(0.0, 0.1)
    with pytest.raises(ValueError):
        VerletSearch(0.1, -0.1)


def test_needs_rebuild_threshold_is_half_skin():
    rng = np.random.default_rng(4)
    x = cloud(rng, 100, 3)
    search = VerletSearch(0.1, 0.04)
    nl = search.allocate(x)
    assert not search.needs_rebuild(x, nl)
    y = x.copy()
    y[37, 1] = x[37, 1] + 0.0199      # just below skin/2 = 0.02
    assert not search.needs_rebuild(y, nl)
    y[37, 1] = x[37, 1] + 0.0201
    assert search.needs_rebuild(y, nl)
    # a diagonal move: |d| = sqrt(3) * 0.0116 = 0.0201 > skin/2 although each component is less
    y = x.copy()
    y[5] += 0.0116
    assert search.needs_rebuild(y, nl)


@pytest.mark.parametrize("dim", (2, 3))
def test_update_without_rebuild_keeps_all_support_pairs(dim):
    rng = np.random.default_rng(20 + dim)
    support, skin = 0.1, 0.03
    x = cloud(rng, 500, dim)
    search = VerletSearch(support, skin)
    nl = search.allocate(x)
    offsets0 = nl.offsets.copy()
    indices0 = nl.indices.copy()
    for _ in range(5):
        d = rng.normal(size=x.shape)
        if dim == 2:
            d[:, 2] = 0.0
        d /= np.linalg.norm(d, axis=1)[:, None]
        y = x + d * rng.uniform(0.0, 0.499 * skin, size=(len(x), 1))
        out = search.update(y, nl)
        assert out is nl
        assert nl.builds == 1                       # no rebuild
        np.testing.assert_array_equal(nl.offsets, offsets0)
        np.testing.assert_array_equal(nl.indices, indices0)
        np.testing.assert_array_equal(nl.reference_position, x)
        listed = csr_pairs(nl.offsets, nl.indices)
        needed = brute_force_pairs(y, support)
        assert needed <= listed                     # nothing closer than the support missing
    # the worst case: two particles approaching head-on by (almost) skin/2 each
    a = np.array([[0.0, 0.0, 0.0], [support + skin * 0.999, 0.0, 0.0]])
    nl2 = search.allocate(a)
    assert nl2.num_pairs == 2
    b = a + np.array([[0.4999 * skin, 0, 0], [-0.4999 * skin, 0, 0]])
    search.update(b, nl2)
    assert nl2.builds == 1
    assert brute_force_pairs(b, support) <= csr_pairs(nl2.offsets, nl2.indices)


@pytest.mark.parametrize("dim", (2, 3))
def test_update_rebuilds_after_large_moves(dim):
    rng = np.random.default_rng(30 + dim)
    support, skin = 0.1, 0.02
    x = cloud(rng, 400, dim)
    search = VerletSearch(support, skin)
    nl = search.allocate(x)
    y = x + rng.uniform(-0.05, 0.05, size=x.shape) * (np.array([1, 1, dim == 3]))
    assert np.linalg.norm(y - x, axis=1).max() > 0.5 * skin
    search.update(y, nl)
    assert nl.builds == 2
    np.testing.assert_array_equal(nl.reference_position, y)
    ref = brute_force_pairs(y, support + skin)
    assert nl.offsets[-1] == len(nl.indices) == len(ref)
    assert csr_pairs(nl.offsets, nl.indices) == ref
    # a second update at the same positions does nothing
    search.update(y, nl)
    assert nl.builds == 2
    # moving a single particle past skin/2 triggers another rebuild
    z = y.copy()
    z[0, 0] += 0.6 * skin
    search.update(z, nl)
    assert nl.builds == 3
    assert csr_pairs(nl.offsets, nl.indices) == brute_force_pairs(z, support + skin)


def test_far_flung_particle_keeps_memory_bounded():
    """One particle 1 km away would need ~1e13 cells of the search radius; the cell list
    enlarges its cells instead (O(N) memory) and the pairs stay exact."""
    rng = np.random.default_rng(7)
    x = rng.uniform(0.0, 1.0, (400, 3))
    x[0] = [1000.0, -1000.0, 500.0]
    check_csr(x, 0.05)
