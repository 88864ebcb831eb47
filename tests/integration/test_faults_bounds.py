"""Faults of the second round: absurd magnitudes, work and disk a case asks for, a sweep too
large to list, drive bands and meshes that do not fit the structure, unreadable mesh bytes,
a package folder Numba cannot cache in. Each ends in one line and exit 2 (3 for a blow-up),
never a segfault, a traceback or a silently wrong load."""
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
import trimesh

import iceload
from iceload.cli import main
from iceload.config.ranges import ranges
from iceload.errors import CaseError, SimulationBlowup

ROOT = Path(__file__).resolve().parents[2]
TINY = {"time.max_steps": 2, "time.snapshot_interval": 0.0, "time.checkpoint_interval": 0.0}


def test_every_number_of_a_case_has_a_documented_finite_range():
    """The schema gives every float and integer a finite low and high bound (the choices
    case.dimension excepted), and the contract's table of ranges lists each with them."""
    doc = (ROOT / "docs" / "contract.md").read_text()
    table = doc[doc.index("### Ranges"):]
    table = table[:table.index("\n## ")] if "\n## " in table else table
    for key, lo, hi, _, _ in ranges():
        if key == "case.dimension":
            continue
        assert lo is not None and hi is not None and math.isfinite(lo) and math.isfinite(hi), key
        assert f"`{key}`" in table, f"{key} missing from docs/contract.md's ranges"
        row = next(r for r in table.splitlines() if f"`{key}`" in r)
        assert f"{lo:g}" in row and f"{hi:g}" in row, (key, row)


@pytest.mark.parametrize("key, value", [
    ("environment.gravity", 1e100),            # segfaulted the neighbour search (exit 139)
    ("ice.drift_velocity", [1e300, 0.0, 0.0]),  # divided by zero in the step estimate
    ("ice.material.density", 1e300),
    ("ice.material.density", 1e-300),
    ("ice.material.youngs_modulus", 1e300),
    ("time.cfl", 1e-300),
    ("time.end", 1e300),
    ("ice.spacing", 1e-300),
    ("structure.friction", 1e300),
    ("structure.mesh.offset", [0.0, 1e300, 0.0]),
])
def test_absurd_finite_magnitudes_are_refused_naming_the_key(key, value, capsys):
    with pytest.raises(CaseError, match=key.replace(".", r"\.")):
        iceload.load_case("demo", {key: value})
    shown = json.dumps(value)
    assert main(["validate", "demo", "--set", f"{key}={shown}"]) == 2
    assert key in capsys.readouterr().err


@pytest.mark.parametrize("drift", [[0.0, 0.0, 0.0], [0.01, 0.0, 0.0]])
def test_a_still_or_slow_sheet_stays_allowed(drift):
    assert iceload.load_case("demo", {"ice.drift_velocity": drift}).ice.drift_velocity[0] \
        == drift[0]


def test_particles_flung_astronomically_far_stop_the_neighbour_search():
    """Finite but 1e90 m apart (one step under a gravity of 1e100): the cell arithmetic would
    overflow; a blow-up naming the spread instead."""
    from iceload.neighbors.verlet import build_csr
    x = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [1e90, 0.0, 0.0]])
    with pytest.raises(SimulationBlowup, match="spread over 1e\\+90 m"):
        build_csr(x, 0.3)
    offsets, indices = build_csr(x[:2], 0.3)           # a sane pair still pairs
    assert offsets.tolist() == [0, 1, 2]


def test_nested_brackets_are_one_line(tmp_path, capsys):
    f = tmp_path / "deep.toml"
    f.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n")
    assert main(["validate", str(f)]) == 2
    assert "nested too deep" in capsys.readouterr().err
    sweep = tmp_path / "deep-sweep.toml"
    sweep.write_text("[sweep]\nx = " + "[" * 100_000 + "]" * 100_000 + "\n")
    assert main(["sweep", str(sweep), "--dry-run"]) == 2
    assert "nested too deep" in capsys.readouterr().err


