"""A numerical blow-up stops the run with a clear message and keeps what was written."""
import json

import numpy as np
import pytest

import iceload
from iceload.cli import main


@pytest.fixture
def poisoned_step(poison_velocity):
    poison_velocity(120, (16 * 32 + 16) * 4 + 1)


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


def test_sigterm_keeps_outputs(tmp_path):
    """A batch system ending the job (SIGTERM): the run stops, writes its summary with the
    status, and keeps the rows written so far."""
    import signal
    import subprocess
    import sys
    import time
    out = tmp_path / "term"
    proc = subprocess.Popen([sys.executable, "-m", "iceload.cli", "run", "--quiet", "--out",
                             str(out), "--set", "time.end=2.0"], stderr=subprocess.PIPE, text=True)
    loads = out / "loads.csv"
    deadline = time.time() + 300
    while time.time() < deadline and (not loads.exists() or len(loads.read_text().splitlines()) < 4):
        time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=300)
    assert proc.returncode == 143                   # 128 + SIGTERM, as a shell reports it
    assert "terminated (SIGTERM)" in proc.stderr.read()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "terminated"
    rows = np.genfromtxt(loads, delimiter=",", skip_header=1, ndmin=2)
    assert rows.shape[0] >= 3 and np.isfinite(rows).all()
