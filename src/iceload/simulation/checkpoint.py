"""Checkpoint and restart: everything that changes during a run, in one HDF5 file (h5py).

What is saved is found by walking the run's objects (state, solver with its formulation,
neighbour and support lists, structure, load history, local-pressure record, energy account)
rather than listed by hand, so that a field added to any of them is saved without anyone
remembering to: every numpy array and every plain scalar (bool, int, float, str, None, and
lists or tuples of them) of every iceload object that is not a frozen dataclass, and of the
dictionaries and objects they hold (a method's ``State.own`` fields). Not saved: frozen dataclasses (``Model``, beam
properties: rebuilt from the case), pydantic sections, objects of other packages (meshes,
files), tuples holding arrays (caches such as the beam's factorisation, recomputed), and what
a class names in ``CHECKPOINT_EXCLUDE`` (constant geometry, back references). One array that
lives in the frozen ``Model`` changes during FEM runs with erosion or mass scaling (the nodal
masses) and is saved by name (``model.mass``).

Restore walks the checkpoint's entries into a freshly built run of the same case: an array
of the same shape and type is copied in place (every alias of it keeps seeing it), one of
another shape (a rebuilt neighbour list) replaces the attribute; arrays that were one object
when saved are one object again. The resumed run therefore carries on bit for bit: a run
resumed from a checkpoint writes the same rows as one run straight through (tests).

``resume_case`` and ``compatible_checkpoint`` say whether a folder's checkpoint can continue
a case (`iceload run --resume`, and the study resuming its killed runs).

The file is written to ``checkpoint.h5.tmp`` and renamed over ``checkpoint.h5``: a run killed
while writing leaves the previous checkpoint whole, and a write that fails (disk full) removes
the temporary file and raises OutputWriteFailed, the previous checkpoint kept.

Every dataset carries the SHA-256 of its contents (dtype, shape and bytes) and the file the
SHA-256 of the list of them: whatever the layout grows to hold, a flipped byte anywhere in a
dataset, or a dataset removed or added, is found on reading (``read``) and named.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import tomllib
from pathlib import Path

import numpy as np

from .._version import __version__
from ..config.loader import apply_overrides, run_identity, validate_case, with_overrides
from ..config.schema import CaseConfig
from ..errors import CaseError, OutputWriteFailed

CHECKPOINT_FILE = "checkpoint.h5"
FORMAT = 2          # 2: every dataset with its SHA-256 (format 1 had none)
_SCALARS = (bool, int, float, str, type(None))


def _is_scalar(v) -> bool:
    if isinstance(v, _SCALARS) or isinstance(v, np.generic):
        return True
    return isinstance(v, (list, tuple)) and all(isinstance(x, _SCALARS) for x in v)


def _walkable(obj) -> bool:
    """An iceload object whose attributes are run state."""
    cls = type(obj)
    if not cls.__module__.startswith("iceload.") or not hasattr(obj, "__dict__"):
        return False
    if dataclasses.is_dataclass(obj) and cls.__dataclass_params__.frozen:
        return False
    try:
        from pydantic import BaseModel
        if isinstance(obj, BaseModel):
            return False
    except ImportError:                       # pragma: no cover
        pass
    return True


def _children(obj):
    """(name, value) of an object's or a dict's entries, in a fixed order."""
    if isinstance(obj, dict):
        return sorted(obj.items())
    skip = set()
    for c in type(obj).__mro__:
        skip.update(getattr(c, "CHECKPOINT_EXCLUDE", ()))
    return [(k, v) for k, v in sorted(vars(obj).items()) if k not in skip]


def collect(roots: dict):
    """Walk ``roots`` ({name: object}): ({path: array}, {path: scalar}, {path: first path})."""
    arrays, scalars, aliases = {}, {}, {}
    seen_arrays: dict[int, str] = {}
    seen_objects: set[int] = set()

    def walk(obj, prefix):
        for key, value in _children(obj):
            if not isinstance(key, str) or "/" in key:
                continue
            path = f"{prefix}/{key}"
            if isinstance(value, np.ndarray):
                first = seen_arrays.get(id(value))
                if first is None:
                    seen_arrays[id(value)] = path
                    arrays[path] = value
                else:
                    aliases[path] = first
            elif _is_scalar(value):
                scalars[path] = value.item() if isinstance(value, np.generic) else value
            elif isinstance(value, dict) and all(isinstance(k, str) for k in value):
                scalars[path + "/@dict"] = True
                walk(value, path)
            elif _walkable(value) and id(value) not in seen_objects:
                seen_objects.add(id(value))
                walk(value, path)

    for name, obj in roots.items():
        seen_objects.add(id(obj))
        walk(obj, name)
    return arrays, scalars, aliases


def _digest(value) -> str:
    """SHA-256 of a dataset's contents as written and as read back: a string's UTF-8 bytes
    (h5py returns bytes), an array's dtype, shape and bytes."""
    if isinstance(value, str):
        value = value.encode()
    if isinstance(value, bytes):
        return hashlib.sha256(value).hexdigest()
    a = np.ascontiguousarray(value)
    h = hashlib.sha256(f"{a.dtype.str}{a.shape}".encode())
    h.update(a.reshape(-1).view(np.uint8).data)
    return h.hexdigest()


