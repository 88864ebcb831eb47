"""Faults a user or a machine can cause: each one gives a clear message and an
exit status, never a hang, a traceback, a silent success or a lost file."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import trimesh

import iceload
from iceload.cli import main
from iceload.errors import CaseError, SimulationBlowup
from iceload.simulation.run_folder import LOCK_FILE, write_json

SHORT = {"time.end": 0.004, "time.snapshot_interval": 0.0}


@pytest.mark.parametrize("key, value", [
    ("environment.gravity", math.inf),
    ("ice.material.youngs_modulus", math.inf),
    ("ice.material.density", math.nan),
    ("ice.drift_velocity", [math.inf, 0.0, 0.0]),
    ("ice.length", math.inf),
    ("time.end", math.inf),
    ("structure.top_z", math.inf),
    ("structure.pyramids.phase", math.nan),
    ("structure.mesh.rotation_z", -math.inf),
    ("ice.failure.max_principal_stress", math.inf),
])
def test_non_finite_values_are_refused(key, value):
    with pytest.raises(CaseError, match=key.split(".")[-1]):
        iceload.load_case("demo", {key: value})


@pytest.mark.parametrize("name", ["", "../../x", "a/b", ".hidden", "x" * 101, "a b"])
def test_case_name_must_be_a_safe_file_name(name):
    with pytest.raises(CaseError, match="case.name"):
        iceload.load_case("demo", {"case.name": name})


def test_one_particle_through_the_thickness_is_refused():
    with pytest.raises(CaseError, match="fewer than 2 particles through the thickness"):
        iceload.load_case("demo", {"ice.spacing": 0.2, "ice.thickness": 0.3})
    iceload.load_case("demo", {"ice.spacing": 0.15, "ice.thickness": 0.3})     # 2: allowed


def test_mesh_file_with_another_shape_is_refused():
    with pytest.raises(CaseError, match="applies only to structure.shape = 'mesh'"):
        iceload.load_case("demo", {"structure.mesh.file": "leg.stl"})


def test_latin1_case_file_is_refused(tmp_path):
    f = tmp_path / "latin.toml"
    f.write_bytes('[case]\nname = "gl\xe4ce"\n'.encode("latin-1"))
    proc = subprocess.run([sys.executable, "-m", "iceload.cli", "validate", str(f)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "not UTF-8" in proc.stderr and "Traceback" not in proc.stderr


def test_a_byte_order_mark_is_read_and_a_folder_is_named_as_one(tmp_path):
    """A UTF-8 file that starts with a byte-order mark (Windows editors) gave "Invalid
    statement": it is read as the case it is. A folder given as the case said "does not
    exist": it says it is a folder, and names --resume."""
    f = tmp_path / "bom.toml"
    f.write_bytes(b"\xef\xbb\xbf" + b'[case]\nname = "bom"\n[ice]\nthickness = 0.6\n')
    case = iceload.load_case(str(f))
    assert case.case.name == "bom" and case.ice.thickness == 0.6
    with pytest.raises(CaseError, match="is a folder, not a case file.*--resume"):
        iceload.load_case(str(tmp_path))


def test_millimetre_mesh_is_refused_with_a_hint(tmp_path):
    f = tmp_path / "tiny.stl"
    trimesh.creation.cylinder(radius=0.001, height=0.002, sections=24).export(f)
    case = iceload.load_case("demo", {"structure.shape": "mesh", "structure.mesh.file": str(f)})
    from iceload.model.builder import build
    with pytest.raises(CaseError, match="smaller than the ice thickness.*scale"):
        build(case)


def test_overlap_at_start_is_reported(tmp_path):
    """Particles given inside the structure are cut out: the model counts them, the summary
    warns, and a structure that would take most of the ice is refused."""
    from iceload.model.builder import build
    from iceload.simulation.runner import _warnings
    f = tmp_path / "box.stl"
    trimesh.creation.box(extents=(1.0, 1.0, 6.0)).export(f)
    case = iceload.load_case("demo", {"structure.shape": "mesh", "structure.mesh.file": str(f)})
    g = (np.arange(24) - 11.5) * 0.125
    X, Y, Z = np.meshgrid(g, g, [-0.0625, 0.0625], indexing="ij")
    lattice = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    model, *_ = build(case, lattice)
    inside = ((np.abs(lattice[:, 0]) < 0.5625) & (np.abs(lattice[:, 1]) < 0.5625)).sum()
    assert model.removed_at_start == inside == 8 * 8 * 2
    warnings = _warnings({"particles_removed_at_start": model.removed_at_start})
    assert any("128 ice particles" in w and "overlaps the ice" in w for w in warnings)
    big = tmp_path / "big.stl"
    trimesh.creation.box(extents=(2.5, 2.5, 6.0)).export(big)
    case = iceload.load_case("demo", {"structure.shape": "mesh", "structure.mesh.file": str(big)})
    with pytest.raises(CaseError, match="overlaps the ice at t = 0"):
        build(case, lattice)


