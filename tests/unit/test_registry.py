"""The method registry: every list of methods comes from it, and a new formulation is one
module plus one entry (the toy standard SPH of toy_standard_sph.py, registered here, run
through the public API and checked by the verification suite's own patch and momentum
checks)."""
import pytest

import iceload
from iceload.config.methods import (LABELS, METHOD_NAMES, SPH_METHODS, method_spec, register,
                                    registered, unregister)
from iceload.errors import CaseError


@pytest.fixture
def toy():
    import toy_standard_sph
    register(toy_standard_sph.SPEC)
    yield toy_standard_sph.SPEC
    unregister(toy_standard_sph.SPEC.name)


def test_every_list_of_methods_is_the_registry():
    from iceload.studies import paper, report
    from iceload.verification import suite
    assert METHOD_NAMES == ("symmetric", "total_lagrangian", "mls", "fem")
    assert paper.METHODS == METHOD_NAMES and paper.SPH_METHODS == SPH_METHODS
    assert suite.METHODS == SPH_METHODS
    assert report.LABEL == LABELS
    assert method_spec("fem").dimensions == (3,) and not method_spec("fem").is_sph


def test_an_unknown_method_is_refused_with_the_known_ones():
    with pytest.raises(CaseError, match="unknown method 'sph2'.*symmetric"):
        iceload.load_case("demo", {"method.name": "sph2"})


def test_a_registered_formulation_validates_runs_and_is_verified(toy, tmp_path):
    from iceload.verification.patch import conservation_checks, patch_checks
    assert toy.name in registered()
    # the verification suite's own checks, for the new formulation: standard SPH conserves
    # momentum exactly (antisymmetric pair force) but is not first-order consistent, so the
    # patch test (a linear velocity field on an irregular cloud with free surfaces) must fail
    for c in conservation_checks(toy.name):
        assert c.computed < 1e-12, c
    for c in patch_checks(toy.name):
        assert c.computed > 1e-2, c           # the renormalised formulations reach 1e-9
    for c in patch_checks("symmetric"):
        assert c.computed < 1e-9
    # and it runs through the public API like a built-in one
    case = iceload.load_case("demo", {"method.name": toy.name, "ice.length": 1.0,
                                      "ice.width": 1.0, "structure.diameter": 0.5,
                                      "time.max_steps": 30,
                                      "time.snapshot_interval": 0.0})
    res = iceload.run(case, tmp_path / "toy")
    s = res.summary
    assert s["method"] == toy.name and s["status"] == "stopped" and s["steps"] == 30
    assert s["energy_balance_error"] < 0.01


def test_register_refuses_a_clash():
    from dataclasses import replace
    with pytest.raises(ValueError, match="already registered"):
        register(replace(method_spec("mls"), label="other"))
    with pytest.raises(ValueError, match="built-in"):
        unregister("mls")


# ---------------------------------------------------------------- failure modes
def test_every_list_of_failure_modes_is_the_registry():
    """The schema's names, the compiled codes, FEM's mapping and the LS-DYNA IEROD table are
    all read from iceload/failure_modes.py."""
    from iceload.config.schema import FailedParticles
    from iceload.constitutive import failure
    from iceload.failure_modes import FAILURE_MODES, LEAVES_SUMS
    from iceload.fem.loops import fem_stress_mode
    from iceload.io.lsdyna import IEROD
    names = [m.name for m in FAILURE_MODES]
    assert [f.value for f in FailedParticles] == names
    assert len({m.code for m in FAILURE_MODES}) == len(FAILURE_MODES)
    assert IEROD == {m.name: m.ierod for m in FAILURE_MODES}
    assert (failure.KEEP, failure.REMOVE, failure.CRUSHED) == (0, 2, 4)
    for m in FAILURE_MODES:
        assert m.leaves_sums in LEAVES_SUMS and m.fem in names
        assert failure.failed_mode_code(m.name) == m.code
    # FEM: a failed element goes on as crushed ice in the crushed mode, else only flagged
    assert fem_stress_mode(failure.CRUSHED) == failure.CRUSHED
    assert fem_stress_mode(failure.REMOVE) == failure.KEEP


def test_the_one_skip_mask_follows_each_modes_rule():
    """leaving_sums: never, every failed particle, or the failed particles loosened into
    rubble (volumetric strain above constitutive/crushed.LOOSE_STRAIN)."""
    import numpy as np
    from iceload.constitutive.crushed import LOOSE_STRAIN
    from iceload.constitutive.failure import failed_mode_code, leaving_sums
    failed = np.array([0, 1, 1, 0], dtype=np.uint8)
    crush = np.zeros((4, 2))
    crush[2, 1] = 2.0 * LOOSE_STRAIN          # failed and loose
    crush[3, 1] = 2.0 * LOOSE_STRAIN          # loose but never failed: stays
    out = np.ones(4, dtype=np.uint8)
    assert list(leaving_sums(failed_mode_code("keep"), failed, crush, out)) == [0, 0, 0, 0]
    assert list(leaving_sums(failed_mode_code("remove"), failed, crush, out)) == [0, 1, 1, 0]
    assert list(leaving_sums(failed_mode_code("crushed"), failed, crush, out)) == [0, 0, 1, 0]
