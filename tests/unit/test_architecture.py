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


MAX_KERNEL_PARAMETERS = 12     # the kernel data contract: passes take records (iceload.records), not arrays


def _compiled_functions_with_many_parameters(source: str, limit: int):
    """(name, count) of every function decorated with njit/jit in ``source`` taking more than
    ``limit`` positional parameters."""
    import ast
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef) and any(
                "jit" in ast.unparse(d) for d in node.decorator_list):
            k = len(node.args.args) + len(node.args.kwonlyargs)
            if k > limit:
                out.append((node.name, k))
    return out


def test_no_compiled_function_takes_more_than_twelve_parameters():
    too_many = []
    for path in sorted((ROOT / "src" / "iceload").rglob("*.py")):
        for name, k in _compiled_functions_with_many_parameters(path.read_text(),
                                                                MAX_KERNEL_PARAMETERS):
            too_many.append(f"{path.relative_to(ROOT)}:{name} ({k})")
    assert not too_many, "compiled functions with more than 12 parameters: " + ", ".join(too_many)


def test_the_parameter_check_can_fail():
    args = ", ".join(f"a{i}" for i in range(13))
    src = f"from numba import njit\n@njit(cache=True, parallel=True)\ndef wide({args}):\n    pass\n"
    assert _compiled_functions_with_many_parameters(src, 12) == [("wide", 13)]
    assert _compiled_functions_with_many_parameters(src, 13) == []
