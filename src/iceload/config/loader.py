"""TOML case files -> validated, frozen CaseConfig; ``--set key=value`` overrides."""
from __future__ import annotations

import copy
import tomllib
from enum import Enum
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

import tomli_w
from pydantic import ValidationError

from ..errors import CaseError
from .schema import CaseConfig

_BUILTIN_PACKAGE = "iceload.config.cases"


def builtin_cases() -> dict[str, str]:
    """Name -> one-line description of every built-in case."""
    out = {}
    for entry in sorted(resources.files(_BUILTIN_PACKAGE).iterdir(), key=lambda p: p.name):
        if entry.name.endswith(".toml"):
            text = entry.read_text()
            first = text.splitlines()[0] if text else ""
            out[entry.name[:-5]] = first.lstrip("# ").strip()
    return out


def _resolve_paths(data: dict[str, Any], base: Path | None) -> dict[str, Any]:
    """Make structure.mesh.file relative to the case file's folder."""
    structure = data.get("structure", {})
    mesh = structure.get("mesh", {}) if isinstance(structure, dict) else None
    if isinstance(mesh, dict) and isinstance(mesh.get("file"), str) and mesh["file"] and base:
        p = Path(mesh["file"]).expanduser()
        if not p.is_absolute():
            mesh["file"] = str((base / p).resolve())
    return data


def _check_files(case: CaseConfig) -> CaseConfig:
    if case.structure.shape.value == "mesh":
        f = case.structure.mesh.file
        if not Path(f).is_file():
            raise CaseError(f"structure.mesh.file = {f!r}: no such file")
        if Path(f).suffix.lower() not in (".stl", ".obj", ".ply", ".off", ".glb", ".gltf"):
            raise CaseError(f"structure.mesh.file = {f!r}: unsupported format "
                            "(allowed: .stl, .obj, .ply, .off, .glb, .gltf)")
    return case


def _read_source(name_or_path: str | Path) -> dict[str, Any]:
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if path.is_dir():
            raise CaseError(f"case {str(path)!r} is a folder, not a case file (a run folder "
                            "is continued with iceload run --resume FOLDER)")
        if not path.is_file():
            raise CaseError(f"case file {str(path)!r} does not exist")
        origin = str(path)
        try:
            # utf-8-sig: a byte-order mark (as some Windows editors write) is not TOML
            text = path.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError as exc:
            raise CaseError(f"case file {origin!r}: not UTF-8 text (byte {exc.start}); TOML "
                            "files are UTF-8: save it as UTF-8") from None
    else:
        names = builtin_cases()
        if str(name_or_path) not in names:
            raise CaseError(f"case {str(name_or_path)!r} is neither a file nor a built-in case "
                            f"(built-in: {', '.join(names)})")
        folder = resources.files(_BUILTIN_PACKAGE)
        text = folder.joinpath(f"{name_or_path}.toml").read_text()
        origin = f"built-in case {name_or_path!r}"
        # a built-in case's mesh lies beside it in the package
        path = Path(str(folder.joinpath(f"{name_or_path}.toml")))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{origin}: not valid TOML ({exc})") from None
    except RecursionError:            # arrays or tables nested thousands deep
        raise CaseError(f"{origin}: not valid TOML (nested too deep for a case file)") from None
    base = path.parent.resolve() if path.is_file() else None
    return _resolve_paths(data, base)


def parse_override(text: str) -> tuple[str, Any]:
    """``"ice.spacing=0.25"`` -> ``("ice.spacing", 0.25)``; the value is read as TOML, else a string."""
    if "=" not in text:
        raise CaseError(f"--set {text!r}: expected KEY=VALUE, e.g. ice.spacing=0.25")
    key, raw = (s.strip() for s in text.split("=", 1))
    if not key:
        raise CaseError(f"--set {text!r}: empty key")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    except RecursionError:
        raise CaseError(f"--set {key}: the value is nested too deep") from None
    return key, value


def apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Return a copy of the nested case dict with dotted-key overrides set."""
    from .schema import FLAT_METHOD_KEYS, move_flat_method_keys
    data = copy.deepcopy(data)
    if isinstance(data.get("method"), dict):
        try:            # the file's old flat keys into their tables first, so overrides win
            data["method"] = move_flat_method_keys(data["method"])
        except ValueError as exc:
            raise CaseError(str(exc)) from None
    expanded = {}
    for dotted, value in overrides.items():
        parts = dotted.split(".")
        if len(parts) == 2 and parts[0] == "method" and parts[1] in FLAT_METHOD_KEYS:
            # an old flat key overrides its method table(s), whatever the case file holds
            targets = [f"method.{table}.{name}" for table, name in FLAT_METHOD_KEYS[parts[1]]]
        else:
            targets = [dotted]
        for key in targets:
            if key in expanded and expanded[key] != value:
                raise CaseError(f"{dotted} = {value!r} and {key} = {expanded[key]!r} disagree: "
                                f"give {key} only" + (f" ({dotted} is its old name)"
                                                      if key != dotted else ""))
            expanded[key] = value
    for dotted, value in expanded.items():
        parts = dotted.split(".")
        node = data
        for part in parts[:-1]:
            nxt = node.setdefault(part, {})
            if not isinstance(nxt, dict):
                raise CaseError(f"{dotted} = {value!r}: {part!r} is a value, not a section")
            node = nxt
        node[parts[-1]] = value
    return data


def _format_error(exc: ValidationError, data: Mapping[str, Any]) -> str:
    err = exc.errors()[0]
    loc = [str(p) for p in err["loc"] if not str(p).startswith("function-")]
    key = ".".join(loc)
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if err["type"] == "extra_forbidden":
        section = ".".join(loc[:-1]) or "the top level"
        return f"{key}: unknown key in {section} (check the spelling; see 'iceload validate demo')"
    if not key:
        return msg
    if "=" in msg.split(":")[0]:          # our own validators already name key and value
        return msg
    value = err.get("input")
    if isinstance(value, dict):
        return f"{key}: {msg}"
    return f"{key} = {value!r}: {msg}"


def validate_case(data: Mapping[str, Any]) -> CaseConfig:
    try:
        return CaseConfig.model_validate(data)
    except ValidationError as exc:
        raise CaseError(_format_error(exc, data)) from None


def load_case(name_or_path: str | Path = "demo",
              overrides: Mapping[str, Any] | None = None) -> CaseConfig:
    """Load a built-in case by name or a TOML file by path, apply overrides, validate."""
    data = _read_source(name_or_path)
    if overrides:
        data = _resolve_paths(apply_overrides(data, overrides), Path.cwd())
    return _check_files(validate_case(data))


def case_to_dict(case: CaseConfig) -> dict[str, Any]:
    def plain(obj: Any) -> Any:
        if isinstance(obj, Enum):
            return obj.value
        if isinstance(obj, dict):
            return {k: plain(v) for k, v in obj.items()}
        if isinstance(obj, (list, tuple)):
            return [plain(v) for v in obj]
        return obj
    return plain(case.model_dump(mode="python"))


def case_to_toml(case: CaseConfig) -> str:
    """The fully resolved case as TOML (enough to rerun it exactly)."""
    return tomli_w.dumps(case_to_dict(case))


def run_identity(case: CaseConfig) -> str:
    """What makes two runs the same run (a study reusing a finished run, a checkpoint
    continuing one): the resolved case as TOML, with the option tables of the methods the case
    does not run (``[method.fem]`` for an SPH run, ``[method.mls]`` for a symmetric one; the
    registry's ``options``) at their defaults, since nothing reads them, and without
    ``time.cfl_by_method`` (``time.cfl`` is the factor the run has)."""
    from .methods import method_spec, registered
    own = _option_tables(method_spec(case.method.name))
    data = case_to_dict(case)
    for name in registered():
        for table in _option_tables(method_spec(name)) - own:
            section = getattr(case.method, table, None)
            if section is not None:
                data["method"][table] = case_to_dict(type(section)())
    data["time"].pop("cfl_by_method", None)    # time.cfl holds the factor it runs with
    return tomli_w.dumps(data)


def _option_tables(spec) -> set:
    return {path.split(".")[0] for _, path in spec.options if "." in path}


def with_overrides(case: CaseConfig, overrides: Mapping[str, Any]) -> CaseConfig:
    """The case with ``overrides`` applied and validated again. A step factor the case took
    from ``time.cfl_by_method`` is taken again for the method it has after the overrides
    (unless they set ``time.cfl``), as ``load_case`` would."""
    data = case_to_dict(case)
    table = case.time.cfl_by_method
    if "time.cfl" not in overrides and table.get(case.method.name) == case.time.cfl:
        del data["time"]["cfl"]
    data = _resolve_paths(apply_overrides(data, overrides), Path.cwd())
    return _check_files(validate_case(data))
