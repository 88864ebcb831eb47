"""A numerical blow-up stops the run with a clear message and keeps what was written."""
import json

import numpy as np
import pytest

import iceload
from iceload.cli import main
from iceload.sph.solver import SPHSolver


@pytest.fixture
def poisoned_step(monkeypatch):
    original = SPHSolver.step

    def step(self, state, control, dt):
        original(self, state, control, dt)
        if state.step == 120:
            state.velocity[(16 * 32 + 16) * 4 + 1, 0] = np.nan   # an interior particle
    monkeypatch.setattr(SPHSolver, "step", step)


def test_blowup_is_reported_and_outputs_kept(tmp_path, poisoned_step):
    out = tmp_path / "b"
    case = iceload.load_case("demo", {"time.end": 0.01, "time.output_interval": 2.5e-4})
    with pytest.raises(iceload.SimulationBlowup, match="non-finite"):
        iceload.run(case, out)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "blown_up"
    assert "non-finite" in summary["message"]
    rows = np.genfromtxt(out / "loads.csv", delimiter=",", skip_header=1, ndmin=2)
    assert rows.shape[0] >= 3                       # rows before the blow-up are kept
    assert np.isfinite(rows).all()                  # and no NaN row was written
    assert rows[-1, 0] < 120 * 1.6e-5 + 2.5e-4
    assert (out / "loads.png").is_file()


def test_blowup_exit_status(tmp_path, poisoned_step, capsys):
    rc = main(["run", "--quiet", "--out", str(tmp_path / "c"), "--set", "time.end=0.01"])
    assert rc == 3
    assert "blew up" in capsys.readouterr().err
