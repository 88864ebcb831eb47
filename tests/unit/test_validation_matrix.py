"""The validation matrix's rule and table (studies/validation.py), by hand; the committed sweep
file is the one the rule writes and loads as a valid sweep."""
from pathlib import Path

import pytest

from iceload.studies.sweep import load_sweep
from iceload.studies.validation import (FULL_CONTACT, MATRIX, indentation_overrides,
                                        sensitivity_toml, sweep_toml, table_rows)

ROOT = Path(__file__).resolve().parents[2]


def test_the_rule_sizes_a_run_from_h_w_and_v():
    """h = 0.5 m, w = 2 m, 1.5 m/s, 3 particles through the ice: spacing 1/6 m; 8 m wide;
    90 % of the width in contact at 0.5 (1 - sqrt(1 - 0.81)) w = 0.28205 w = 0.5641 m of
    indentation; 12 h = 6 m of steady travel after it; 4 m (2 w) of intact ice behind:
    10.564 m, 64 spacings = 10.6667 m; end 0.1 + 6.5641 / 1.5 = 4.476 s."""
    assert FULL_CONTACT == pytest.approx(0.282055, abs=1e-6)
    o = indentation_overrides(0.5, 2.0, 1.5)
    assert o["ice.spacing"] == pytest.approx(1.0 / 6.0)
    assert o["ice.width"] == 8.0
    assert o["ice.length"] == pytest.approx(64.0 / 6.0, abs=1e-6)
    assert o["time.end"] == pytest.approx(4.476)
    # the calibration point: 4 particles through the ice, 0.125 m
    assert indentation_overrides(0.5, 2.0, 1.5, per_h=4)["ice.spacing"] == 0.125


def test_the_table_reads_against_both_iso_editions():
    """A run carrying exactly ISO 19906:2019's 3.4858 MN on the 2 m column in 0.5 m ice is at
    1.00 of it and 3.4858 / 2.5368 = 1.374 of the 2010 edition; its pressure is 3.49 MPa."""
    row = {"ice.thickness": "0.5", "structure.diameter": "2.0", "ice.spacing": "0.1666667",
           "ice.drift_velocity": "[1.5, 0.0, 0.0]", "status": "completed",
           "mean_horizontal_force": "3485793.0", "mean_horizontal_force_stderr": "1.0e5"}
    t = table_rows([row])[0]
    assert t["to2019"] == pytest.approx(1.0, abs=1e-6)
    assert t["to2010"] == pytest.approx(1.3741, abs=1e-4)
    assert t["p"] == pytest.approx(3.4858e6, rel=1e-4) and t["v"] == 1.5
    assert t["per_h"] == pytest.approx(3.0, rel=1e-5)


def test_the_committed_sweep_file_is_the_rules_and_loads():
    path = ROOT / "docs" / "validation" / "validation-crushing.toml"
    assert path.read_text() == sweep_toml()
    s = load_sweep(path)
    assert len(s.points) == len(MATRIX) >= 10
    case = s.points[2].case()
    assert case.environment.gravity == 0.0 and case.structure.model.value == "rigid"
    assert case.case.symmetry == "xz"


def test_the_sensitivity_sweep_moves_one_coefficient_at_a_time():
    """Its first point is the case's own defaults; every other point differs from it in one
    key only, by the listed factor."""
    import iceload
    from iceload.studies.validation import SENSITIVITY
    path = ROOT / "docs" / "validation" / "sensitivity-crushing.toml"
    assert path.read_text() == sensitivity_toml()
    s = load_sweep(path)
    base = dict(s.points[0].varied)
    case = iceload.load_case("paper-smooth")
    for key, value in base.items():
        section, *rest = key.split(".")
        v = getattr(case, section)
        for part in rest:
            v = getattr(v, part)
        assert v == value, key
    assert len(s.points) == 1 + 2 * len(SENSITIVITY)
    for p in s.points[1:]:
        assert sum(dict(p.varied)[k] != base[k] for k in base) == 1


def test_the_sensitivity_table_names_each_run_by_its_one_changed_coefficient():
    """Baseline 2.0 +- 0.1 MN; the halved penalty gives 2.3 +- 0.1 MN: 1.15 of the baseline,
    0.3 / sqrt(0.1^2 + 0.1^2) = +2.1 combined standard errors. A run with two keys off their
    defaults is not a sensitivity row."""
    from iceload.studies.validation import SENSITIVITY, sensitivity_rows

    def case(**off):
        c = {"method": {"symmetric": {}}, "contact": {}, "ice": {}}
        for k, v in {**{k: v[0] for k, v in SENSITIVITY.items()}, **off}.items():
            d = c
            *parents, last = k.split(".")
            for p in parents:
                d = d.setdefault(p, {})
            d[last] = v
        return c

    def summary(f):
        return {"status": "completed", "mean_horizontal_force": f,
                "mean_horizontal_force_stderr": 1.0e5, "peak_horizontal_force": 1.5 * f}

    key = "contact.penalty_scale"
    runs = [(case(**{key: 0.5}), summary(2.3e6)), (case(), summary(2.0e6)),
            (case(**{key: 2.0, "contact.damping": 0.2}), summary(9.9e6))]
    rows = sensitivity_rows(runs)
    assert len(rows) == 2 and rows[0]["key"] is None and rows[0]["force"] == 2.0e6
    r = rows[1]
    assert r["key"] == key and r["value"] == 0.5 and r["default"] == 1.0
    assert r["to_base"] == pytest.approx(1.15)
    assert r["in_se"] == pytest.approx(0.3 / 0.1 / 2 ** 0.5)


def test_points_finished_earlier_are_kept_and_a_rerun_replaces_its_point():
    """The matrix outlives a sitting: the committed points stay, a point run again takes its
    new run, a run that did not finish replaces nothing, and the rows come in the matrix's
    order (its first point is h = 0.5 m, w = 0.5 m; its second h = 0.25 m, w = 0.25 m)."""
    from iceload.studies.validation import merge_points
    row = lambda h, w, p, src: {"h": h, "w": w, "v": 1.5, "p": p, "from": src}  # noqa: E731
    kept = [row(0.25, 0.25, 6.0e6, "kept"), row(0.5, 0.5, 7.0e6, "kept"),
            row(0.5, 4.0, 3.0e6, "kept")]
    new = [row(0.5, 0.5, 6.5e6, "new"), row(0.5, 4.0, None, "new"),
           row(0.5, 2.0, None, "new"), row(9.0, 9.0, 1.0e6, "new")]
    merged = merge_points(kept, new)
    assert [(t["h"], t["w"], t["from"]) for t in merged] == [
        (0.5, 0.5, "new"), (0.25, 0.25, "kept"), (0.5, 2.0, "new"), (0.5, 4.0, "kept"),
        (9.0, 9.0, "new")]
