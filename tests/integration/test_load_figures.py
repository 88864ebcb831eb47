"""The load figures of a run do not depend on the output cadence, the crushed ice carries the
sustained load, and the ramp's energy is booked (a small crushing run through the runner)."""
import numpy as np
import pytest

import iceload

# 2 x 2 m of ice at 0.25 m (128 particles) on a smooth 0.5 m column (the free ice between
# the driven side bands, 1 m, wider than it): contact at once, crushing from about 0.05 s
SMALL = {"ice.spacing": 0.25, "ice.length": 2.0, "ice.width": 2.0, "time.end": 0.2,
         "structure.diameter": 0.5,
         "time.ramp": 0.05, "time.startup": 0.05, "time.snapshot_interval": 0.0}


@pytest.fixture(scope="module")
def two_cadences(tmp_path_factory):
    out = tmp_path_factory.mktemp("cadence")
    fine = iceload.run(iceload.load_case("demo", {**SMALL, "time.output_interval": 5e-4}),
                       out / "fine")
    coarse = iceload.run(iceload.load_case("demo", {**SMALL, "time.output_interval": 0.05}),
                         out / "coarse")
    return fine, coarse


def test_figures_do_not_depend_on_the_output_interval(two_cadences):
    fine, coarse = two_cadences
    assert len(fine.loads["time"]) > 10 * len(coarse.loads["time"])
    for key in ("peak_horizontal_force", "time_of_peak", "mean_horizontal_force",
                "peak_first_contact", "peak_horizontal_force_unfiltered"):
        assert fine.summary[key] == coarse.summary[key], key
    # while the old figure, the largest output-row mean, does depend on it
    rows = [np.hypot(r.loads["Fx"], r.loads["Fy"]).max() for r in two_cadences]
    assert rows[0] > 1.2 * rows[1]


def test_crushed_ice_carries_the_load_and_the_energy_closes(two_cadences):
    s = two_cadences[0].summary
    assert s["status"] == "completed" and s["failed_particles"] == "crushed"
    assert s["peak_horizontal_force"] > 0.2e6
    assert s["crushed_load_fraction"] > 0.5
    # where the drive's work went: the ice started at rest, the ramp's kinetic energy is
    # external work; the crushing work is most of the internal energy
    e = s["energy_end"]
    assert s["energy_balance_error"] < 0.01
    assert e["crushing_work"] > 0.5 * e["internal"]
    # the one warning this tiny case earns: its steady window is 0.08 s long and the load
    # is still building in it (0.67 MN over its first half, 1.41 MN over the second), which
    # the drift check reports. (On the 2 m column, wider than the free ice between the
    # driven side bands, the bands drove the ice into the column: 2 MN, then ~100 MN; such a
    # case is now refused.) Its case warns too: two particles through the ice, where the
    # crushing peak is not resolution-converged
    assert s["steady_drift"] and len(s["warnings"]) == 2
    assert s["warnings"][0].startswith("ice.spacing = 0.25 puts 2 particles through")
    assert s["warnings"][1].startswith("the load drifts within the steady window")
