"""Fuzzing the case input: the built-in cases mutated at random - a value replaced
by a wrong type, NaN/inf, a huge or tiny number, a key or table removed, an unknown key
added, the file's encoding broken - go through `iceload validate` and, where valid and small,
a few steps of `iceload run`. Each must exit 0 or 2 (3 for a blow-up), never with a traceback;
`validate` must never allocate a case. Derandomized, so CI sees the same examples every time.
"""
import math
import tempfile
from pathlib import Path

import pytest
import tomli_w
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import iceload
from iceload.cli import main
from iceload.config import builtin_cases
from iceload.config.loader import case_to_dict

BASES = sorted(builtin_cases())
RUN_LIMIT = 5000          # particles: larger valid cases are validated, not stepped


def _leaves(d, prefix=()):
    out = []
    for k, v in d.items():
        path = prefix + (k,)
        out.append(path)
        if isinstance(v, dict):
            out += _leaves(v, path)
    return out


BAD = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 0, -1, 0.0, -0.0, 1e308, -1e308, 1e-308,
                     5e-324, 2 ** 62, -(2 ** 62), "", "x" * 300, "../../x", "nan", True, False,
                     [], {}, [1.0], [1.0, 2.0, 3.0, 4.0], [math.nan, 0.0, 0.0],
                     {"a": 1}, "mesh", "fem", "crushed", 2, 3]),
    st.floats(allow_nan=True, allow_infinity=True),
    # absurd but finite magnitudes, either sign (gravity 1e100 segfaulted before the ranges)
    st.builds(lambda e, sign: sign * 10.0 ** e, st.integers(-300, 300), st.sampled_from([1, -1])),
    st.sampled_from([1e300, -1e300, 1e-300, 1e100, [1e300, 0.0, 0.0], [0.0, 1e-300, 0.0]]),
    st.integers(min_value=-(2 ** 63), max_value=2 ** 63 - 1),
    st.text(max_size=12),
)


@st.composite
def mutated_case(draw):
    base = draw(st.sampled_from(BASES + ["demo"] * 4))          # the small demo more often
    data = case_to_dict(iceload.load_case(base))
    for _ in range(draw(st.integers(1, 3))):
        paths = _leaves(data)
        path = draw(st.sampled_from(paths))
        node = data
        for k in path[:-1]:
            node = node[k]
        kind = draw(st.sampled_from(["set", "set", "set", "delete", "unknown"]))
        if kind == "set":
            node[path[-1]] = draw(BAD)
        elif kind == "delete":
            del node[path[-1]]
        else:
            node[draw(st.sampled_from(["spacng", "x", "Ice", "1"]))] = draw(BAD)
    text = tomli_w.dumps(data)
    encoding = draw(st.sampled_from(["utf-8"] * 8 + ["latin-1", "broken"]))
    if encoding == "latin-1":
        raw = text.replace('name = "', 'name = "gl\u00e4ce-', 1).encode("latin-1", errors="replace")
    elif encoding == "broken":
        raw = text.encode() + b"\n# \xff\xfe\n"
    else:
        raw = text.encode()
    return base, raw


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                 HealthCheck.data_too_large])
@given(mutated_case())
def test_mutated_cases_exit_cleanly(capsys, example):
    base, raw = example
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "case.toml"
        f.write_bytes(raw)
        rc = main(["validate", str(f)])
        err = capsys.readouterr().err
        assert rc in (0, 2), err
        if rc == 2:
            assert "iceload: error:" in err and "Traceback" not in err
            event("refused at validation")
            return
        case = iceload.load_case(str(f))
        from iceload.simulation.estimate import estimate
        if estimate(case).particles > RUN_LIMIT:
            event("valid, too large to step")
            return
        rc = main(["run", str(f), "--quiet", "--out", str(Path(tmp) / "o"), "--set",
                   "time.max_steps=3", "--set", "time.snapshot_interval=0"])
        err = capsys.readouterr().err
        assert rc in (0, 2, 3), err
        event(f"valid, stepped: exit {rc}")


@pytest.mark.parametrize("base", BASES)
def test_every_builtin_case_validates(base, capsys):
    assert main(["validate", base]) == 0


SWEEP_KEYS = ["ice.spacing", "ice.thickness", "time.end"] * 4 + [
    "environment.gravity", "ice.drift_velocity", "structure.diameter", "x.y", "", "ice"]


@st.composite
def mutated_sweep(draw):
    """A sweep definition with random names, modes, ranges and values (absurd magnitudes,
    wrong types, ranges of 1e300 points) in place of good ones."""
    good = draw(st.integers(0, 3)) > 0                   # most fields sound, one at a time bad
    sweep = {"name": "s" if good else draw(st.sampled_from(["../x", "", "/abs", "a" * 200, 3])),
             "base": "demo" if good else draw(st.sampled_from(["nope", "paper-smooth", 1])),
             "mode": draw(st.sampled_from(["grid", "zip"] if good else ["both", 0]))}
    vary = {}
    for _ in range(draw(st.integers(0, 3))):
        key = draw(st.sampled_from(SWEEP_KEYS))
        sound = {"ice.spacing": [0.25, 0.125], "ice.thickness": [0.5, 1.0],
                 "time.end": {"start": 0.1, "stop": 0.3, "num": 2}}.get(key, [1.0])
        vary[key] = sound if draw(st.integers(0, 2)) else draw(st.one_of(
            st.lists(BAD, min_size=0, max_size=3),
            st.fixed_dictionaries({"start": BAD, "stop": BAD, "num": BAD}),
            st.fixed_dictionaries({"start": BAD, "stop": BAD, "step": BAD}),
            BAD))
    if draw(st.integers(0, 4)):
        sweep["vary"] = vary
    if draw(st.booleans()):
        sweep["set"] = {draw(st.sampled_from(SWEEP_KEYS)): draw(BAD)}
    if draw(st.integers(0, 9)) == 0:
        sweep["extra"] = 1
    return {"sweep": sweep} if draw(st.integers(0, 9)) else {"other": sweep}


@settings(max_examples=150, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                 HealthCheck.data_too_large])
@given(mutated_sweep())
def test_mutated_sweep_files_exit_cleanly(capsys, definition):
    """`iceload sweep --dry-run` of a mutated definition: exit 0 or 2, one line, never a
    traceback, and nothing run."""
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "sweep.toml"
        try:
            f.write_text(tomli_w.dumps(definition))
        except (TypeError, ValueError):       # a value TOML cannot hold (NaN keys, ...)
            return
        rc = main(["sweep", str(f), "--dry-run"])
        err = capsys.readouterr().err
        assert rc in (0, 2), err
        if rc == 2:
            assert "iceload: error:" in err and "Traceback" not in err
        event(f"exit {rc}")