def test_work_over_the_limit_needs_force(tmp_path, capsys, monkeypatch):
    """The limit is in particle-steps (particles x steps of the estimate, a hand count:
    the demo's 32 x 32 x 4 lattice for the given number of steps)."""
    from iceload.simulation import estimate
    case = iceload.load_case("demo", TINY)
    est = estimate.estimate(case)
    assert est.work == 32 * 32 * 4 * 2
    monkeypatch.setattr(estimate, "MAX_WORK", est.work - 1)
    with pytest.raises(CaseError, match="particle-steps.*--force"):
        iceload.run(case, tmp_path / "a")
    assert not (tmp_path / "a" / "loads.csv").exists()      # refused before anything ran
    assert iceload.run(case, tmp_path / "a", force=True).summary["status"] == "stopped"
    cmd = ["run", "demo", "--quiet", "--out", str(tmp_path / "b")] + \
        [a for k, v in TINY.items() for a in ("--set", f"{k}={v}")]
    assert main(cmd) == 2
    assert f"{est.work:.3g} particle-steps" in capsys.readouterr().err
    assert main(cmd + ["--force"]) == 0
    # validate says a run needs --force, and exits 0: the case itself is valid
    assert main(["validate", "demo"] + cmd[5:]) == 0
    assert "needs --force" in capsys.readouterr().err