def test_non_finite_positions_stop_the_neighbour_search():
    from iceload.neighbors.verlet import build_csr
    x = np.random.default_rng(0).random((50, 3))
    x[7, 1] = np.nan
    with pytest.raises(SimulationBlowup, match="non-finite positions of 1 particles"):
        build_csr(x, 0.3)
    x[7, 1] = np.inf
    with pytest.raises(SimulationBlowup):
        build_csr(x, 0.3)


@pytest.fixture
def poisoned_step(poison_velocity):
    poison_velocity(40, 1000)


@pytest.mark.parametrize("interval", [2.5e-4, 0.05])
def test_blowup_is_caught_the_next_step_whatever_the_output_interval(tmp_path, poisoned_step,
                                                                      interval):
    out = tmp_path / "b"
    case = iceload.load_case("demo", {**SHORT, "time.output_interval": interval})
    with pytest.raises(SimulationBlowup, match=r"non-finite velocity of 1 particles .*step 40\)"):
        iceload.run(case, out)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "blown_up" and summary["steps"] == 40


def test_summary_is_strict_json_with_non_finite_values(tmp_path):
    p = tmp_path / "s.json"
    write_json(p, {"a": math.nan, "b": [1.0, math.inf], "c": {"d": np.float64(-math.inf)}})
    assert json.loads(p.read_text()) == {"a": None, "b": [1.0, None], "c": {"d": None}}
    assert not (tmp_path / "s.json.tmp").exists()


def test_max_steps_is_stopped_not_completed(tmp_path, capsys):
    rc = main(["run", "demo", "--quiet", "--out", str(tmp_path / "m"), "--set",
               "time.max_steps=5", "--set", "time.snapshot_interval=0"])
    assert rc == 0
    assert "stopped at time.max_steps = 5" in capsys.readouterr().err
    summary = json.loads((tmp_path / "m" / "summary.json").read_text())
    assert summary["status"] == "stopped" and summary["steps"] == 5


def test_a_busy_output_folder_is_refused_and_a_stale_lock_taken_over(tmp_path, capsys):
    import socket
    out = tmp_path / "busy"
    out.mkdir()
    lock = out / LOCK_FILE
    lock.write_text(json.dumps({"pid": os.getpid(), "host": socket.gethostname(),
                                "started": "now"}))
    rc = main(["run", "demo", "--quiet", "--out", str(out), "--set", "time.max_steps=2"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "in use by another iceload run" in err and f"pid {os.getpid()}" in err
    # a lock whose process is gone is stale: the run takes it over and removes it at the end
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    lock.write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}))
    rc = main(["run", "demo", "--quiet", "--out", str(out), "--set", "time.max_steps=2",
               "--set", "time.snapshot_interval=0"])
    assert rc == 0 and not lock.exists()


def test_a_reused_folder_keeps_no_frames_of_the_previous_run(tmp_path):
    out = tmp_path / "r"
    first = iceload.load_case("demo", {"time.end": 0.004, "time.snapshot_interval": 0.001})
    iceload.run(first, out)
    assert len(list((out / "vtk").glob("particles_*.vtu"))) == 5
    (out / "notes.txt").write_text("mine")              # not ours: left alone
    second = iceload.load_case("demo", {"time.end": 0.002, "time.snapshot_interval": 0.002})
    with pytest.raises(CaseError, match="holds a completed run.*--overwrite"):
        iceload.run(second, out)                        # never cleared without being asked
    assert len(list((out / "vtk").glob("particles_*.vtu"))) == 5
    iceload.run(second, out, overwrite=True)
    frames = sorted(p.name for p in (out / "vtk").glob("particles_*.vtu"))
    assert frames == ["particles_00000.vtu", "particles_00001.vtu"]
    assert (out / "notes.txt").read_text() == "mine"
    assert "particles_00004" not in (out / "particles.pvd").read_text()


