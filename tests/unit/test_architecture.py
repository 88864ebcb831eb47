"""The package's layers hold: no module imports from a layer above its own, and no two modules
of a package import each other in a circle (the contracts in pyproject.toml, run by
import-linter on the installed package)."""
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_import_contracts_hold():
    exe = shutil.which("lint-imports")
    if exe is None:
        pytest.fail("import-linter is a test dependency (pip install -e '.[test]')")
    r = subprocess.run([exe, "--config", str(ROOT / "pyproject.toml"), "--no-cache"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "2 kept, 0 broken" in r.stdout


def test_the_contract_can_fail(tmp_path):
    """A contract that the tree breaks on purpose (io above simulation) must be reported."""
    cfg = tmp_path / "broken.toml"
    cfg.write_text('[tool.importlinter]\nroot_package = "iceload"\n'
                   '[[tool.importlinter.contracts]]\nname = "upside down"\ntype = "layers"\n'
                   'layers = ["iceload.io", "iceload.simulation"]\n')
    r = subprocess.run([shutil.which("lint-imports") or "lint-imports", "--config", str(cfg),
                        "--no-cache"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode != 0 and "BROKEN" in r.stdout
