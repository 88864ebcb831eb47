"""Checkpoint and restart: a run stopped at t1 and resumed to t2 writes the same
loads.csv, energy.csv and local_pressure.csv, byte for byte, as one run straight to t2 (same
threads); a SIGKILL while a checkpoint is written leaves the previous one usable; a checkpoint
that does not fit is refused with exit 2."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import iceload
from iceload.cli import main
from iceload.errors import CaseError, RunInterrupted
from iceload.simulation import checkpoint
from iceload.simulation.checkpoint import compatible_checkpoint, resume_case
from iceload.simulation.runner import run_case

# 16 x 16 x 2 particles on the smooth column, about 950 steps; no ramp, so that by the stop
# the ice is crushing (failed particles) and the neighbour list has been rebuilt
SMALL = {"ice.spacing": 0.25, "time.end": 0.03, "time.ramp": 0.0,
         "time.checkpoint_interval": 0.01, "time.snapshot_interval": 0.01,
         "time.output_interval": 5e-4}
ROW_FILES = ("loads.csv", "energy.csv", "local_pressure.csv", "structure.csv")
# what may differ between a resumed and a straight run: timings and the seals over them
VARYING = {"wall_time_s", "particle_steps_per_s", "outputs_sha256", "summary_sha256",
           "resumed_at", "threads_chosen", "threads_requested", "threads_at_end",
           "thread_switches", "seconds_per_step_by_threads", "thread_periods"}


def _same_outputs(a, b):
    for name in ROW_FILES:
        fa, fb = a / name, b / name
        assert fa.exists() == fb.exists(), name
        if fa.exists():
            assert fa.read_bytes() == fb.read_bytes(), f"{name} differs"
    sa = json.loads((a / "summary.json").read_text())
    sb = json.loads((b / "summary.json").read_text())
    for k in sa.keys() - VARYING:
        assert sa[k] == sb[k], k
    frames = lambda d: sorted(p.name for p in (d / "vtk").glob("*"))   # noqa: E731
    assert frames(a) == frames(b)


def _stop_and_resume(case_name, overrides, tmp_path, stop_at):
    straight = tmp_path / "straight"
    part = tmp_path / "part"
    run_case(iceload.load_case(case_name, overrides), straight, threads=1)
    stopped = run_case(iceload.load_case(case_name, {**overrides, "time.max_steps": stop_at}),
                       part, threads=1)
    assert stopped.summary["status"] == "stopped" and stopped.summary["steps"] == stop_at
    assert stopped.summary["failed_fraction"] > 0.0          # the resume starts mid-crushing
    case, ckpt = resume_case(part, {"time.max_steps": 0})
    assert ckpt.step == stop_at and ckpt.meta["reason"] == "stopped"
    resumed = run_case(case, part, threads=1, resume=ckpt)
    assert resumed.summary["status"] == "completed"
    assert resumed.summary["resumed_at"] == [ckpt.t]
    _same_outputs(straight, part)
    return resumed


@pytest.mark.parametrize("method", ["symmetric", "total_lagrangian", "mls", "fem"])
def test_stopped_and_resumed_equals_straight_through(method, tmp_path):
    r = _stop_and_resume("demo", {**SMALL, "method.name": method}, tmp_path, stop_at=600)
    assert r.summary["end_time"] == pytest.approx(SMALL["time.end"])


def test_total_lagrangian_reference_updates_resume_exactly(tmp_path):
    """The moved reference (positions, volumes, bonds) comes back: with a threshold of 0.2 %
    strain the crushing ice re-references before the stop and after it."""
    tl = {**SMALL, "method.name": "total_lagrangian",
          "method.total_lagrangian.reference_update": 0.002}
    r = _stop_and_resume("demo", tl, tmp_path, stop_at=600)
    before = run_case(iceload.load_case("demo", {**tl, "time.max_steps": 600}),
                      tmp_path / "before", threads=1).summary["reference_updates"]
    assert 0 < before < r.summary["reference_updates"]


@pytest.mark.parametrize("method", ["mls", "fem"])
def test_half_model_resumes_exactly(method, tmp_path):
    """A symmetry plane: the run's State arrays are views of the formulation's, which hold
    the mirror particles too (sph/symmetry.py); both come back in place."""
    _stop_and_resume("demo", {**SMALL, "method.name": method, "case.symmetry": "xz"},
                     tmp_path, stop_at=600)


def test_fem_mass_scaling_resumes_exactly(tmp_path):
    """The added masses (solver and nodal) come back: a floor of 0.95 dx scales the elements
    the crushing has shortened by the stop."""
    r = _stop_and_resume("demo", {**SMALL, "method.name": "fem",
                                  "method.fem.mass_scaling": 0.95}, tmp_path, stop_at=900)
    import csv
    with open(tmp_path / "part" / "energy.csv") as f:
        rows = list(csv.DictReader(f))
    before = [float(row["added_mass"]) for row in rows
              if float(row["time"]) <= r.summary["resumed_at"][0]]
    assert before[-1] > 0.0                     # mass had been added when the run stopped


def test_beam_column_with_add_ons_resumes_exactly(tmp_path):
    """The beam's own state and the add-on mesh's face and panel records (the pyramids'
    tips lie half a spacing off the lattice: first contact at 0.07 s)."""
    _stop_and_resume("demo-pyramids", {**SMALL, "structure.model": "beam", "time.end": 0.1},
                     tmp_path, stop_at=2900)


def test_oscillator_and_moving_structure_resume_exactly(tmp_path):
    """The oscillator's own state (its displacement, velocity and peaks, plain numbers of the
    structure) and the pose the contact reads; a rigid column moved through still ice."""
    r = _stop_and_resume("demo", {**SMALL, "structure.model": "oscillator",
                                  "structure.oscillator.mass": 2.0e4,
                                  "ice.rate.law": "maattanen"}, tmp_path / "osc",
                         stop_at=900)
    assert r.summary["oscillator"]["peak_displacement_m"] > 0.0
    assert r.summary["rate_law"]["factor_max"] >= 1.0          # its extremes survive too
    r = _stop_and_resume("demo", {**SMALL, "ice.drift_velocity": [0.0, 0.0, 0.0],
                                  "structure.motion.velocity": [-1.5, 0.0, 0.0]},
                         tmp_path / "moving", stop_at=900)
    assert r.summary["motion"]["displacement_m"][0] == pytest.approx(-1.5 * 0.03)


def test_finished_run_extended_equals_run_to_the_later_end(tmp_path):
    """--resume DIR --set time.end=T2 continues from the last periodic checkpoint (taken
    after a full step, not the shortened last one), as a run straight to T2 would."""
    a, b = tmp_path / "to-t2", tmp_path / "to-t1"
    run_case(iceload.load_case("demo", {**SMALL, "time.end": 0.04}), a, threads=1)
    run_case(iceload.load_case("demo", SMALL), b, threads=1)
    rc = main(["run", "--quiet", "--threads", "1", "--resume", str(b),
               "--set", "time.end=0.04"])
    assert rc == 0
    _same_outputs(a, b)


def test_resume_of_a_completed_run_is_refused_unless_it_runs_on(tmp_path, capsys):
    """A completed run's last checkpoint is its last periodic one, before the end: --resume
    without a later end re-ran that stretch silently. It is refused, naming time.end; the
    files stay as they were."""
    b = tmp_path / "done"
    run_case(iceload.load_case("demo", SMALL), b, threads=1)
    rows = (b / "loads.csv").read_bytes()
    assert main(["run", "--quiet", "--resume", str(b)]) == 2
    assert "is completed" in capsys.readouterr().err
    assert main(["run", "--quiet", "--resume", str(b), "--set", "time.end=0.03"]) == 2
    assert (b / "loads.csv").read_bytes() == rows


def test_sigint_raises_run_interrupted_after_writing_a_checkpoint(tmp_path, monkeypatch):
    """Ctrl-C in a loop of runs: the run writes its outputs and a stop checkpoint and raises
    RunInterrupted (a KeyboardInterrupt), so the loop stops; resuming gives the straight run."""
    from iceload.sph.solver import SPHSolver
    original = SPHSolver.step

    def step(self, state, control, dt):
        original(self, state, control, dt)
        if state.step == 500:
            os.kill(os.getpid(), signal.SIGINT)       # as a terminal would
    monkeypatch.setattr(SPHSolver, "step", step)
    part = tmp_path / "part"
    with pytest.raises(KeyboardInterrupt) as info:
        run_case(iceload.load_case("demo", SMALL), part, threads=1)
    exc = info.value
    assert isinstance(exc, RunInterrupted) and exc.exit_code == 130
    assert exc.result.summary["status"] == "interrupted" and exc.result.summary["steps"] == 500
    assert json.loads((part / "summary.json").read_text())["status"] == "interrupted"
    monkeypatch.setattr(SPHSolver, "step", original)
    case, ckpt = resume_case(part)
    assert ckpt.step == 500 and ckpt.meta["reason"] == "interrupted"
    run_case(case, part, threads=1, resume=ckpt)
    run_case(iceload.load_case("demo", SMALL), tmp_path / "straight", threads=1)
    _same_outputs(tmp_path / "straight", part)


def _cli(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "iceload.cli", *args],
                            stderr=subprocess.PIPE, text=True, **kw)


def test_sigterm_then_resume_from_the_shell(tmp_path):
    """A batch job ended by SIGTERM (exit 143) and resubmitted with --resume."""
    part = tmp_path / "part"
    sets = [a for k, v in {**SMALL, "time.end": 0.06}.items() for a in ("--set", f"{k}={v}")]
    proc = _cli("run", "--quiet", "--threads", "1", "--out", str(part), *sets)
    loads = part / "loads.csv"
    deadline = time.time() + 300
    while time.time() < deadline and (not loads.exists()
                                      or len(loads.read_text().splitlines()) < 12):
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=300)
    err = proc.stderr.read()
    if proc.returncode == 0:
        pytest.skip("the run finished before the signal arrived")
    assert proc.returncode == 143, err
    assert "--resume" in err
    assert checkpoint.read(part / checkpoint.CHECKPOINT_FILE).meta["reason"] == "terminated"
    assert main(["run", "--quiet", "--threads", "1", "--resume", str(part)]) == 0
    run_case(iceload.load_case("demo", {**SMALL, "time.end": 0.06}), tmp_path / "straight",
             threads=1)
    _same_outputs(tmp_path / "straight", part)


def test_sigkill_while_writing_a_checkpoint_leaves_the_previous_one(tmp_path):
    """The process dies (SIGKILL) half way through writing its second checkpoint: the first
    stays whole (the new one was going to a temporary file) and the run resumes from it."""
    part = tmp_path / "part"
    script = textwrap.dedent(f"""
        import os, signal, h5py, iceload
        from iceload.simulation.runner import run_case
        writes = {{"files": 0, "datasets": 0}}
        real_file, real_create = h5py.File, h5py.Group.create_dataset
        def counting_file(*a, **k):
            writes["files"] += 1
            return real_file(*a, **k)
        def dying_create(self, *a, **k):
            if writes["files"] >= 2:
                writes["datasets"] += 1
                if writes["datasets"] == 20:       # some arrays written, most not
                    os.kill(os.getpid(), signal.SIGKILL)
            return real_create(self, *a, **k)
        h5py.File = counting_file
        h5py.Group.create_dataset = dying_create
        run_case(iceload.load_case("demo", {SMALL!r}), {str(part)!r}, threads=1)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    assert (part / (checkpoint.CHECKPOINT_FILE + ".tmp")).exists()     # the torn one
    ckpt = checkpoint.read(part / checkpoint.CHECKPOINT_FILE)           # the whole one
    assert ckpt.t == pytest.approx(0.01, abs=2e-4)
    case, ckpt = resume_case(part)
    run_case(case, part, threads=1, resume=ckpt)
    run_case(iceload.load_case("demo", SMALL), tmp_path / "straight", threads=1)
    _same_outputs(tmp_path / "straight", part)


