"""The domain outside which a particle counts as escaped (a blow-up): without water, loose
rubble falls freely below the sheet, and the domain must reach as far as free fall goes in
the run (a 2 s smooth-column run stopped at 1.64 s on 'particles escaped the domain')."""
import pytest

import iceload
from iceload.model.builder import build

SMALL = {"ice.length": 2.0, "ice.width": 2.0, "ice.spacing": 0.25}


@pytest.mark.parametrize("end", [0.3, 2.0, 4.0])
def test_the_domain_holds_free_fall_for_the_run(end):
    case = iceload.load_case("demo", {**SMALL, "time.end": end})
    model = build(case)[0]
    bottom = model.position0[:, 2].min()
    fall = 0.5 * case.environment.gravity * end ** 2
    assert model.bounds[0, 2] <= bottom - fall - 1.0       # free fall and a margin
    assert model.bounds[1, 2] < model.position0[:, 2].max() + 20.0   # not above


def test_with_water_the_domain_is_not_extended():
    wet = build(iceload.load_case("demo", {**SMALL, "time.end": 4.0,
                                           "environment.water": True}))[0]
    dry = build(iceload.load_case("demo", {**SMALL, "time.end": 4.0}))[0]
    assert wet.bounds[0, 2] > dry.bounds[0, 2] + 0.5 * 9.81 * 16.0 - 1.0
