"""The run folder: one run at a time in it (a lock), what a run writes there (never cleared
without being asked: ``previous_run`` says what a folder holds, a new run into it needs
``overwrite``), the seal over its outputs (checksums recorded in the summary, so that a study
reuses a run only as it was written) and strict, atomic JSON."""
from __future__ import annotations

import hashlib
import json
import math
import os
import socket
import time
from pathlib import Path

import numpy as np

from .._version import __version__
from ..errors import CaseError

LOCK_FILE = ".iceload.lock"
# what a run writes (removed from a reused folder before a new run, so that no frame or row
# of the previous run is left beside the new one)
RUN_OUTPUTS = ("case.toml", "loads.csv", "energy.csv", "local_pressure.csv", "structure.csv",
               "summary.json",
               "checkpoint.h5", "checkpoint.h5.tmp",
               "loads.png", "displacement.png", "particles.pvd", "particles.pvd.tmp")
RUN_FRAMES = ("particles_*.vtu", "structure_*.vtp")


def _lock_owner(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}


def _owner_alive(owner: dict) -> bool:
    """True unless the lock's process is known to be gone (same host, no such pid)."""
    if owner.get("host") != socket.gethostname():
        return bool(owner)                  # another host's run: cannot be checked
    try:
        os.kill(int(owner.get("pid", -1)), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, ValueError, OverflowError):
        return True
    return True


def acquire_output(out: Path) -> Path:
    """One run per output folder: create the lock (O_EXCL), taking over a stale one.
    A folder in use by a live run is a user error (exit 2) naming that run."""
    out.mkdir(parents=True, exist_ok=True)
    lock = out / LOCK_FILE
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            owner = _lock_owner(lock)
            if _owner_alive(owner):
                raise CaseError(f"output folder {str(out)!r} is in use by another iceload run "
                                f"(pid {owner.get('pid', '?')} on {owner.get('host', '?')}, "
                                f"since {owner.get('started', '?')}); choose another --out, or "
                                f"remove {LOCK_FILE} there if no run is going") from None
            lock.unlink(missing_ok=True)    # stale: its process is gone
            continue
        with os.fdopen(fd, "w") as fh:
            json.dump({"pid": os.getpid(), "host": socket.gethostname(),
                       "started": time.strftime("%Y-%m-%dT%H:%M:%S")}, fh)
        return lock
    raise CaseError(f"output folder {str(out)!r}: cannot take its lock {LOCK_FILE}")


def previous_run(out: Path) -> str | None:
    """What an earlier run left in ``out``, in words ("a completed run to t = 2 s", "a run
    stopped at t = 0.8 s (killed), with its checkpoint"), or None when it holds none."""
    out = Path(out)
    present = [n for n in RUN_OUTPUTS if (out / n).exists()]
    present += [f.name for p in RUN_FRAMES for f in (out / "vtk").glob(p)]
    if not present:
        return None
    try:
        summary = json.loads((out / "summary.json").read_text())
        summary = summary if isinstance(summary, dict) else {}
    except (OSError, ValueError):
        summary = {}
    status = summary.get("status")
    end = summary.get("end_time")
    ckpt = (out / "checkpoint.h5").exists()
    if status == "completed":
        what = "a completed run" + (f" to t = {end:.6g} s" if isinstance(end, (int, float))
                                    else "")
    elif status:
        what = f"a {status.replace('_', ' ')} run"
    elif ckpt:
        what = "a run that was killed (no summary)"
    else:
        what = "the outputs of an earlier run (" + ", ".join(present[:3]) + \
            (", ..." if len(present) > 3 else "") + ")"
    return what + (", with its checkpoint" if ckpt else "")


def refuse_overwrite(out: Path, held: str) -> CaseError:
    """The one line for a new run into a folder that holds one (``previous_run``)."""
    ckpt = (Path(out) / "checkpoint.h5").exists()
    completed = held.startswith("a completed run")
    go_on = ""
    if ckpt and completed:
        go_on = f"run it on with iceload run --resume {out} --set time.end=<later end>, or "
    elif ckpt:
        go_on = f"continue it with iceload run --resume {out}, or "
    return CaseError(f"output folder {str(out)!r} holds {held}: {go_on}replace it with "
                     "--overwrite (overwrite=True in iceload.run), or choose another --out")


def clear_previous_run(out: Path) -> None:
    """Remove what an earlier run wrote into this folder (only iceload's own outputs)."""
    for name in RUN_OUTPUTS:
        (out / name).unlink(missing_ok=True)
    for pattern in RUN_FRAMES:
        for f in (out / "vtk").glob(pattern):
            f.unlink()


def _finite_or_none(obj):
    """NaN and inf -> None (JSON null): summary.json stays valid JSON for any run."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite_or_none(v) for v in obj]
    if isinstance(obj, np.generic):
        return _finite_or_none(obj.item())
    return obj


SEALED_OUTPUTS = ("case.toml", "loads.csv", "energy.csv", "local_pressure.csv", "structure.csv")


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _summary_digest(summary: dict) -> str:
    body = {k: v for k, v in _finite_or_none(summary).items() if k != "summary_sha256"}
    return hashlib.sha256(json.dumps(body, sort_keys=True, allow_nan=False).encode()).hexdigest()


def seal(summary: dict, out: Path) -> dict:
    """The summary with the checksums of the run's outputs and of itself, so that a study
    reuses a run only as it was written (``check_seal``)."""
    sealed = dict(summary)
    sealed["outputs_sha256"] = {n: _sha256(out / n) for n in SEALED_OUTPUTS if (out / n).exists()}
    sealed["summary_sha256"] = _summary_digest(sealed)
    return sealed


def check_seal(out: Path) -> tuple[dict | None, str]:
    """(summary, "") if ``out`` holds a run's summary and outputs as the run wrote them,
    else (None, what differs)."""
    try:
        summary = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError) as exc:
        return None, f"no readable summary.json ({exc})"
    if not isinstance(summary, dict):
        return None, "summary.json is not a JSON object"
    if summary.get("summary_sha256") != _summary_digest(summary):
        return None, "summary.json was changed after the run (its checksum differs)"
    for name, digest in (summary.get("outputs_sha256") or {}).items():
        f = out / name
        if not f.exists() or _sha256(f) != digest:
            return None, f"{name} was changed or removed after the run"
    if summary.get("version") != __version__:
        return None, f"written by iceload {summary.get('version')}, this is {__version__}"
    return summary, ""


def write_json(path: Path, data: dict) -> None:
    """Strict JSON, written atomically (a temporary file renamed over the old one)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(_finite_or_none(data), indent=2, allow_nan=False))
    tmp.replace(path)