@pytest.fixture(scope="module")
def stopped_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ck") / "run"
    run_case(iceload.load_case("demo", {**SMALL, "time.max_steps": 60}), out, threads=1)
    return out


def test_resume_refuses_a_changed_case(stopped_run, capsys):
    rc = main(["run", "--quiet", "--resume", str(stopped_run), "--set", "ice.spacing=0.2"])
    assert rc == 2
    assert "cannot change on resume" in capsys.readouterr().err


def test_resume_refuses_an_end_already_reached(stopped_run):
    with pytest.raises(CaseError, match="give a later end"):
        resume_case(stopped_run, {"time.end": 1e-4})


def test_resume_without_a_checkpoint_exits_2(tmp_path, capsys):
    run_case(iceload.load_case("demo", {**SMALL, "time.end": 0.002,
                                        "time.checkpoint_interval": 0.0}), tmp_path / "r")
    assert main(["run", "--quiet", "--resume", str(tmp_path / "r"),
                 "--set", "time.end=0.01"]) == 2
    assert "no checkpoint" in capsys.readouterr().err


def test_resume_refuses_rows_changed_since_the_checkpoint(tmp_path):
    out = tmp_path / "r"
    run_case(iceload.load_case("demo", {**SMALL, "time.max_steps": 60}), out)
    loads = out / "loads.csv"
    loads.write_text(loads.read_text().replace("0,0,0", "9,9,9", 1))
    case, ckpt = resume_case(out, {"time.max_steps": 0})
    with pytest.raises(CaseError, match="loads.csv was changed"):
        run_case(case, out, resume=ckpt)


