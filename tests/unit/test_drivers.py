"""The SPH pass drivers (sph/drivers.py): the generated module is what the template makes of
the declarations, a declaration that names what no one gives is refused with the name, and a
generated pass computes what its pure functions say, by hand."""
from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest
from numba import njit

from iceload.sph import drivers, passes


def test_the_generated_passes_are_current():
    """Each module of sph/generated/ is generate() of its declarations (passes.MODULES), and
    there is no other: after a change to a declaration or to a function's parameters,
    ``python -m iceload.sph.passes`` writes them again."""
    for name, specs in passes.MODULES.items():
        assert drivers.generated_path(name).read_text() == drivers.generate(specs), name
    written = {p.stem for p in drivers.GENERATED.glob("*.py")} - {"__init__"}
    assert written == set(passes.MODULES)


@njit(cache=False, inline="always")
def _count_pair(j, w):
    """Increments of a weighted count and of the largest weight."""
    return 1.0, w[j]


@njit(cache=False, inline="always")
def _take(i, w):
    wi = w[i]
    return wi


@njit(cache=False, inline="always")
def _largest(j, w):
    wj = w[j]
    return wj


@njit(cache=False, inline="always")
def _store(i, acc, out):
    out[i, 0] = acc[0]
    out[i, 1] = acc[1]
    out[i, 2] = acc[2]


def _demo_passes():
    return (drivers.Pass(
        name="demo_pass", doc="test", args=("w", "pairs", "out"), count="w.shape[0]",
        start=(_take,),
        sweeps=(drivers.Sweep(_count_pair, ("count", "total")),
                drivers.Sweep(_largest, ("wi",), op="max", init=None, when="count > 1.0")),
        groups={"acc": ("count", "total", "wi")}, finish=(_store,)),)


def _compiled(declarations, tmp_path, name):
    """The module the template generates from ``declarations`` (functions of this file)."""
    src = drivers.generate(declarations).replace(f"from {__name__} import",
                                                 "from test_drivers_functions import")
    (tmp_path / f"{name}.py").write_text(src.replace("cache=True", "cache=False"))
    sys.modules["test_drivers_functions"] = sys.modules[__name__]
    spec = importlib.util.spec_from_file_location(name, tmp_path / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_generated_pass_sums_and_maxes_over_the_list(tmp_path):
    """A small pass generated into a module of its own and compiled: per particle the number
    of pairs, the sum of the neighbours' weights, and the largest weight over itself and its
    neighbours where it has more than one pair (else its own), computed by hand."""
    mod = _compiled(_demo_passes(), tmp_path, "demo_generated")
    from iceload.records import Pairs
    w = np.array([0.5, 2.0, 1.0, 3.0])
    lists = [[1, 2], [0], [], [0, 1, 2]]
    offsets = np.array([0, 2, 3, 3], dtype=np.int64)
    j = np.array([1, 2, 0, 0, 1, 2], dtype=np.int64)
    n = np.array([2, 1, 0, 3], dtype=np.int64)
    out = np.zeros((4, 3))
    mod.demo_pass(w, Pairs(offsets, j, n), out)
    for i, nbrs in enumerate(lists):
        assert out[i, 0] == len(nbrs)
        assert out[i, 1] == sum(w[k] for k in nbrs)
        assert out[i, 2] == (max([w[i]] + [w[k] for k in nbrs]) if len(nbrs) > 1 else w[i])


@njit(cache=False, inline="always")
def _hat_pair(i, j, x, h):
    """A 1D hat kernel at the pair's mean smoothing length, (h_i + h_j) / 2."""
    hij = 0.5 * (h[i] + h[j])
    return max(0.0, 1.0 - abs(x[i] - x[j]) / hij) / hij


@njit(cache=False, inline="always")
def _store_sum(i, total, out):
    out[i] = total


def test_a_smoothing_length_per_particle_changes_the_pair_function_not_the_driver(tmp_path):
    """Variable resolution: h from an array, read at i and j by the pair function; the
    template and the neighbour list are the same. Against the sum by hand."""
    decl = (drivers.Pass(name="variable_h_pass", doc="test", args=("x", "h", "pairs", "out"),
                         sweeps=(drivers.Sweep(_hat_pair, ("total",)),),
                         finish=(_store_sum,)),)
    mod = _compiled(decl, tmp_path, "variable_h_generated")
    from iceload.records import Pairs
    x = np.array([0.0, 0.3, 0.5, 1.4])
    h = np.array([0.4, 0.4, 0.8, 1.6])
    lists = [[1, 2], [0, 2], [0, 1, 3], [2]]
    n = np.array([len(nb) for nb in lists], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(n)[:-1]]).astype(np.int64)
    j = np.array([k for nb in lists for k in nb], dtype=np.int64)
    out = np.zeros(4)
    mod.variable_h_pass(x, h, Pairs(offsets, j, n), out)
    for i, nbrs in enumerate(lists):
        hand = sum(max(0.0, 1.0 - abs(x[i] - x[k]) / (0.5 * (h[i] + h[k])))
                   / (0.5 * (h[i] + h[k])) for k in nbrs)
        assert out[i] == pytest.approx(hand, rel=1e-14)


def test_a_name_nothing_gives_is_refused_with_its_name():
    @njit(inline="always")
    def needs_speed(j, w, speed):
        return w[j] * speed

    bad = drivers.Pass(name="bad_pass", doc="", args=("w", "pairs"), count="w.shape[0]",
                       sweeps=(drivers.Sweep(needs_speed, ("s",)),))
    with pytest.raises(drivers.DriverError, match="speed"):
        drivers.generate((bad,))


def test_a_pair_returning_the_wrong_number_of_values_is_refused():
    wrong = drivers.Pass(name="wrong_pass", doc="", args=("w", "pairs"), count="w.shape[0]",
                         sweeps=(drivers.Sweep(_count_pair, ("only_one",)),))
    with pytest.raises(drivers.DriverError, match="returns 2 values for 1"):
        drivers.generate((wrong,))



def test_two_functions_of_one_name_are_refused():
    """The generated module imports every function by its name: two of one name from two
    modules would leave one pass calling the other's."""
    from iceload.sph.physics import mls_pairs

    def value_constants(h, kind, dim):          # the name of mls_pairs.value_constants
        inv_h = 1.0 / h
        return inv_h

    passes_ = [drivers.Pass(name=f"p{k}", doc="", args=("h", "kind", "dim"), count="1",
                            setup=fn)
               for k, fn in enumerate((mls_pairs.value_constants, value_constants))]
    assert drivers.generate(passes_[:1])
    with pytest.raises(drivers.DriverError, match="two functions named value_constants"):
        drivers.generate(passes_)
