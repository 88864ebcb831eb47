"""Structure outputs: face impulses in the VTP frame add up to the reaction impulse; the
local-pressure history; the beam column runs inside a simulation."""
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import iceload


def _vtp_cell_array(path, name):
    root = ET.parse(path).getroot()
    for arr in root.iter("DataArray"):
        if arr.get("Name") == name:
            ncomp = int(arr.get("NumberOfComponents", "1"))
            return np.array(arr.text.split(), dtype=float).reshape(-1, ncomp)
    raise KeyError(name)


@pytest.fixture(scope="module")
def ring_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ring")
    case = iceload.load_case("demo-ring", {"ice.spacing": 0.25, "time.end": 0.1,
                                           "time.snapshot_interval": 0.025,
                                           "ice.gap": 0.0, "time.ramp": 0.0,
                                           "time.startup": 0.0})
    return out, iceload.run(case, out)


def test_face_impulse_matches_reaction(ring_run):
    out, res = ring_run
    frames = sorted((out / "vtk").glob("structure_*.vtp"))
    assert len(frames) >= 2
    imp = _vtp_cell_array(frames[-1], "contact_impulse").sum(axis=0)
    t = res.loads["time"]
    dt_rows = np.diff(np.concatenate([[0.0], t]))
    reaction = np.array([(res.loads[k] * dt_rows).sum() for k in ("Fx", "Fy", "Fz")])
    assert reaction[0] > 0
    assert imp == pytest.approx(reaction, rel=1e-6, abs=1e-6 * abs(reaction[0]))
    area = _vtp_cell_array(frames[-1], "face_area")[:, 0]
    peak = _vtp_cell_array(frames[-1], "peak_contact_pressure")[:, 0]
    assert (area > 0).all() and peak.max() > 0


def test_local_pressure_history(ring_run):
    out, res = ring_run
    rows = np.genfromtxt(out / "local_pressure.csv", delimiter=",", names=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["peak_local_pressure"] == pytest.approx(rows["peak_panel_pressure"].max())
    # the force on one 0.5 m panel cannot exceed the total load, nor be below total / panels
    fh = np.hypot(res.loads["Fx"], res.loads["Fy"]).max()
    assert summary["peak_local_pressure"] * 0.25 <= np.sqrt(fh ** 2 + res.loads["Fz"].max() ** 2) * 1.0001 + 1.0
    assert summary["peak_local_pressure"] > 0


@pytest.mark.parametrize("method", ["symmetric", "fem"])
def test_beam_column_run(tmp_path, method):
    case = iceload.load_case("demo", {"structure.model": "beam", "time.end": 0.04,
                                      "ice.spacing": 0.25,
                                      "ice.gap": 0.0, "time.snapshot_interval": 0.0,
                                      "time.ramp": 0.0, "time.startup": 0.0,
                                      "method.name": method})
    res = iceload.run(case, tmp_path / "beam")
    s = res.summary
    assert s["status"] == "completed" and s["structure_model"] == "beam"
    assert s["peak_horizontal_force"] > 0
    # the column's first bending frequency against the closed form of a clamped-free
    # Euler-Bernoulli tube (Timoshenko shear and rotary inertia lower it a little: 20 m of a
    # 2 m tube is a stocky beam), and the pair of equal bending modes in x and y
    col = s["column"]
    od, t, L = col["outer_diameter_m"], col["wall_thickness_m"], col["length_m"]
    di = od - 2.0 * t
    inertia = np.pi / 64.0 * (od ** 4 - di ** 4)
    area = np.pi / 4.0 * (od ** 2 - di ** 2)
    f1 = 1.875104 ** 2 / (2.0 * np.pi) * np.sqrt(2.06e11 * inertia / (7850.0 * area * L ** 4))
    f = col["natural_frequencies_hz"]
    assert 0.85 * f1 < f[0] <= f1 * 1.0001 and f[1] == pytest.approx(f[0], rel=1e-6)
    assert col["peak_waterline_displacement_m"] > 0.0
    assert s["energy_balance_error"] < 0.01


def test_summary_names_both_iso_editions(ring_run):
    """The ring in 0.5 m ice meets it with its knife edge, 3 m wide at the waterline: the
    references are for that width (structure_width), ISO 19906:2019 under iso19906_crushing,
    the 2010 edition beside it. By hand, h = 0.5 m, w = 3 m: n = -0.4, 0.5^-0.4 6^-0.16 =
    1.31951 * 0.75062 = 0.99045, f_AR = exp(-2) sqrt(1 + 2.5/3) = 0.18324, w h = 1.5 m^2,
    C_R = 2.4 MPa: 4.2259 MN (2019), 3.5662 MN (2010)."""
    out, _ = ring_run
    s = json.loads((out / "summary.json").read_text())
    assert s["iso19906_edition"] == "2019"
    assert s["structure_width"] == pytest.approx(3.0, rel=2e-3) and s["structure_width_level"] == 0.0
    assert s["iso19906_crushing"]["C_R=2.4MPa"] / 1e6 == pytest.approx(4.2259, abs=2e-4)
    assert s["iso19906_crushing_2010"]["C_R=2.4MPa"] / 1e6 == pytest.approx(3.5662, abs=2e-4)
