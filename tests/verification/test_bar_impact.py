"""1D elastic ice bar on a rigid wall (docs/physics.md section 4): contact stress rho c v0 and
contact time 2L/c, elastic rebound at v0, energy conserved."""
import numpy as np
import pytest

from conftest import bar_impact

from iceload.verification.impact import contact_measures as _contact_measures


@pytest.mark.parametrize("dim", [3, 2])
def test_contact_stress_and_time(dim, bar3d):
    model, state, t, fx, bal, c = bar3d if dim == 3 else bar_impact(dim=2)
    rho, v0, L = 900.0, 1.0, 1.0
    area = 0.1 * 0.1 if dim == 3 else 0.1
    stress, duration = _contact_measures(t, fx, area)
    assert stress == pytest.approx(rho * c * v0, rel=0.05)
    assert duration == pytest.approx(2 * L / c, rel=0.05)


def test_rebound_and_energy(bar3d):
    model, state, t, fx, bal, c = bar3d
    # after the contact the bar leaves the wall at about -v0 (elastic rebound)
    vmean = np.average(state.velocity[:, 0], weights=model.mass)
    assert vmean == pytest.approx(-1.0, rel=0.05)
    assert np.abs(bal).max() < 0.01
