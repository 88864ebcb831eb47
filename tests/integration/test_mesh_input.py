"""User meshes: good ones run, unusable ones exit 2 with one line naming the problem."""
import subprocess
import sys

import numpy as np
import pytest
import trimesh

import iceload


def _run_cli(tmp_path, overrides):
    args = [sys.executable, "-m", "iceload.cli", "run", "demo", "--quiet", "--out",
            str(tmp_path / "o"), "--set", "time.max_steps=2", "--set",
            "time.snapshot_interval=0"]
    for k, v in overrides.items():
        args += ["--set", f"{k}={v}"]
    return subprocess.run(args, capture_output=True, text=True, cwd=tmp_path)


def _leg(tmp_path, name="leg.stl", mesh=None):
    mesh = mesh if mesh is not None else trimesh.creation.cylinder(radius=0.8, height=6.0,
                                                                   sections=48)
    path = tmp_path / name
    mesh.export(path)
    return path


def test_user_mesh_runs(tmp_path):
    _leg(tmp_path)
    proc = _run_cli(tmp_path, {"structure.shape": "'mesh'", "structure.mesh.file": "'leg.stl'"})
    assert proc.returncode == 0, proc.stderr


def test_user_mesh_front_and_hole(tmp_path):
    """A box leg of 1 m half-width: the ice edge starts ice.gap in front of its face x = -1;
    particles given over the leg are cut out: none is left within the contact distance of
    its surface, and the others all stay."""
    box = trimesh.creation.box(extents=(2.0, 2.0, 6.0))
    f = _leg(tmp_path, "box.stl", box)
    case = iceload.load_case("demo", {"structure.shape": "mesh", "structure.mesh.file": str(f)})
    from iceload.model.builder import build
    model, *_ = build(case)
    assert model.position0[:, 0].max() == pytest.approx(-1.0 - case.ice.gap - 0.5 * 0.125)
    g = (np.arange(24) - 11.5) * 0.125
    X, Y, Z = np.meshgrid(g, g, [-0.0625, 0.0625], indexing="ij")
    lattice = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    model, *_ = build(case, lattice)
    x = model.position0
    near = (np.abs(x[:, 0]) < 1.0 + 0.0625) & (np.abs(x[:, 1]) < 1.0 + 0.0625)
    assert not near.any()
    should_stay = ~((np.abs(lattice[:, 0]) < 1.0625) & (np.abs(lattice[:, 1]) < 1.0625))
    assert len(x) == should_stay.sum()


@pytest.mark.parametrize("make, needle", [
    (lambda: trimesh.Trimesh(*_open_box()), "not watertight"),
    (lambda: _inverted(), "normals point inwards"),
])
def test_bad_mesh_exit_2(tmp_path, make, needle):
    _leg(tmp_path, "bad.stl", make())
    proc = _run_cli(tmp_path, {"structure.shape": "'mesh'", "structure.mesh.file": "'bad.stl'"})
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


def test_unreachable_mesh_exit_2(tmp_path):
    _leg(tmp_path)
    proc = _run_cli(tmp_path, {"structure.shape": "'mesh'", "structure.mesh.file": "'leg.stl'",
                               "structure.mesh.offset": "[0.0, 0.0, 10.0]"})
    assert proc.returncode == 2
    assert "does not reach the ice" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_missing_mesh_file_exit_2(tmp_path):
    proc = _run_cli(tmp_path, {"structure.shape": "'mesh'", "structure.mesh.file": "'nope.stl'"})
    assert proc.returncode == 2 and "no such file" in proc.stderr


def _open_box():
    box = trimesh.creation.box(extents=(1.0, 1.0, 6.0))
    return box.vertices, box.faces[:-2]


def _inverted():
    box = trimesh.creation.box(extents=(1.0, 1.0, 6.0))
    box.invert()
    return box
