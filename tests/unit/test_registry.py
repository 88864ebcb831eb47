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
