"""The kernel data contract (iceload.records): the Numba behaviour the passes rely on, and every
pass writing all of its outputs through the records it is given."""
import numpy as np
from numba import njit, prange

from iceload.constitutive.ice import advance_particle_stress
from iceload.records import IceFields, Law, Work, Pairs


@njit(parallel=True, cache=True)
def _unpacked_store(rec, out_value):
    a = rec.offsets
    for i in prange(a.shape[0]):
        a[i] = out_value


@njit(parallel=True, cache=True)
def _stress_in_prange(ice, L, law, work):
    for i in prange(ice.sigma.shape[0]):
        advance_particle_stress(i, ice, L[i], 1e-3, 1.0, law, work)


def test_a_store_through_a_local_unpacked_before_prange_lands():
    rec = Pairs(np.zeros(64, dtype=np.int64), np.zeros(1), np.zeros(1))
    _unpacked_store(rec, 7)
    assert (rec.offsets == 7).all()


def test_advance_particle_stress_called_in_prange_writes_every_record_field():
    """A yielding strain rate inside a prange loop: stress, plastic strain, works and the
    volumetric strain all land in the caller's arrays (the store that Numba's parallel
    transform would drop were the call inlined; records.py)."""
    from iceload.constitutive.failure import KEEP
    from iceload.constitutive.materials import IceMaterial
    from iceload.config.loader import load_case
    case = load_case("demo", {"ice.failure.max_principal_stress": 1e30,
                              "ice.failure.max_shear_stress": 1e30})
    mat = IceMaterial.from_config(case.ice.material, case.ice.failure).pack()
    n = 40
    ice = IceFields(np.zeros((n, 3, 3)), np.zeros(n), np.zeros((n, 2)),
                    np.zeros(n, dtype=np.uint8), np.zeros(n, dtype=np.uint8))
    work = Work(np.zeros(n), np.zeros(n), np.zeros(n))
    L = np.zeros((n, 3, 3))
    L[:, 0, 0] = -1.0          # 1e-3 strain in one step: far beyond the yield strain
    _stress_in_prange(ice, L, Law(mat[None, :], np.zeros(n, np.uint8), KEEP), work)
    assert (ice.sigma[:, 0, 0] < 0.0).all()
    assert (ice.eps_p > 0.0).all()
    assert (work.plastic > 0.0).all() and (work.stress > 0.0).all()
    np.testing.assert_allclose(ice.crush[:, 1], -1e-3)


@njit(parallel=True, cache=True)
def _two_outputs(pts, out):
    x = pts.x
    a = out.acc
    b = out.power
    for i in prange(x.shape[0]):
        a[i, 0] = 2.0 * x[i, 0]
        b[i] = 3.0


def test_one_field_per_statement_unpack_lands_every_store():
    """The pattern every pass uses (records.py): fields unpacked one per statement before the
    prange loop; every store through them lands."""
    from iceload.records import Particles, Rates
    n = 50
    x = np.ones((n, 3))
    pts = Particles(x, x, np.ones(n), np.ones(n), np.ones(n), np.zeros(n, dtype=np.uint8))
    out = Rates(np.zeros((n, 3)), np.zeros(n))
    _two_outputs(pts, out)
    assert (out.acc[:, 0] == 2.0).all() and (out.power == 3.0).all()
