"""The verification suite: the CLI writes its table; the slow cases meet their targets."""
import csv

import pytest

from iceload.cli import main
from iceload.verification.beams import ice_cantilever, oscillating_plate
from iceload.verification.suite import available_methods


def test_verify_cli_writes_table(tmp_path, capsys):
    out = tmp_path / "v"
    rc = main(["verify", "--quick", "--methods", "symmetric", "--cases", "patch",
               "conservation", "--out", str(out)])
    assert rc == 0
    rows = list(csv.DictReader(open(out / "verification.csv")))
    assert len(rows) == 4 and all(r["passed"] == "True" for r in rows)
    assert "4 passed, 0 failed" in capsys.readouterr().out


def test_verify_rejects_unknown_method(capsys):
    assert main(["verify", "--methods", "sph"]) == 2


@pytest.mark.slow
@pytest.mark.parametrize("method", available_methods())
def test_oscillating_plate_period(method):
    check = oscillating_plate(method, dx=0.001, periods=1.6)
    assert check.passed, (check.computed, check.expected, check.note)


@pytest.mark.slow
@pytest.mark.parametrize("method", available_methods())
def test_ice_cantilever_frequency(method):
    check = ice_cantilever(method, dx=0.01, periods=2.2)
    assert check.passed, (check.computed, check.expected, check.note)