def test_repeating_the_command_of_a_killed_run_keeps_it_resumable(tmp_path, capsys):
    """The same `iceload run ... --out DIR` again (a re-queued batch job) used to wipe the
    killed run's checkpoint and rows. It is refused naming --resume and --overwrite, the
    files untouched, and the run still resumes; --overwrite is the only way to clear it."""
    out = tmp_path / "r"
    cmd = ["run", "demo", "--quiet", "--out", str(out), "--set", "time.end=0.02",
           "--set", "ice.spacing=0.25",
           "--set", "time.snapshot_interval=0", "--set", "time.checkpoint_interval=0.002"]
    proc = subprocess.run([sys.executable, "-c", "import sys; from iceload.cli import main; "
                           f"sys.exit(main({cmd + ['--set', 'time.max_steps=40']!r}))"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    (out / "summary.json").unlink()                     # as a SIGKILL leaves it: no summary
    before = {n: (out / n).read_bytes() for n in ("checkpoint.h5", "loads.csv")}
    assert main(cmd) == 2
    err = capsys.readouterr().err
    assert "killed" in err and f"--resume {out}" in err and "--overwrite" in err
    assert {n: (out / n).read_bytes() for n in before} == before
    assert main(["run", "--quiet", "--resume", str(out), "--set", "time.max_steps=0"]) == 0
    assert json.loads((out / "summary.json").read_text())["status"] == "completed"
    assert main(cmd) == 2                               # a completed run is as precious
    assert "holds a completed run" in capsys.readouterr().err
    assert main(cmd + ["--overwrite"]) == 0


def test_estimate_before_allocating():
    """Particles and steps from the case alone, against a hand count and the CFL step."""
    from iceload.model.builder import build
    from iceload.simulation.estimate import estimate
    case = iceload.load_case("paper-smooth", {"ice.spacing": 0.25})
    est = estimate(case, threads=2)
    assert est.particles == 52 * 52 * 2 == build(case)[0].num_particles
    E, nu, rho = 5.0e9, 0.33, 900.0
    c = math.sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho)
    dt = 0.45 * (1.2 * 0.25) / (c + 1.5)             # cfl * h / (c + |v|), the case's cfl 0.45
    assert est.steps == pytest.approx(1.0 / dt, rel=1e-3)
    assert est.memory_bytes < 1e9 and est.wall_s > 0


def test_the_run_measures_its_own_rate_after_its_first_steps():
    """RateProbe: particle-steps over the measured span / its wall time, and the steps left
    from (t_end - t) / dt; the line comes once, at the end of the span."""
    from iceload.simulation.estimate import RateProbe
    probe = RateProbe(units=1000, first_step=5, estimate_wall=10.0, warm=20, span=200)
    lines = [probe.tick(step, 0.1, 1e-4, 1.1, wall=0.01 * step) for step in range(5, 400)]
    shown = [x for x in lines if x is not None]
    assert len(shown) == 1
    assert probe.rate == pytest.approx(1000 * 200 / 2.0)       # 200 steps in 2 s
    # 10,000 steps left of 1,000 particles at 1e5 particle-steps/s: 100 s
    assert "~10,000 steps" in shown[0] and "~1.67 min to the end" in shown[0]


def test_a_case_too_big_for_the_machine_exits_2_before_allocating(capsys):
    rc = main(["run", "paper-smooth", "--quiet", "--set", "ice.spacing=0.005"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "676,000,000 particles" in err and "of memory" in err


def test_an_output_interval_far_below_the_step_does_not_hang(tmp_path):
    """Found by the fuzz suite: output_interval = 4e-266 s looped for ever adding the interval
    to the next output time. Now every step writes a row."""
    from iceload.simulation.runner import next_multiple
    assert next_multiple(1.0e-5, 4e-266) > 1.0e-5
    assert next_multiple(1.568e-5, 5e-324) > 1.568e-5     # subnormal: t / interval overflows
    assert next_multiple(0.0105, 1e-3) == pytest.approx(0.011)
    assert next_multiple(0.011 + 1e-12, 1e-3) == pytest.approx(0.012)
    case = iceload.load_case("demo", {"time.output_interval": 4e-266, "time.max_steps": 4,
                                      "time.snapshot_interval": 4e-266})
    iceload.run(case, tmp_path / "o")
    rows = np.genfromtxt(tmp_path / "o" / "loads.csv", delimiter=",", skip_header=1, ndmin=2)
    assert rows.shape[0] == 5                     # t = 0 and every one of the 4 steps


def test_a_distance_grid_too_big_for_the_machine_exits_2(tmp_path, capsys):
    """Found by trying: contact.sdf_resolution = 1e-3 asked numpy for 61 TiB (a traceback)."""
    rc = main(["run", "paper-pyramids", "--quiet", "--out", str(tmp_path / "o"), "--set",
               "ice.spacing=0.25",
               "--set", "contact.sdf_resolution=1e-3"])
    assert rc == 2
    assert "contact.sdf_resolution" in capsys.readouterr().err


def test_unstable_time_step_factors_are_refused_and_untested_ones_warn(capsys):
    """cfl = 1.0 blew up within 20 steps for every SPH formulation and 0.8 gave FEM a 54 %
    energy error (docs/faults.md): refused; above the factor at which a formulation's loads
    were measured unchanged on the study's three shapes (symmetric, TL and MLS 0.45, FEM 0.6;
    docs/time-step.md) a warning."""
    with pytest.raises(CaseError, match="cfl"):
        iceload.load_case("demo", {"time.cfl": 1.0})
    with pytest.raises(CaseError, match="FEM step is stable up to 0.7"):
        iceload.load_case("demo", {"time.cfl": 0.75, "method.name": "fem"})
    assert iceload.load_case("demo", {"time.cfl": 0.3}).warnings() == []
    assert iceload.load_case("demo", {"time.cfl": 0.45}).warnings() == []
    assert iceload.load_case("demo", {"time.cfl": 0.6, "method.name": "fem"}).warnings() == []
    assert main(["validate", "demo", "--set", "time.cfl=0.6"]) == 0
    assert "warning: time.cfl = 0.6 is above 0.45" in capsys.readouterr().err
    assert main(["validate", "demo", "--set", "time.cfl=0.65", "--set", "method.name=fem"]) == 0
    assert "warning: time.cfl = 0.65 is above 0.6" in capsys.readouterr().err
    assert main(["validate", "demo", "--set", "time.cfl=0.5", "--set", "method.name=mls"]) == 0
    assert "warning: time.cfl = 0.5 is above 0.45" in capsys.readouterr().err


def test_ice_that_never_reaches_the_structure_is_warned_of(tmp_path):
    """A sheet 5 m short of the column "completed" with 0 MN and said nothing."""
    r = iceload.run(iceload.load_case("demo", {**SHORT, "ice.gap": 5.0}), tmp_path / "gap")
    assert r.summary["first_contact_time"] is None
    assert r.summary["peak_horizontal_force"] == 0.0
    assert any("never touched the structure" in w for w in r.summary["warnings"])


def test_a_warned_setting_is_kept_in_the_summary(tmp_path):
    r = iceload.run(iceload.load_case("demo", {**SHORT, "time.cfl": 0.75}), tmp_path / "w")
    assert any("time.cfl = 0.75" in w for w in r.summary["warnings"])


def test_a_particle_thrown_off_is_warned_of():
    """The ring at 0.125 m (symmetric, half model) shot two crushed particles out at 205 m/s
    at t = 0.917 s, 137 times the 1.5 m/s drift (docs/faults.md): the run completed with a
    1.5 % energy error and said nothing. Now the summary keeps the run's largest particle speed
    and warns above 20 times the drift (and 10 m/s); the crushing's own ejecta (up to 13 m/s
    out of plane in the study runs) do not trip it."""
    from iceload.simulation.runner import _warnings
    thrown = _warnings({"max_speed": 205.0, "time_of_max_speed": 0.917,
                        "energy_balance_error": 0.0135}, 1.5)
    assert any("205 m/s" in w and "137 times the drift" in w and "1.35%" in w for w in thrown)
    assert not any("times the drift" in w
                   for w in _warnings({"max_speed": 13.0, "energy_balance_error": 2e-4}, 1.5))
    # a slow drift: the floor, not 20 times 0.1 m/s, is the bound
    assert not any("times the drift" in w for w in _warnings({"max_speed": 5.0}, 0.1))