def test_a_torn_checkpoint_file_is_refused(tmp_path):
    f = tmp_path / checkpoint.CHECKPOINT_FILE
    f.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
    with pytest.raises(CaseError, match="cannot read the checkpoint"):
        checkpoint.read(f)


def test_checkpoint_of_another_version_is_refused(stopped_run, monkeypatch):
    monkeypatch.setattr(checkpoint, "__version__", "0.0.0-other")
    with pytest.raises(CaseError, match="written by iceload"):
        checkpoint.read(stopped_run / checkpoint.CHECKPOINT_FILE)


def test_compatible_checkpoint_is_what_a_study_resumes(stopped_run):
    same = iceload.load_case("demo", SMALL)               # max_steps may differ
    assert compatible_checkpoint(same, stopped_run) is not None
    other = iceload.load_case("demo", {**SMALL, "ice.material.density": 910.0})
    assert compatible_checkpoint(other, stopped_run) is None


def test_walk_saves_every_array_and_restores_aliases():
    """The walker behind the checkpoint: arrays, scalars and dicts of iceload objects, one
    array seen twice restored as one object."""
    from iceload.simulation.load_history import LoadHistory
    h = LoadHistory(0.02, 0.1, 0.1)
    h.record(1e-3, 1e-3, np.array([1.0, 2.0, 0, 0, 0, 0]), 0.5, 0.0, 0.1)
    shared = np.arange(3.0)
    roots = {"h": h, "d": {"a": shared, "b": shared, "x": 1.5}}
    arrays, scalars, aliases = checkpoint.collect(roots)
    assert "h/_rows/data" in arrays and scalars["h/_rows/n"] == 1
    assert aliases == {"d/b": "d/a"} and scalars["d/x"] == 1.5
    fresh = {"h": LoadHistory(0.02, 0.1, 0.1), "d": {"a": np.zeros(3), "b": np.zeros(3)}}
    ck = checkpoint.Checkpoint(None, {}, scalars, aliases, {k: v.copy() for k, v in
                                                           arrays.items()})
    checkpoint.restore(fresh, ck)
    assert fresh["h"].steps == 1 and fresh["h"].first_contact == h.first_contact
    assert fresh["d"]["b"] is fresh["d"]["a"] and fresh["d"]["x"] == 1.5
    np.testing.assert_array_equal(fresh["h"]._rows.view(), h._rows.view())


