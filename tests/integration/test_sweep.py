"""`iceload sweep` end to end: a 2-point sweep plus a point that blows up, on Dask; the
table, the plots and the report; a second call reuses the finished runs."""
import csv

import pytest

from iceload.cli import main
from iceload.errors import CaseError
from iceload.studies.sweep import load_sweep

SWEEP = """
[sweep]
name = "tiny"
base = "demo"
mode = "zip"
[sweep.set]
"ice.length" = 1.0
"ice.width" = 3.0
"ice.material.tangent_modulus" = 0.0
"time.end" = 0.004
"time.ramp" = 0.0
"time.snapshot_interval" = 0.0
[sweep.vary]
"ice.thickness" = [0.5, 0.75, 0.5]
"ice.drift_velocity" = [[1.5, 0.0, 0.0], [1.0, 0.0, 0.0], [1.5, 0.0, 0.0]]
# the third point blows up: ice of E = 1 kPa has a P-wave speed of 1.28 m/s, below its drift
"ice.material.youngs_modulus" = [5e9, 5e9, 1e3]
"""


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    f = d / "tiny.toml"
    f.write_text(SWEEP)
    code = main(["sweep", str(f), "--out", str(d / "out"), "--workers", "2"])
    return d, f, code


def test_the_sweep_runs_reports_and_survives_a_failed_point(swept, capsys):
    d, f, code = swept
    assert code == 1                                   # one point failed
    with open(d / "out" / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["ice.thickness"] for r in rows] == ["0.5", "0.75", "0.5"]
    assert [r["status"] for r in rows] == ["completed", "completed", "blown_up"]
    assert "P-wave speed" in rows[2]["message"]
    # every finished point has its own figures
    for r in rows[:2]:
        assert float(r["peak_first_contact"]) > 0.0 and int(r["particles"]) > 0
    assert int(rows[1]["particles"]) > int(rows[0]["particles"])   # 0.75 m holds more layers
    # ISO 19906 beside every row, C_R = 2.4 MPa, the 2 m column. By hand: h = 0.5 m gives
    # 3.4858 MN (2019) / 2.5368 MN (2010), test_references; h = 0.75 m: n = -0.35,
    # 0.75^-0.35 (2/0.75)^-0.16 = 1.10593 * 0.85476 = 0.94531, f_AR = exp(-2/2.25)
    # sqrt(1 + 3.75/2) = 0.41111 * 1.69558 = 0.69707, w h = 1.5 m^2: 5.9126 / 3.4031 MN
    assert [float(r["iso19906_crushing"]) / 1e6 for r in rows[:2]] == \
        pytest.approx([3.4858, 5.9126], abs=2e-4)
    assert [float(r["iso19906_crushing_2010"]) / 1e6 for r in rows[:2]] == \
        pytest.approx([2.5368, 3.4031], abs=2e-4)
    assert rows[0]["iso19906_edition"] == "2019"
    for key in ("ice-thickness", "ice-drift_velocity"):
        assert (d / "out" / f"load-vs-{key}.png").stat().st_size > 1000
    report = (d / "out" / "report.md").read_text()
    assert "blown_up" in report and "3 runs (2 finished)" in report


def test_a_second_call_reuses_the_finished_runs(swept, capsys):
    d, f, _ = swept
    capsys.readouterr()
    main(["sweep", str(f), "--out", str(d / "out"), "--workers", "1"])
    out = capsys.readouterr()
    assert out.out.count("reused") + out.err.count("reused") == 2


def test_bad_definitions_are_refused_before_anything_runs(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('[sweep]\nbase = "demo"\nmode = "zip"\n[sweep.vary]\n'
                 '"ice.thickness" = [0.5, 0.6]\n"ice.spacing" = [0.1]\n')
    with pytest.raises(CaseError, match="as many values"):
        load_sweep(f)
    f.write_text('[sweep]\nbase = "demo"\n[sweep.vary]\n"ice.thicknes" = [0.5]\n')
    with pytest.raises(CaseError, match="thicknes"):
        load_sweep(f)
    f.write_text('[sweep]\nbase = "demo"\n[sweep.vary]\n'
                 '"ice.thickness" = {start = 0.3, stop = 0.9, num = 3}\n')
    s = load_sweep(f)
    assert [dict(p.varied)["ice.thickness"] for p in s.points] == pytest.approx([0.3, 0.6, 0.9])
    assert main(["sweep", str(tmp_path / "none.toml")]) == 2
    # the name is a folder name, not a path (it would write outside results/sweeps)
    for bad in ("../../x", "/tmp/x", "a/b", ""):
        f.write_text(f'[sweep]\nname = "{bad}"\nbase = "demo"\n[sweep.vary]\n'
                     '"ice.thickness" = [0.5]\n')
        with pytest.raises(CaseError, match="sweep.name"):
            load_sweep(f)
