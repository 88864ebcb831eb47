"""The support list (sph/support.py) against a brute-force pair search at every step.

What must hold whenever ``update`` returns: every pair (i, j), neither skipped, closer than the
support less the tie band holds j in i's list, and no pair in the list is farther than the
support plus the inner skin. Checked on a cubic lattice with 2h = 3 dx, where a whole shell of
pairs sits exactly at the support and is set apart, while the lattice is then strained so that
the shell comes inside.
"""
import numpy as np
from scipy.spatial import cKDTree

from iceload.neighbors.verlet import VerletSearch
from iceload.sph.support import SUPPORT_SKIN, SUPPORT_TIE, SupportList


def lattice(n, dx):
    g = np.arange(n) * dx
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)


def listed_pairs(pair_j, pair_n, offsets):
    out = set()
    for i in range(len(pair_n)):
        for j in pair_j[offsets[i]:offsets[i] + pair_n[i]]:
            out.add((i, int(j)))
    return out


def brute_pairs(x, radius, skip):
    pairs = cKDTree(x).query_pairs(radius, output_type="ndarray")
    d = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    pairs = pairs[(d < radius) & ~skip[pairs[:, 0]] & ~skip[pairs[:, 1]]]
    return {(int(i), int(j)) for i, j in pairs} | {(int(j), int(i)) for i, j in pairs}


def check(slist, x, nlist, skip, support, h):
    pair_j, pair_n = slist.update(x, nlist, skip.astype(np.uint8))
    got = listed_pairs(pair_j, pair_n, nlist.offsets)
    need = brute_pairs(x, support * (1.0 - SUPPORT_TIE), skip)
    allowed = brute_pairs(x, support + SUPPORT_SKIN * h, skip)
    assert need <= got, f"{len(need - got)} pairs inside the support missing"
    assert got <= allowed, f"{len(got - allowed)} pairs beyond support + skin listed"
    return got


def test_support_list_is_complete_while_a_lattice_shell_at_the_support_comes_inside():
    dx, h = 0.1, 0.15                     # 2h = 3 dx: a shell of 30 neighbours at r = 2h
    support = 2.0 * h
    x0 = lattice(9, dx)
    skip = np.zeros(len(x0), dtype=bool)
    search = VerletSearch(support, 0.2 * h)
    x = x0.copy()
    nlist = search.allocate(x)
    slist = SupportList(len(x), support, h)
    got = check(slist, x, nlist, skip, support, h)
    # The shell at exactly 2h is set apart, not listed: an interior particle has 92 neighbours.
    centre = int(np.argmin(np.linalg.norm(x - x.mean(axis=0), axis=1)))
    assert sum(1 for i, _ in got if i == centre) == 92
    assert slist.tie_n[centre] == 30
    # A rigid translation keeps the shell out and the list as built.
    builds = slist.builds
    x = x0 + np.array([0.3 * SUPPORT_SKIN * h, 0.0, 0.0])
    check(slist, x, nlist, skip, support, h)
    assert slist.builds == builds
    # A small uniform compression (far below the skin) brings the shell inside the support.
    for strain in (1e-7, 1e-6, 1e-5):
        x = x0 * (1.0 - strain)
        nlist = search.update(x, nlist)
        got = check(slist, x, nlist, skip, support, h)
    assert sum(1 for i, _ in got if i == centre) == 122
    assert slist.builds > builds


def test_support_list_on_random_motion_and_a_changing_skip_mask():
    rng = np.random.default_rng(3)
    dx, h = 0.1, 0.12
    support = 2.0 * h
    x = lattice(8, dx) + rng.normal(scale=0.05 * dx, size=(512, 3))
    skip = np.zeros(len(x), dtype=bool)
    search = VerletSearch(support, 0.2 * h)
    nlist = search.allocate(x)
    slist = SupportList(len(x), support, h)
    for step in range(40):
        x = x + rng.normal(scale=0.004 * h, size=x.shape)
        if step == 20:
            skip[rng.choice(len(x), 25, replace=False)] = True
        nlist = search.update(x, nlist)
        check(slist, x, nlist, skip, support, h)
