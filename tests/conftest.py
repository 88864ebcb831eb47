import pytest

from iceload.verification.impact import bar_on_wall


def bar_impact(dim=3, spacing=0.025, overrides=None):
    """Elastic ice bar (1 m, 0.1 m wide, 1 m/s) on a flat rigid wall; see
    iceload.verification.impact.bar_on_wall. Returns (model, state, times, Fx, energy balance
    errors, c_expected)."""
    method = (overrides or {}).get("method.name", "symmetric")
    r = bar_on_wall(method, dim, spacing=spacing)
    return r["model"], r["state"], r["time"], r["fx"], r["balance"], r["c"]


@pytest.fixture(scope="session")
def bar3d():
    return bar_impact(dim=3)