def _list_digest(digests: dict) -> str:
    return hashlib.sha256("\n".join(f"{k} {v}" for k, v in sorted(digests.items()))
                          .encode()).hexdigest()


def write(path: Path, roots: dict, meta: dict) -> None:
    """Write a checkpoint of ``roots`` with ``meta`` (JSON-able) atomically at ``path``,
    every dataset with its digest. A failed write (disk full, a file-size limit) removes the
    temporary file and raises OutputWriteFailed: the previous checkpoint stays."""
    import h5py
    arrays, scalars, aliases = collect(roots)
    tmp = path.with_name(path.name + ".tmp")
    digests = {}
    try:
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["version"] = __version__
            # JSON as string datasets (attributes are limited to 64 kB)
            texts = {"meta": json.dumps(meta, allow_nan=True),
                     "scalars": json.dumps(scalars, allow_nan=True),
                     "aliases": json.dumps(aliases)}
            for name, text in texts.items():
                f.create_dataset(name, data=text).attrs["sha256"] = digests[name] = \
                    _digest(text)
            g = f.create_group("arrays")
            for p, a in arrays.items():
                g.create_dataset(p, data=a).attrs["sha256"] = digests[f"arrays/{p}"] = \
                    _digest(a)
            f.attrs["sha256"] = _list_digest(digests)
            f.flush()
            os.fsync(f.id.get_vfd_handle())
        os.replace(tmp, path)
    except (OSError, RuntimeError) as exc:       # h5py reports a failed write as either
        tmp.unlink(missing_ok=True)
        raise OutputWriteFailed(f"writing the checkpoint {path} failed ({exc}); the previous "
                                "checkpoint is kept") from None


@dataclasses.dataclass
class Checkpoint:
    path: Path
    meta: dict
    scalars: dict
    aliases: dict
    arrays: dict

    @property
    def t(self) -> float:
        return float(self.meta["t"])

    @property
    def step(self) -> int:
        return int(self.meta["step"])


def read(path: Path) -> Checkpoint:
    """Read a checkpoint; a missing, unreadable or foreign file is a CaseError (exit 2)."""
    import h5py
    path = Path(path)
    if not path.exists():
        raise CaseError(f"no checkpoint {CHECKPOINT_FILE} in {str(path.parent)!r}: the run "
                        "wrote none (time.checkpoint_interval = 0, or it stopped before the "
                        "first)")
    try:
        with h5py.File(path, "r") as f:
            fmt = int(f.attrs.get("format", -1))
            if fmt != FORMAT:
                raise CaseError(f"{path.name}: not an iceload checkpoint of format {FORMAT}"
                                + (" (format 1, written by an earlier iceload without digests, "
                                   "cannot be verified)" if fmt == 1 else ""))
            version = str(f.attrs.get("version", "?"))
            if version != __version__:
                raise CaseError(f"{path.name} was written by iceload {version}; this is "
                                f"{__version__}: a checkpoint resumes only with the code that "
                                "wrote it")
            data = {}
            f.visititems(lambda name, obj: data.__setitem__(name, obj)
                         if isinstance(obj, h5py.Dataset) else None)
            digests = {}
            for name, ds in sorted(data.items()):
                value = ds[()]
                digests[name] = _digest(value)
                if ds.attrs.get("sha256") != digests[name]:
                    raise CaseError(f"{path} is damaged: dataset {name!r} does not match its "
                                    "SHA-256 (a changed byte); it cannot be resumed from")
                data[name] = value
            if f.attrs.get("sha256") != _list_digest(digests):
                raise CaseError(f"{path} is damaged: its datasets are not those it was written "
                                "with (one removed, added or renamed)")
            meta = json.loads(data["meta"])
            scalars = json.loads(data["scalars"])
            aliases = json.loads(data["aliases"])
            arrays = {k[len("arrays/"):]: v for k, v in data.items() if k.startswith("arrays/")}
    except CaseError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise CaseError(f"{path}: cannot read the checkpoint ({exc})") from None
    return Checkpoint(path, meta, scalars, aliases, arrays)