def test_the_thread_count_changes_no_bit(tmp_path, monkeypatch):
    """What the thread governor relies on: 1 thread, 2 threads, and a run that switches
    between them every few steps write the same rows (every reduction has a fixed order)."""
    import numba
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one CPU: nothing to switch between")
    import iceload.simulation.threads as th
    case = iceload.load_case("demo", SMALL)
    run_case(case, tmp_path / "one", threads=1)
    run_case(case, tmp_path / "two", threads=2)
    monkeypatch.setattr(th, "PERIOD_S", 0.0)       # a period every MIN_STEPS steps
    monkeypatch.setattr(th, "BETTER", 10.0)        # every probe "wins": switch, switch back
    switching = run_case(case, tmp_path / "auto", threads=None)
    assert switching.summary["thread_switches"] >= 4
    _same_outputs(tmp_path / "one", tmp_path / "two")
    _same_outputs(tmp_path / "one", tmp_path / "auto")


@pytest.mark.slow
@pytest.mark.parametrize("method", ["symmetric", "mls", "total_lagrangian"])
def test_compiled_in_the_process_or_loaded_from_the_cache_the_same_bits(method, tmp_path):
    """A resumed run usually loads its kernels from Numba's cache, the run it continues may
    have compiled them: both must compute the same bits. Two processes on one fresh cache
    folder, the first compiling every kernel, the second loading them, write the same rows."""
    case = {"ice.spacing": 0.25, "time.end": 0.06, "time.ramp": 0.0, "time.output_interval": 5e-4,
            "time.snapshot_interval": 0.0, "method.name": method}
    script = ("import sys, iceload; from iceload.simulation.runner import run_case; "
              f"run_case(iceload.load_case('demo', {case!r}), sys.argv[1], threads=1)")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    for name in ("compiled", "loaded"):
        proc = subprocess.run([sys.executable, "-c", script, str(tmp_path / name)], env=env,
                              capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr[-2000:]
    _same_outputs(tmp_path / "compiled", tmp_path / "loaded")


def _flip_byte(path, dataset, index=3):
    """Flip one byte inside ``dataset``'s stored data (contiguous: its file offset)."""
    import h5py
    with h5py.File(path, "r") as f:
        ds = f[dataset]
        offset = ds.id.get_offset()
        assert offset is not None and ds.nbytes > index
    with open(path, "r+b") as fh:
        fh.seek(offset + index)
        b = fh.read(1)
        fh.seek(offset + index)
        fh.write(bytes([b[0] ^ 0x10]))


def test_a_flipped_byte_in_a_checkpoint_is_refused(stopped_run, tmp_path, capsys):
    """A flipped byte in the load history resumed to "completed" with a 1.55e302 N peak, one
    in a stress to rows that differ from a straight run: every dataset carries its SHA-256,
    and a damaged one is named and refused (exit 2)."""
    import h5py
    import shutil
    with h5py.File(stopped_run / checkpoint.CHECKPOINT_FILE, "r") as f:
        names = []
        f["arrays"].visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset)
                               and o.nbytes > 8 else None)
    history = next(n for n in names if n.startswith("history/"))
    stress = next(n for n in names if n.startswith("state/") and "stress" in n)
    for name in (history, stress):
        run = tmp_path / name.replace("/", "_")
        shutil.copytree(stopped_run, run)
        _flip_byte(run / checkpoint.CHECKPOINT_FILE, f"arrays/{name}")
        assert main(["run", "--quiet", "--resume", str(run), "--set", "time.max_steps=0"]) == 2
        err = capsys.readouterr().err
        assert "is damaged" in err and f"arrays/{name}" in err
        assert compatible_checkpoint(iceload.load_case("demo", SMALL), run) is None
    run = tmp_path / "removed"
    shutil.copytree(stopped_run, run)
    with h5py.File(run / checkpoint.CHECKPOINT_FILE, "r+") as f:
        del f[f"arrays/{history}"]
    with pytest.raises(CaseError, match="not those it was written with"):
        checkpoint.read(run / checkpoint.CHECKPOINT_FILE)