def test_a_study_over_the_work_limit_is_refused_whole_before_any_run(tmp_path, capsys,
                                                                     monkeypatch):
    from iceload.simulation import estimate
    monkeypatch.setattr(estimate, "MAX_WORK", 100.0)
    sweep = tmp_path / "s.toml"
    sweep.write_text('[sweep]\nname = "w"\nbase = "demo"\n[sweep.set]\n"time.max_steps" = 2\n'
                     '"time.snapshot_interval" = 0.0\n[sweep.vary]\n"ice.spacing" = [0.25, 0.125]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert "2 of 2 runs refused before any started" in err and "--force" in err
    assert not list(out.glob("runs/*/loads.csv"))
    assert main(["sweep", str(sweep), "--dry-run"]) == 0
    assert capsys.readouterr().out.count("needs --force") == 2
    with pytest.raises(CaseError, match="refused before any started"):
        from iceload.studies.pipeline import run_paper
        run_paper(tmp_path / "paper", ["smooth"], ["symmetric"], {"ice.spacing": 0.25},
                  workers=1, progress=lambda line: None, study_setting=False)


def test_a_grid_too_large_is_refused_without_building_it(tmp_path, capsys):
    """A 1e10-point grid grew to 24 GB and was killed: the count is the product of the
    lists' lengths, refused over the documented limit before a point is made."""
    from iceload.studies.sweep import MAX_POINTS, point_count
    vary = {"a": [0] * 100_000, "b": [0] * 100_000}
    assert point_count("grid", vary) == 10 ** 10 and point_count("zip", {"a": [1, 2]}) == 2
    f = tmp_path / "big.toml"
    f.write_text('[sweep]\nbase = "demo"\n[sweep.vary]\n'
                 '"ice.spacing" = {start = 0.1, stop = 0.2, num = 100000}\n'
                 '"ice.thickness" = {start = 0.5, stop = 0.6, num = 100000}\n')
    assert main(["sweep", str(f), "--dry-run"]) == 2
    assert f"{MAX_POINTS:,} points" in capsys.readouterr().err
    f.write_text('[sweep]\nbase = "demo"\n[sweep.vary]\n'
                 '"ice.spacing" = {start = 0.1, stop = 0.2, num = 101}\n'
                 '"ice.thickness" = {start = 0.5, stop = 0.6, num = 100}\n')
    assert main(["sweep", str(f), "--dry-run"]) == 2
    assert "(10,100 points)" in capsys.readouterr().err
    f.write_text('[sweep]\nbase = "demo"\nmode = "zip"\n[sweep.vary]\n'
                 f'"ice.spacing" = [{", ".join(["0.25"] * (MAX_POINTS + 1))}]\n')
    assert main(["sweep", str(f), "--dry-run"]) == 2          # a zip of one long list
    assert "a list of 10,001 values" in capsys.readouterr().err
    f.write_text('[sweep]\nbase = "demo"\n[sweep.vary]\n'
                 '"ice.spacing" = {start = 0.0, stop = 1e300, step = 1e-300}\n')
    assert main(["sweep", str(f), "--dry-run"]) == 2
    assert "more than the" in capsys.readouterr().err


def test_frames_that_do_not_fit_on_the_disk_need_force(tmp_path, capsys, monkeypatch):
    from iceload.simulation import estimate
    monkeypatch.setattr(estimate, "free_disk", lambda path: 1.0e6)
    case = iceload.load_case("demo", {"time.max_steps": 2})
    with pytest.raises(CaseError, match="1 MB free.*snapshot_interval"):
        iceload.run(case, tmp_path / "a")
    assert iceload.run(case, tmp_path / "a", force=True).summary["status"] == "stopped"


def test_memory_is_checked_against_what_is_available(monkeypatch):
    from iceload.simulation import estimate
    case = iceload.load_case("demo", TINY)
    est = estimate.estimate(case)
    monkeypatch.setattr(estimate, "available_memory", lambda: 0.5 * est.memory_bytes)
    with pytest.raises(CaseError, match="available"):
        estimate.check_fits(est, force=True)          # --force does not lift it
    from iceload.system import available_memory, physical_memory
    assert 0 < available_memory() <= physical_memory()


@pytest.mark.parametrize("layers, needle", [
    (100, "lie ahead of the driven back band"),      # the whole 4 m sheet driven
    (14, "free width between its driven side bands is 0.5 m"),   # 32 - 28 rows of 0.125 m
])
def test_a_drive_band_that_reaches_the_structure_is_refused(layers, needle, capsys, tmp_path):
    """100 layers on a small sheet drove the whole sheet into the column: 114 MN against
    1.6 MN, "completed". The free part of the sheet must be what the structure meets."""
    assert main(["validate", "demo", "--set", f"ice.boundary_layers={layers}"]) == 2
    assert needle in capsys.readouterr().err
    with pytest.raises(CaseError, match="ice.boundary_layers"):
        iceload.run(iceload.load_case("demo", {"ice.boundary_layers": layers, **TINY}),
                    tmp_path / "o")
    assert not (tmp_path / "o" / "loads.csv").exists()


def test_a_run_longer_than_its_free_ice_is_refused():
    """Demo: 4 m of ice, 2 driven layers (0.25 m): 3.75 m free; at 1.5 m/s with the 0.1 s
    ramp the structure meets the band after (3.75 / 1.5) + 0.05 = 2.55 s."""
    from iceload.model.builder import check_drive_band
    check_drive_band(iceload.load_case("demo", {"time.end": 2.5}), 2.0)
    with pytest.raises(CaseError, match="would reach the drive"):
        check_drive_band(iceload.load_case("demo", {"time.end": 2.6}), 2.0)
    # a gap the ice does not close within the run: narrow bands beside a wide column are idle
    check_drive_band(iceload.load_case("demo", {"ice.gap": 1.0, "time.end": 0.3}), 10.0)


def _column(tmp_path, diameter, name="leg.stl"):
    m = trimesh.creation.cylinder(radius=0.5 * diameter, height=6.0, sections=64)
    path = tmp_path / name
    m.export(path)
    return path


def test_a_mesh_far_from_any_structure_ice_loads_needs_force(tmp_path, capsys):
    """A 2 m leg drawn in millimetres (2000 units) is 2 km wide at scale 1: before, it ran
    and the ISO reference beside it was that of the default 2 m column."""
    f = tmp_path / "mm.stl"
    m = trimesh.creation.cylinder(radius=1000.0, height=6000.0, sections=64)
    m.export(f)
    cmd = ["run", "demo", "--quiet", "--out", str(tmp_path / "o"), "--set",
           "structure.shape='mesh'", "--set", f"structure.mesh.file='{f}'"]
    assert main(cmd) == 2
    err = capsys.readouterr().err
    assert "2000 m wide where the ice meets it" in err and "--force" in err
    with pytest.raises(CaseError, match="outside the 0.05-200 m"):
        iceload.run(iceload.load_case("demo", {"structure.shape": "mesh",
                                               "structure.mesh.file": str(f)}), tmp_path / "p")


def test_references_are_those_of_the_structure_that_ran(tmp_path):
    """A 3 m mesh column: summary.json's width is its diameter (within the 64-gon's
    flat-to-corner 0.12 %), and the ISO 19906:2019 figures are for 3 m, by hand:
    p_G = C_R [(h/h1)^n (w/h)^m + f_AR], h1 = 1 m, n = -0.5 + h/5, m = -0.16,
    f_AR = exp(-w/3h) sqrt(1 + 5h/w), F = p_G w h."""
    f = _column(tmp_path, 3.0)
    case = iceload.load_case("demo", {"structure.shape": "mesh", "structure.mesh.file": str(f),
                                      "ice.width": 6.0, "ice.gap": 0.5, **TINY})
    s = iceload.run(case, tmp_path / "o").summary
    h, w = case.ice.thickness, s["structure_width"]
    assert w == pytest.approx(3.0, rel=2e-3)
    n, m = -0.5 + h / 5.0, -0.16
    f_ar = math.exp(-w / (3 * h)) * math.sqrt(1 + 5 * h / w)
    p_g = 2.4e6 * (h ** n * (w / h) ** m + f_ar)
    assert s["iso19906_crushing"]["C_R=2.4MPa"] == pytest.approx(p_g * w * h, rel=1e-9)
    ring = iceload.run(iceload.load_case("paper-ring", {"ice.spacing": 0.25, "ice.length": 4.0,
                                                        "ice.width": 6.0, **TINY}),
                       tmp_path / "r").summary
    assert ring["structure_width"] == pytest.approx(3.0, rel=2e-3)   # the knife edge


def test_random_bytes_named_stl_is_one_line_about_the_file(tmp_path, capsys):
    """Random bytes reached trimesh's text decoding, which named a missing optional
    package; now the file's own size is held against its header."""
    f = tmp_path / "noise.stl"
    f.write_bytes(np.random.default_rng(7).bytes(3000))
    assert main(["validate", "demo", "--set", "structure.shape='mesh'", "--set",
                 f"structure.mesh.file='{f}'"]) == 2
    err = capsys.readouterr().err
    assert "not an STL file" in err and "3,000" in err
    from iceload.geometry.shapes import check_stl
    good = _column(tmp_path, 2.0)
    check_stl(good)                                         # binary, as trimesh writes it
    ascii_ = tmp_path / "a.stl"
    ascii_.write_text(trimesh.exchange.stl.export_stl_ascii(trimesh.load(good)))
    check_stl(ascii_)


def test_numba_caches_in_a_per_user_folder_when_the_package_folder_is_read_only(
        tmp_path, monkeypatch):
    from iceload import jit
    pkg = tmp_path / "site" / "iceload"
    pkg.mkdir(parents=True)
    writable = {str(pkg): False, str(pkg / "__pycache__"): False}
    monkeypatch.setattr(jit, "_writable", lambda p: writable.get(str(p), True))
    env = {"XDG_CACHE_HOME": str(tmp_path / "cache")}
    assert jit.cache_folder(pkg, env) == str(tmp_path / "cache" / "iceload" / "numba")
    writable[str(tmp_path / "cache" / "iceload" / "numba")] = False      # home read-only too
    assert jit.cache_folder(pkg, env).endswith(f"iceload-numba-{os.getuid()}")
    assert jit.cache_folder(pkg, {**env, "NUMBA_CACHE_DIR": "/x"}) is None   # the user's wins
    writable[str(pkg)] = writable[str(pkg / "__pycache__")] = True
    assert jit.cache_folder(pkg, env) is None                 # Numba's own place