def _navigate(roots, path):
    """(container, key) of ``path`` (root/attr/.../key) in the fresh run's objects."""
    parts = path.split("/")
    obj = roots[parts[0]]
    for p in parts[1:-1]:
        obj = obj[p] if isinstance(obj, dict) else getattr(obj, p)
    return obj, parts[-1]


def _get(container, key):
    if isinstance(container, dict):
        return container.get(key)
    return getattr(container, key, None)


def _set(container, key, value):
    if isinstance(container, dict):
        container[key] = value
    else:
        setattr(container, key, value)


def restore(roots: dict, ckpt: Checkpoint) -> None:
    """Put the checkpoint's values into a freshly built run's objects (same case)."""
    try:
        # dicts first (a dict the run builds lazily may not hold all its keys yet)
        for path in sorted(p for p in ckpt.scalars if p.endswith("/@dict")):
            c, k = _navigate(roots, path[:-len("/@dict")])
            if _get(c, k) is None:
                _set(c, k, {})
        for path, value in ckpt.scalars.items():
            if path.endswith("/@dict"):
                continue
            c, k = _navigate(roots, path)
            if isinstance(_get(c, k), tuple) and isinstance(value, list):
                value = tuple(value)
            _set(c, k, value)
        for path, value in ckpt.arrays.items():
            c, k = _navigate(roots, path)
            cur = _get(c, k)
            if (isinstance(cur, np.ndarray) and cur.shape == value.shape
                    and cur.dtype == value.dtype and cur.flags.writeable):
                np.copyto(cur, value)
            else:
                _set(c, k, np.ascontiguousarray(value))
        for path, first in ckpt.aliases.items():
            c, k = _navigate(roots, path)
            fc, fk = _navigate(roots, first)
            _set(c, k, _get(fc, fk))
    except (AttributeError, KeyError, TypeError) as exc:
        raise CaseError(f"{ckpt.path}: does not fit this run's objects ({exc}); it was "
                        "written for another case or code") from None


# the keys a resumed run may change (the rest must be the checkpoint's case)
RESUME_KEYS = ("time.end", "time.max_steps", "time.checkpoint_interval")


def _neutral(case: CaseConfig) -> str:
    """The run's identity (config.loader.run_identity) with the keys a resume may change set
    to fixed values."""
    return run_identity(with_overrides(case, {"time.end": 1.0, "time.max_steps": 0,
                                              "time.checkpoint_interval": 0.0}))


def resume_case(out_dir, overrides=None):
    """(case, checkpoint) to continue the run in ``out_dir``: the checkpoint's case with
    ``overrides`` (only RESUME_KEYS). CaseError (exit 2) when there is no usable checkpoint,
    an override is not allowed, or the checkpoint is at or past the new end time."""
    out = Path(out_dir)
    overrides = dict(overrides or {})
    bad = sorted(k for k in overrides if k not in RESUME_KEYS)
    if bad:
        raise CaseError(f"--resume: {', '.join(bad)} cannot change on resume (only "
                        f"{', '.join(RESUME_KEYS)}): the run so far was computed with the "
                        "checkpoint's case")
    ckpt = read(out / CHECKPOINT_FILE)
    data = apply_overrides(tomllib.loads(ckpt.meta["case_toml"]), overrides)
    case = validate_case(data)
    done = _completed_end(out)
    if done is not None and case.time.end <= done * (1.0 + 1e-12):
        raise CaseError(f"the run in {str(out)!r} is completed (to t = {done:.6g} s): nothing "
                        f"to resume; to run it on, give a later end, e.g. --set "
                        f"time.end={2 * done:g}")
    if ckpt.t >= case.time.end * (1.0 - 1e-12):
        raise CaseError(f"the checkpoint in {str(out)!r} is at t = {ckpt.t:.6g} s, the case "
                        f"ends at time.end = {case.time.end:g} s: give a later end, e.g. "
                        f"--set time.end={2 * case.time.end:g}")
    return case, ckpt


def _completed_end(out: Path):
    """The end time of the completed run whose summary is in ``out``, else None."""
    try:
        s = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(s, dict) or s.get("status") != "completed":
        return None
    end = s.get("end_time")
    return float(end) if isinstance(end, (int, float)) else None


def compatible_checkpoint(case: CaseConfig, out_dir):
    """The checkpoint in ``out_dir`` if it can continue ``case`` (same case up to RESUME_KEYS,
    same code, before the case's end), else None (a study resumes killed runs by this)."""
    path = Path(out_dir) / CHECKPOINT_FILE
    if not path.exists():
        return None
    try:
        ckpt = read(path)
        old = validate_case(tomllib.loads(ckpt.meta["case_toml"]))
    except (CaseError, KeyError, ValueError):
        return None
    if _neutral(old) != _neutral(case) or ckpt.t >= case.time.end * (1.0 - 1e-12):
        return None
    return ckpt