def _limited(limit_bytes):
    """A child process whose files may not grow past ``limit_bytes`` (RLIMIT_FSIZE: a write
    past it fails with EFBIG, as on a full disk)."""
    import resource

    def cap():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return cap


def test_a_checkpoint_that_does_not_fit_keeps_the_previous_one(tmp_path):
    """A checkpoint write that fails (the disk full) gave two h5py tracebacks, a .tmp left and
    no summary. Now the previous checkpoint stays, the temporary file goes, the summary says
    write_failed and the exit is 4; with room again the run resumes to the straight rows."""
    part = tmp_path / "part"
    sets = [a for k, v in {**SMALL, "time.snapshot_interval": 0.0}.items()
            for a in ("--set", f"{k}={v}")]
    first = subprocess.run([sys.executable, "-m", "iceload.cli", "run", "--quiet", "--threads",
                            "1", "--out", str(part), *sets, "--set", "time.max_steps=400"],
                           capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    ck = part / checkpoint.CHECKPOINT_FILE
    t_first = checkpoint.read(ck).t
    size = ck.stat().st_size
    assert (part / "loads.csv").stat().st_size < size // 2
    proc = subprocess.run([sys.executable, "-m", "iceload.cli", "run", "--quiet", "--threads",
                           "1", "--resume", str(part), "--set", "time.max_steps=0"],
                          capture_output=True, text=True, timeout=600,
                          preexec_fn=_limited(size // 2))
    assert proc.returncode == 4, proc.stderr
    assert "writing the checkpoint" in proc.stderr and "the previous checkpoint is kept" \
        in proc.stderr and f"--resume {part}" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (part / (checkpoint.CHECKPOINT_FILE + ".tmp")).exists()
    assert checkpoint.read(ck).t == t_first
    assert json.loads((part / "summary.json").read_text())["status"] == "write_failed"
    assert main(["run", "--quiet", "--threads", "1", "--resume", str(part),
                 "--set", "time.max_steps=0"]) == 0
    run_case(iceload.load_case("demo", {**SMALL, "time.snapshot_interval": 0.0}),
             tmp_path / "straight", threads=1)
    _same_outputs(tmp_path / "straight", part)


def test_rows_that_do_not_fit_exit_4_naming_the_file(tmp_path):
    """A CSV row write that fails exited 2 ("bad input") with no path."""
    out = tmp_path / "r"
    proc = subprocess.run([sys.executable, "-m", "iceload.cli", "run", "demo", "--quiet",
                           "--out", str(out), "--set", "time.end=0.03",
                           "--set", "time.output_interval=1e-4",
                           "--set", "time.snapshot_interval=0",
                           "--set", "time.checkpoint_interval=0"],
                          capture_output=True, text=True, timeout=600,
                          preexec_fn=_limited(20_000))
    assert proc.returncode == 4, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "energy.csv" in proc.stderr or "loads.csv" in proc.stderr
    assert json.loads((out / "summary.json").read_text())["status"] == "write_failed"
