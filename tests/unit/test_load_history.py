"""Load figures from every step (simulation/load_history.py) and the drive's ramp
(model.Control), against hand values."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from iceload.model.model import Control, ramp_factor, ramp_integral
from iceload.simulation.load_history import LoadHistory, contact_width, moving_average


def test_moving_average_of_a_step():
    dt = 0.01
    t = np.arange(1, 101) * dt
    f = np.where(t <= 0.5 + 1e-12, 1.0, 3.0)
    impulse = np.cumsum(f * dt)
    avg = moving_average(t, impulse, 0.1)
    k = int(np.argmin(np.abs(t - 0.55)))
    assert avg[k] == pytest.approx(2.0, rel=1e-9)      # half of the window on each level
    assert avg[10] == pytest.approx(1.0)
    assert avg[-1] == pytest.approx(3.0)
    assert avg[3] == pytest.approx(1.0)                 # the first w seconds: mean so far


def test_ramp_factor_and_its_integral():
    T = 0.1
    assert ramp_factor(0.0, T) == 0.0 and ramp_factor(T, T) == 1.0 and ramp_factor(1.0, T) == 1.0
    assert ramp_factor(0.5 * T, T) == pytest.approx(0.5)
    for t in (0.02, 0.05, 0.1, 0.37):
        ref, _ = quad(lambda s: ramp_factor(s, T), 0.0, t, points=[T])
        assert ramp_integral(t, T) == pytest.approx(ref, rel=1e-10)
    assert ramp_integral(0.3, 0.0) == 0.3 and ramp_factor(0.0, 0.0) == 1.0
    c = Control(drift_velocity=np.array([1.5, 0.0, 0.0]), ramp=T)
    np.testing.assert_allclose(c.band_velocity(0.025), [1.5 * ramp_factor(0.025, T), 0, 0])
    np.testing.assert_allclose(c.drive_displacement(1.0), [1.5 * (1.0 - 0.5 * T), 0, 0])


def test_contact_width_of_a_circle():
    """Within depth d of the front of a circle of radius R the chord is 2 sqrt(d (2R - d))."""
    R = 1.0
    a = np.linspace(0.0, 2.0 * np.pi, 2001)
    pts = np.stack([R * np.cos(a), R * np.sin(a)], 1)
    segs = np.stack([pts[:-1], pts[1:]], 1)
    front, full, width = contact_width(segs, 5.0)
    assert front == pytest.approx(-R, abs=1e-5)
    assert full == pytest.approx(2.0 * R, rel=1e-5)
    for d in (0.1, 0.3, 0.6, 1.0):
        assert width(d) == pytest.approx(2.0 * math.sqrt(d * (2.0 * R - d)), rel=5e-3)
    # a narrow sheet sees at most its own width
    assert contact_width(segs, 0.4)[1] == pytest.approx(0.8, rel=1e-3)


def _history(dt=1e-4, t_end=1.0, startup=0.1, ramp=0.0, width=0.02):
    """A made-up history: contact from 0.02 s, a 10 MN spike at 0.04-0.045 s (first contact),
    then 2 MN with a 3 MN bump over 0.6-0.65 s; Fx only; crushed particles carry half."""
    h = LoadHistory(width, startup, ramp)
    t = 0.0
    while t < t_end - 1e-12:
        t += dt
        f = 0.0
        if t > 0.02:
            f = 2.0e6
        if 0.04 < t <= 0.045:
            f = 10.0e6
        if 0.6 < t <= 0.65:
            f = 3.0e6
        h.record(t, dt, np.array([f, 0.0, 0, 0, 0, 0]), 0.5 * f, 0.0, 0.1)
    return h


def test_figures_leave_out_the_first_contact_and_use_the_fixed_filter():
    h = _history()
    circle = _circle_width()
    fig = h.figures(lambda t: 1.5 * t, circle)
    assert fig["first_contact_time"] == pytest.approx(0.02, abs=2e-4)
    assert fig["crushing_window_start"] == pytest.approx(0.12, abs=2e-4)
    # the 3 MN bump lasts longer than the 20 ms filter: it is the crushing peak
    assert fig["peak_horizontal_force"] == pytest.approx(3.0e6, rel=1e-6)
    assert 0.62 <= fig["time_of_peak"] <= 0.65 + 1e-9
    # the 5 ms spike is averaged over 20 ms: (5 x 10 + 15 x 2) / 20 = 4 MN
    assert fig["peak_first_contact"] == pytest.approx(4.0e6, rel=1e-3)
    assert fig["peak_first_contact_unfiltered"] == pytest.approx(10.0e6)
    assert fig["peak_horizontal_force_unfiltered"] == pytest.approx(10.0e6)
    # steady part: from the depth at which the circle's chord is 90 % of 2 m, 1.5 t = d
    d90 = 1.0 - math.sqrt(1.0 - 0.81)
    t0 = fig["steady_window"][0]
    assert t0 == pytest.approx(d90 / 1.5, abs=5e-3)
    mean = (2.0e6 * (1.0 - t0) + 1.0e6 * 0.05) / (1.0 - t0)
    assert fig["mean_horizontal_force"] == pytest.approx(mean, rel=1e-3)
    assert fig["crushed_load_fraction"] == pytest.approx(0.5, rel=1e-9)
    assert fig["max_out_of_plane_speed"] == pytest.approx(0.1)


def test_figures_do_not_depend_on_the_step():
    """The same history sampled with steps 2.5 times longer gives the same figures."""
    a = _history(dt=1e-4).figures(lambda t: 1.5 * t, _circle_width())
    b = _history(dt=2.5e-4).figures(lambda t: 1.5 * t, _circle_width())
    for key in ("peak_horizontal_force", "mean_horizontal_force"):
        assert a[key] == pytest.approx(b[key], rel=5e-3)


def test_ramp_moves_the_start_of_the_crushing_window():
    h = _history(ramp=0.3)
    assert h.figures(lambda t: 0.0, None)["crushing_window_start"] == pytest.approx(0.3)
    fig = h.figures(lambda t: 0.0, _circle_width())
    assert "did not reach" in fig["steady_basis"]


def _circle_width():
    a = np.linspace(0.0, 2.0 * np.pi, 721)
    pts = np.stack([np.cos(a), np.sin(a)], 1)
    return contact_width(np.stack([pts[:-1], pts[1:]], 1), 6.5)


def test_a_width_reached_only_at_the_end_is_no_steady_part():
    """The drive reaches 90 % of the width at 0.95 s of a 1 s run: too late to average over;
    the steady part falls back to the run after the start-up window."""
    h = _history()
    fig = h.figures(lambda t: 1.5 * t - 0.86, _circle_width())  # 90 %: 1.5 t - 0.86 = 0.564
    assert fig["steady_window"][0] == pytest.approx(fig["crushing_window_start"])
    assert "only at t = 0.95" in fig["steady_basis"]


def _ar1(phi, n, seed):
    rng = np.random.default_rng(seed)
    e = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = e[0] / math.sqrt(1.0 - phi * phi)
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


@pytest.mark.parametrize("phi", [0.0, 0.5, 0.9])
def test_integrated_time_of_an_ar1_process(phi):
    """AR(1): rho(k) = phi^k, so tau = 1 + 2 sum phi^k = (1 + phi) / (1 - phi) (1, 3, 19)."""
    from iceload.simulation.load_history import integrated_time
    exact = (1.0 + phi) / (1.0 - phi)
    got = np.mean([integrated_time(_ar1(phi, 20000, s)) for s in range(4)])
    assert got == pytest.approx(exact, rel=0.15)


def test_stderr_of_the_mean_covers_the_spread_of_independent_runs():
    """The standard error estimated from one run matches the scatter of the means of many
    independent runs of a correlated load (AR(1), tau = 9 bins)."""
    from iceload.simulation.load_history import mean_uncertainty
    phi, n, bin_w = 0.8, 4000, 1e-3
    means, errs, taus = [], [], []
    for seed in range(40):
        f = 2.0e6 + 0.3e6 * _ar1(phi, n, seed)           # N, one value per 1 ms bin
        t = bin_w * np.arange(1, n + 1)
        impulse = np.cumsum(f * bin_w)
        tt = np.concatenate([[0.0], t])
        ii = np.concatenate([[0.0], impulse])
        err, tau_s, n_ind = mean_uncertainty(tt, ii, 0.0, t[-1], bin_w)
        means.append(impulse[-1] / t[-1])
        errs.append(err)
        taus.append(tau_s)
        assert n_ind == pytest.approx(t[-1] / tau_s, rel=1e-6)
    assert np.mean(taus) == pytest.approx(9e-3, rel=0.15)
    assert np.std(means) == pytest.approx(np.mean(errs), rel=0.3)


def test_uncertainty_needs_a_few_bins():
    from iceload.simulation.load_history import mean_uncertainty
    assert mean_uncertainty(np.array([0.0, 1e-3]), np.array([0.0, 1.0]), 0.0, 2e-3, 1e-3) \
        == (None, None, None)


def _impulse(f, dt):
    t = dt * np.arange(1, len(f) + 1)
    return np.concatenate([[0.0], t]), np.concatenate([[0.0], np.cumsum(f * dt)])


def test_a_load_still_building_up_is_flagged_and_a_steady_one_is_not():
    from iceload.simulation.load_history import halves
    dt, n = 1e-3, 2000
    noise = 0.2e6 * _ar1(0.8, n, 3)
    tt, ii = _impulse(1.5e6 + 1.0e6 * np.arange(n) / n + noise, dt)     # +1 MN over 2 s
    (m1, m2), drift = halves(tt, ii, 0.0, n * dt)
    assert drift and m2 - m1 == pytest.approx(0.5e6, rel=0.1)
    tt, ii = _impulse(2.0e6 + noise, dt)
    assert halves(tt, ii, 0.0, n * dt)[1] is False


def test_a_reaction_vibrating_through_zero_is_not_rectified():
    """An elastic column's clamp reaction carries the column's vibration: 2 MN of ice load in
    x under a 5 MN ringing at 500 Hz (through zero, as the clamp's can) and a lateral load
    swinging +-1 MN at 30 Hz. The steady mean is the resultant of the means, 2 MN; the time
    mean of |F_h| would be about 3.6 MN. The halves are the mean's, and the filtered spread
    is that of the 20 ms mean of the ringing, small."""
    h = LoadHistory(0.02, 0.1, 0.0)
    dt = 1e-5
    steps = int(round(1.0 / dt))
    for k in range(1, steps + 1):
        t = k * dt
        fx = 2.0e6 + 5.0e6 * math.sin(2.0 * math.pi * 500.0 * t)
        fy = 1.0e6 * math.sin(2.0 * math.pi * 30.0 * t)
        h.record(t, dt, np.array([fx, fy, 0, 0, 0, 0]), 0.0, 0.0, 0.0)
    fig = h.figures(lambda t: 0.0, None)
    a, b = fig["steady_window"]
    assert a == pytest.approx(0.1, abs=1e-4) and b == pytest.approx(1.0)
    assert fig["mean_horizontal_force"] == pytest.approx(2.0e6, rel=2e-3)
    assert fig["steady_halves"] == pytest.approx([2.0e6, 2.0e6], rel=5e-3)
    assert not fig["steady_drift"]
    assert fig["std_horizontal_force"] < 0.05e6
    # the mean of the per-step magnitude, which the figure must not be
    ts = np.arange(1, steps + 1) * dt
    mag = np.hypot(2.0e6 + 5.0e6 * np.sin(2e3 * np.pi * ts), 1.0e6 * np.sin(60 * np.pi * ts))
    assert mag[ts > 0.1].mean() > 3.0e6
