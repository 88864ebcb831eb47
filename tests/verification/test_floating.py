"""Floating ice against closed forms: the draft, the heave period, a beam bent on the water."""
import math

import numpy as np
import pytest

from iceload.verification.floating import (floating_beam, floating_cantilever, floating_sheet,
                                           heave_period, hetenyi_centre)
from iceload.verification.suite import available_methods


def test_closed_forms_by_hand():
    # 0.5 m of 900 kg/m^3 ice on 1025 kg/m^3 water: T = 2 pi sqrt(450 / 10055.25) = 1.3292 s
    assert heave_period(0.5) == pytest.approx(1.32920, rel=1e-5)
    # a short load tends to the point load's P beta / (2 k)
    k, beta, P = 5028.0, 0.7, 368.0
    c = 1e-4
    assert hetenyi_centre(P / (2 * c), c, k, beta) == pytest.approx(P * beta / (2 * k), rel=1e-3)
    # a long one to the uniform sinking q / k
    assert hetenyi_centre(100.0, 50.0 / beta, k, beta) == pytest.approx(100.0 / k, rel=1e-12)
    # and in between, by hand: beta c = 1: 1 - e^-1 cos 1 = 0.80124
    assert hetenyi_centre(k, 1.0 / beta, k, beta) == pytest.approx(
        1.0 - math.exp(-1.0) * math.cos(1.0), rel=1e-12)


def test_floating_sheet_rests_at_its_draft_and_heaves_with_its_band():
    """The drive band holds only the horizontal velocity in water: a sheet lifted 3 cm above
    its draft heaves as a whole at the rigid slab's period, the band with it."""
    checks = floating_sheet("symmetric", dx=0.125, side=1.0)
    for check in checks:
        assert check.passed, (check.quantity, check.computed, check.expected, check.note)
    series = checks[-1].series
    assert np.ptp(series["band_z"]) == pytest.approx(np.ptp(series["mean_z"]), rel=0.02)
    assert np.ptp(series["mean_z"]) == pytest.approx(0.06, rel=0.02)   # +-3 cm, undamped


@pytest.mark.slow
@pytest.mark.parametrize("method", available_methods())
def test_floating_sheet_every_method(method):
    for check in floating_sheet(method, dx=0.125):
        assert check.passed, (check.quantity, check.computed, check.expected, check.note)


@pytest.mark.slow
@pytest.mark.parametrize("method", available_methods())
def test_floating_beam_against_hetenyi(method):
    check = floating_beam(method, dx=0.0625, b=0.125)
    assert check.passed, (check.computed, check.expected, check.note)


@pytest.mark.slow
@pytest.mark.parametrize("method", available_methods())
def test_floating_cantilever_breaks_at_its_root(method, tmp_path):
    # 16 particles through the depth, as three-point bending (8 give +17 %, symmetric)
    check = floating_cantilever(method, dx=0.03125, out_dir=tmp_path)
    assert check.passed, (check.computed, check.expected, check.note)
