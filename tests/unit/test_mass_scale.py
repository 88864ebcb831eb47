"""SPH mass scaling (method.mass_scale = s): s times the inertia, the physical forces.

Checked against what the scaling means, not against a run: the mass and density s times,
the P-wave speed and the step's limit 1/sqrt(s) and sqrt(s) times; the weight and the
buoyancy of a particle the physical ones (hand-computed); the internal acceleration of the
same deformation 1/s times in each formulation (the passes are written in m and rho).
"""
import math

import numpy as np
import pytest

import iceload
from iceload.errors import CaseError
from iceload.model.builder import build
from iceload.motion.integrator import kick
from iceload.records import Power
from iceload.simulation.estimate import step_count
from iceload.sph.formulations import make_formulation
from iceload.sph.solver import SPHSolver

TINY = {"ice.spacing": 0.25, "ice.length": 1.0, "ice.width": 1.0, "ice.thickness": 0.5}


def _case(scale, **extra):
    return iceload.load_case("demo", {**TINY, "method.mass_scale": scale, **extra})


def test_the_scaled_model_has_s_times_the_inertia_and_sqrt_s_times_the_step():
    m1, *_ = build(_case(1.0))
    m4, *_ = build(_case(4.0))
    np.testing.assert_allclose(m4.mass, 4.0 * m1.mass, rtol=1e-15)
    np.testing.assert_allclose(m4.physical_mass, m1.mass, rtol=1e-15)
    np.testing.assert_allclose(m4.reference_density, 4.0 * m1.reference_density, rtol=1e-15)
    # c = sqrt(M / rho): the density four times, the speed half
    assert m4.sound_speed == pytest.approx(0.5 * m1.sound_speed, rel=1e-14)
    f1, f4 = make_formulation("symmetric", m1), make_formulation("symmetric", m4)
    assert f4.stable_dt(None, 0.3, 0.0) == pytest.approx(2.0 * f1.stable_dt(None, 0.3, 0.0),
                                                         rel=1e-14)
    # the estimate counts the steps the scaled run takes: dt = cfl h_dt / (c + |v|)
    c, v = m1.sound_speed, 1.5
    n1, n4 = step_count(_case(1.0)), step_count(_case(4.0))
    assert abs(n4 - n1 * (0.5 * c + v) / (c + v)) <= 1


@pytest.mark.parametrize("z", [-2.0, -0.1, 0.05, 1.0])
def test_weight_and_buoyancy_are_the_physical_ones(z):
    """One free particle: the force m_s dv/dt the kick gives it is -m g + rho_w g V_sub (V_sub
    the part of its cell below z = 0), whatever the scale."""
    dx, g, rho_w = 0.25, 9.81, 1025.0
    rho = _case(1.0).ice.material.density
    sub = min(1.0, max(0.0, (0.5 * dx - z) / dx))
    expected = -rho * dx ** 3 * g + rho_w * g * dx ** 3 * sub
    for scale in (1.0, 4.0, 9.0):
        model, *_ = build(_case(scale, **{"environment.water": True}))
        v = np.zeros((1, 3))
        x = np.array([[0.0, 0.0, z]])
        mass = np.array([model.mass[0]])
        half_dt = 1e-3
        kick(v, x, np.zeros((1, 3)), np.zeros((1, 3)), mass, np.zeros(1, np.uint8),
             np.zeros(3), model.environment_record, half_dt, True,
             Power(np.zeros(1), np.zeros(1)))
        assert model.mass[0] == pytest.approx(scale * rho * dx ** 3, rel=1e-14)
        assert mass[0] * v[0, 2] / half_dt == pytest.approx(expected, rel=1e-12, abs=1e-9)
        assert v[0, 0] == 0.0 and v[0, 1] == 0.0


@pytest.mark.parametrize("method", ["symmetric", "total_lagrangian", "mls"])
def test_the_same_deformation_accelerates_the_scaled_ice_one_s_th_as_much(method):
    """Internal forces are the physical ones: with the viscosity and MLS's stabilisation off
    (their coefficients go with c, which the scaling changes, so that they keep their share
    of critical damping), the internal acceleration of one velocity field is 1/s times."""
    over = {"method.name": method, "method.viscosity_alpha": 0.0,
            "method.viscosity_beta": 0.0, "method.mls.stabilization": 0.0,
            "environment.gravity": 0.0}
    acc = {}
    for scale in (1.0, 4.0):
        case = _case(scale, **over)
        model, state, control, structure = build(case)
        form = make_formulation(method, model, case.method)
        solver = SPHSolver(model, form, case.method.neighbor_skin, structure)
        rng = np.random.default_rng(3)
        state.velocity[:] = rng.normal(0.0, 0.05, state.velocity.shape)
        solver.initialize(state, control, 1e-5)
        for _ in range(3):
            form.internal_acceleration(state, solver.nlist, 1e-5, form.skip_mask(state))
        acc[scale] = state.acceleration.copy()
    assert np.abs(acc[1.0]).max() > 0.0
    np.testing.assert_allclose(acc[4.0], acc[1.0] / 4.0, rtol=1e-9,
                               atol=1e-12 * np.abs(acc[1.0]).max())


def test_mass_scale_is_refused_where_it_would_change_what_the_run_is_for():
    with pytest.raises(CaseError, match="method.fem.mass_scaling"):
        _case(4.0, **{"method.name": "fem"})
    with pytest.raises(CaseError, match="oscillator"):
        _case(4.0, **{"structure.model": "oscillator"})
    with pytest.raises(CaseError, match="mass_scale"):
        _case(0.5)


def test_the_lsdyna_export_refuses_a_scaled_case():
    from iceload.io.lsdyna import check_case
    check_case(_case(1.0))
    with pytest.raises(CaseError, match="method.mass_scale"):
        check_case(_case(4.0))


def test_a_scaled_run_reports_its_added_mass_and_keeps_its_energy(tmp_path):
    res = iceload.run(_case(4.0, **{"time.end": 0.01, "time.snapshot_interval": 0.0}),
                      out_dir=tmp_path / "run", progress=False)
    s = res.summary
    rho = _case(1.0).ice.material.density
    ice_mass = s["particles"] * rho * 0.25 ** 3
    assert s["mass_scale"] == 4.0
    assert s["added_mass"] == pytest.approx(3.0 * ice_mass, rel=1e-12)
    assert s["added_mass_fraction"] == pytest.approx(3.0, rel=1e-12)
    assert math.isfinite(s["energy_balance_error"]) and abs(s["energy_balance_error"]) < 0.01


def test_the_scaling_warns_where_it_was_measured_to_move_the_loads():
    """Off the smooth cylinder at any s, on it above the tested 4 (docs/time-step.md)."""
    def warned(**over):
        return [w for w in iceload.load_case("paper-smooth", over).warnings()
                if "method.mass_scale" in w]
    assert warned(**{"method.mass_scale": 4.0}) == []
    assert warned() == []
    assert len(warned(**{"method.mass_scale": 9.0})) == 1
    ring = iceload.load_case("paper-ring", {"method.mass_scale": 2.0}).warnings()
    assert any("'ring'" in w and "method.mass_scale" in w for w in ring)
