"""The command line: runs write every output file; user errors exit 2 with one line."""
import json
import subprocess
import sys
import tomllib

import numpy as np
import pytest

import iceload
from iceload.cli import main
from iceload.config import validate_case

OUTPUTS = ["loads.csv", "energy.csv", "summary.json", "loads.png", "displacement.png",
           "particles.pvd", "case.toml"]
SUMMARY_KEYS = ["case", "method", "particles", "steps", "dt", "wall_time_s", "peak_Fx",
                "peak_horizontal_force", "time_of_peak", "mean_horizontal_force",
                "failed_fraction", "energy_balance_error", "version",
                "peak_horizontal_force_unfiltered", "peak_first_contact", "steady_window",
                "crushed_load_fraction", "max_out_of_plane_speed", "load_filter", "max_speed",
                "time_of_max_speed"]


def _check_outputs(out):
    for name in OUTPUTS:
        assert (out / name).is_file(), name
    assert list((out / "vtk").glob("particles_*.vtu"))
    summary = json.loads((out / "summary.json").read_text())
    for key in SUMMARY_KEYS:
        assert key in summary, key
    header = (out / "loads.csv").read_text().splitlines()[0]
    assert header == "time,Fx,Fy,Fz,Mx,My,Mz"
    header = (out / "energy.csv").read_text().splitlines()[0]
    assert header == ("time,kinetic,internal,plastic_work,contact_work,external_work,"
                      "balance_error,crushed_work,crushing_work,viscous_dissipation")
    return summary


def test_demo_run_writes_everything(tmp_path):
    out = tmp_path / "demo"
    rc = main(["run", "--quiet", "--out", str(out), "--set", "time.end=0.004",
               "--set", "time.snapshot_interval=0.002"])
    assert rc == 0
    summary = _check_outputs(out)
    assert summary["particles"] == 32 * 32 * 4
    assert summary["steps"] > 100
    # the resolved case reruns exactly: it validates back to the same configuration
    rerun = validate_case(tomllib.loads((out / "case.toml").read_text()))
    assert rerun == iceload.load_case("demo", {"time.end": 0.004,
                                               "time.snapshot_interval": 0.002})
    loads = iceload.io.csv.read_csv(out / "loads.csv")
    assert np.isclose(loads["time"][-1], 0.004)
    assert len((out / "particles.pvd").read_text().split("<DataSet")) - 1 >= 3


def test_paper_smooth_few_steps(tmp_path):
    out = tmp_path / "paper"
    proc = subprocess.run([sys.executable, "-m", "iceload.cli", "run", "paper-smooth", "--quiet",
                           "--out", str(out), "--set", "time.max_steps=3"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    summary = _check_outputs(out)
    assert summary["particles"] == 104 * 104 * 4
    assert summary["steps"] == 3


@pytest.mark.parametrize("content, needle", [
    ("[ice]\nspacng = 0.1\n", "ice.spacng"),
    ("[ice.material]\npoisson_ratio = 0.7\n", "poisson_ratio = 0.7"),
    ("[method]\nname = 'sph'\n", "method.name = 'sph'"),
    ("[ice]\nspacing = -0.1\n", "ice.spacing = -0.1"),
    ("[ice.material]\ntangent_modulus = 6.0e9\n", "tangent_modulus"),
    ("[ice\nspacing = 1\n", "not valid TOML"),
])
def test_bad_case_file_exit_2_one_line(tmp_path, content, needle):
    path = tmp_path / "bad.toml"
    path.write_text(content)
    proc = subprocess.run([sys.executable, "-m", "iceload.cli", "run", str(path), "--quiet",
                           "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert needle in lines[0]
    assert "Traceback" not in proc.stderr


def test_user_errors_exit_2(tmp_path, capsys):
    assert main(["validate", "no-such-case"]) == 2
    assert main(["run", "--set", "ice.spacing"]) == 2
    assert main(["run", "--set", "time.cfl=2.0"]) == 2
    assert main(["run", str(tmp_path / "missing.toml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(line.startswith("iceload: error:") for line in err)


def test_validate_and_cases(capsys):
    assert main(["validate", "paper-smooth"]) == 0
    text = capsys.readouterr().out
    assert tomllib.loads(text)["ice"]["spacing"] == 0.125
    assert main(["cases"]) == 0
    names = capsys.readouterr().out
    assert "demo" in names and "paper-smooth" in names
    assert main(["info"]) == 0
