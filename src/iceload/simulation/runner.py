"""Runner: the time loop, the output schedule, writers, blow-up checks and the summary.

No numerics here: it calls the solver's step and reads the state.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._version import __version__
from ..config.loader import case_to_toml
from ..config.methods import method_spec
from ..config.schema import CaseConfig
from ..errors import (CaseError, OutputWriteFailed, RunInterrupted, SimulationBlowup,
                      SymmetryLost)
from ..io.base import Frame
from ..io.csv import EnergyWriter, LoadsWriter, StructureWriter, read_csv
from ..io.plots import plot_displacement, plot_loads
from ..io.vtk import VTKWriter
from ..model.builder import EJECTA_SPEED_FACTOR, EJECTA_SPEED_FLOOR, build
from ..model.model import ramp_integral
from ..motion.integrator import kinetic_energy, max_speed
from ..references import ISO_EDITION
from ..sph.formulations import make_formulation
from ..sph.solver import sph_solver
from .coupler import Coupler, rate_scaling
from .load_history import LoadHistory, contact_width, crushed_contact
from .local_pressure import LocalPressure
from .monitor import CHECK_EVERY, check_state, check_step
from .reference_loads import (crushing_references, crushing_summary, sloping_references,
                              structure_width)
from .run_folder import (acquire_output, clear_previous_run, previous_run, refuse_overwrite, seal,
                         write_json)
from .threads import ThreadGovernor


@dataclass
class RunResult:
    out_dir: Path
    summary: dict
    loads: dict = field(default_factory=dict)
    energy: dict = field(default_factory=dict)


class EnergyAccount:
    """Energy balance: KE + internal - KE0 = external work + contact work (J)."""

    def __init__(self, model, state, solver):
        self.model = model
        self.solver = solver
        self.kinetic0 = kinetic_energy(state.velocity, model.mass)

    def __call__(self, state) -> dict:
        ke = kinetic_energy(state.velocity, self.model.mass)
        terms = self.solver.energy_terms(state)
        if terms is None:
            internal = float(state.stress_work.sum())
            plastic = float(state.plastic_work.sum())
            crushed = float(state.crushed_work.sum())
            removed = 0.0
        else:           # FEM: element works, and the kinetic energy of eroded removed mass
            internal = terms["internal"]
            plastic = terms["plastic_work"]
            crushed = terms["crushed_work"]
            removed = terms["removed_kinetic"]
        internal += self.solver.viscous_dissipation
        wext = self.solver.work_external
        wc = self.solver.work_contact
        scale = max(self.kinetic0, ke, abs(internal), abs(wext), abs(wc), 1e-30)
        out = {"kinetic": ke, "internal": internal,
               "plastic_work": plastic, "contact_work": wc,
               "external_work": wext, "kinetic0": self.kinetic0,
               "balance_error": (ke + internal + removed - self.kinetic0 - wext - wc) / scale,
               "crushed_work": crushed, "crushing_work": plastic + crushed,
               "viscous_dissipation": self.solver.viscous_dissipation}
        if terms is not None:
            out.update(terms["extra"])
        return out


def _thread_count(threads) -> int:
    """The threads a run asked for ``threads`` gets: 1 to the machine's (Numba's) count."""
    import numba
    return max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS))


def _set_threads(threads):
    if threads:
        import numba
        numba.set_num_threads(_thread_count(threads))


def _thread_governor(threads) -> ThreadGovernor:
    """A fixed count when the caller gives one, else chosen while the run goes (threads.py)."""
    import numba
    most = numba.config.NUMBA_NUM_THREADS
    if threads:
        _set_threads(threads)
        return ThreadGovernor(1, set_threads=lambda n: None)      # inactive
    return ThreadGovernor(most)


class _Signals:
    """SIGINT and SIGTERM during a run: noted, and acted on at the start of the next step, so
    that the run stops at a step boundary (its state whole: the stop checkpoint can be
    resumed) within one step. A second SIGINT while the first is pending interrupts at once
    (KeyboardInterrupt, from wherever the interpreter is)."""

    def __init__(self):
        self.received = None

    def __call__(self, signum, frame):
        import signal
        if signum == signal.SIGINT and self.received is not None:
            raise KeyboardInterrupt
        self.received = signum


def preflight(case: CaseConfig, out: Path, threads=None, force: bool = False) -> None:
    """The checks of a case before anything is allocated (CaseError, exit 2): memory; the
    drive band against the sheet and the structure; unless ``force``, the disk, the work in
    particle-steps and a mesh's width (estimate.check_fits, reference_loads)."""
    from ..model.builder import check_drive_band
    from .estimate import check_fits, estimate
    from .reference_loads import check_mesh_width
    check_fits(estimate(case, threads), out, force=force)
    if not force:
        check_mesh_width(case)
    check_drive_band(case, structure_width(case)[0])


def run_case(case: CaseConfig, out_dir, progress: bool = False, threads=None,
             resume=None, overwrite: bool = False, force: bool = False) -> RunResult:
    """Run ``case`` into ``out_dir``. ``resume``: a checkpoint (checkpoint.read, of this
    case: see ``resume_case``) to continue from instead of starting at t = 0. A folder that
    holds a run (completed, stopped or killed) is refused (CaseError, exit 2) unless
    ``overwrite``: a run is never cleared without being asked. A case whose work exceeds
    estimate.MAX_WORK particle-steps, or whose frames and checkpoints do not fit on the disk,
    is refused unless ``force`` (a resumed run was accepted when it started); one that needs
    more memory than is available always is.

    A run stopped by SIGINT or SIGTERM writes its outputs (and a checkpoint) and then raises
    RunInterrupted (a KeyboardInterrupt) carrying the result, so that a loop of runs stops
    too; a blow-up raises SimulationBlowup after the same."""
    import signal
    import threading
    out = Path(out_dir)
    preflight(case, out, threads, force=force or resume is not None)
    lock = acquire_output(out)
    signals = _Signals()
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, signals)
    try:
        if resume is None:
            held = previous_run(out)
            if held is not None and not overwrite:
                raise refuse_overwrite(out, held)
            clear_previous_run(out)
        else:                                    # the summary of the run so far goes
            (out / "summary.json").unlink(missing_ok=True)
        result = _run_case(case, out, progress, threads, resume, signals)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        lock.unlink(missing_ok=True)
    status = result.summary["status"]
    if status in ("interrupted", "terminated"):
        raise RunInterrupted(result.summary["message"], result)
    return result


@dataclass
class _Loop:
    """The time loop's own state (saved in checkpoints with the rest)."""
    next_out: float
    next_snap: float
    next_checkpoint: float
    interval_sum: np.ndarray
    interval_time: float = 0.0
    last_row: np.ndarray = field(default_factory=lambda: np.zeros(6))
    shown_at: int = 0
    wall_before: float = 0.0          # wall time of the run before its last resume (s)
    dt0: float = 0.0
    resumed_at: list = field(default_factory=list)   # t of each checkpoint resumed from
    max_speed: float = 0.0            # the largest particle speed of the run so far (m/s)
    max_speed_time: float = 0.0       # ... and when (s)
    first_failure_time: float = -1.0  # the first output row with failed ice (s; -1: none yet)
    ice_sum: np.ndarray = field(default_factory=lambda: np.zeros(6))   # structure.csv's


def build_solver(case: CaseConfig):
    """(model, state, control, structure, solver) of the case's method, by its registry
    entry: an SPH formulation on the particle model, or a mesh method on the sheet's mesh."""
    spec = method_spec(case.method.name)
    if spec.is_sph:
        model, state, control, structure = build(case)
        solver = sph_solver(model, state, structure,
                            lambda m: make_formulation(spec.name, m, case.method),
                            case.method.neighbor_skin)
        return model, state, control, structure, solver
    from ..fem.builder import build_fem
    model, state, control, structure, mesh = build_fem(case)
    return model, state, control, structure, spec.load()(
        model, mesh, structure, **spec.options_from(case.method))


def _run_case(case: CaseConfig, out: Path, progress: bool = False, threads=None,
              resume=None, signals=None) -> RunResult:
    from . import checkpoint
    (out / "case.toml").write_text(case_to_toml(case))
    governor = _thread_governor(threads)
    wall0 = time.perf_counter()

    model, state, control, structure, solver = build_solver(case)
    cfl = case.time.cfl
    dt_stable = solver.stable_dt(state, cfl, max_speed(state.velocity))
    if not (math.isfinite(dt_stable) and dt_stable > 0.0):
        raise CaseError(f"the stable time step at t = 0 is {dt_stable!r} s: the case's "
                        "stiffness, density or drift cannot be integrated")
    width = structure_width(case, structure)       # what every reference is computed for
    coupler = Coupler(solver, structure, control, rate_scaling(case, model, control, width[0]))
    coupler.initialize(state, dt_stable)
    account = EnergyAccount(model, state, solver)

    references = crushing_references(case, width=width[0])
    pressure = LocalPressure(structure, out)
    loads_w = LoadsWriter(out)
    energy_w = EnergyWriter(out, solver.energy_columns)
    vtk_w = VTKWriter(out, structure, solver.vtk_cells) if case.time.snapshot_interval > 0 else None
    # the outputs and their cadences: rows every time.output_interval, frames every
    # time.snapshot_interval (at a row time); the local-pressure rows go with the panels
    # structure.csv where the structure moves: its motion and the ice's load on it
    structure_w = StructureWriter(out, structure.extra_columns) if structure.moves else None
    rows = [loads_w, energy_w] + ([structure_w] if structure_w is not None else [])
    frames = [vtk_w] if vtk_w is not None else []
    writers = rows + frames
    row_writers = {"loads.csv": loads_w, "energy.csv": energy_w}
    if structure_w is not None:
        row_writers["structure.csv"] = structure_w
    if pressure.writer is not None:
        row_writers["local_pressure.csv"] = pressure.writer

    t_end = case.time.end
    out_dt = case.time.output_interval
    snap_dt = case.time.snapshot_interval
    ckpt_dt = case.time.checkpoint_interval
    history = LoadHistory(case.time.load_filter, case.time.startup, case.time.ramp)
    loop = _Loop(next_out=out_dt, next_snap=snap_dt, next_checkpoint=ckpt_dt,
                 interval_sum=np.zeros(6), dt0=dt_stable)
    # what a checkpoint saves; the one array of the frozen Model that changes (FEM nodal
    # masses under erosion) by name
    roots = {"state": state, "solver": solver, "structure": structure, "history": history,
             "pressure": pressure, "account": account, "loop": loop,
             "model": {"mass": model.mass}}
    if coupler.rate is not None:            # the strength factor's extremes over the run
        roots["rate"] = coupler.rate
    vertical = 2 if model.dim == 3 else 1
    status, message = "completed", ""

    def frame(reaction, interval=0.0):
        faces = pressure.faces(interval)
        row = None
        if structure_w is not None:
            ice = loop.ice_sum / interval if interval > 0.0 else np.zeros(6)
            row = {**structure.kinematics(),
                   **dict(zip(("ice_Fx", "ice_Fy", "ice_Fz", "ice_Mx", "ice_My", "ice_Mz"),
                              ice))}
        return Frame(state.t, state.step, model, state, reaction, account(state), faces, row)

    def save_checkpoint(reason):
        meta = {"t": state.t, "step": state.step, "reason": reason,
                "case_toml": case_to_toml(case),
                "files": {name: w.size() for name, w in row_writers.items()},
                "files_sha256": {name: w.digest() for name, w in row_writers.items()},
                "vtk_entries": [list(e) for e in vtk_w.entries] if vtk_w else [],
                "wall_s": loop.wall_before + time.perf_counter() - wall0}
        checkpoint.write(out / checkpoint.CHECKPOINT_FILE, roots, meta)

    if resume is not None:
        checkpoint.restore(roots, resume)
        files = resume.meta["files"]
        digests = resume.meta.get("files_sha256", {})
        for name, w in row_writers.items():
            w.reopen(files.get(name, 0), digests.get(name))
        if vtk_w:
            vtk_w.resume([tuple(e) for e in resume.meta["vtk_entries"]])
        loop.wall_before = float(resume.meta.get("wall_s", 0.0))
        loop.resumed_at = list(loop.resumed_at) + [resume.t]
    else:
        for w in writers:
            w.open()
        pressure.open()
        f0 = frame(np.zeros(6))
        for w in writers:
            w.write(f0)
    dt0 = loop.dt0
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=t_end, initial=min(state.t, t_end), unit="s", unit_scale=False,
                   dynamic_ncols=True,
                   bar_format="{l_bar}{bar}| {n:.4f}/{total:.4f} s [{elapsed}<{remaining}]{postfix}")
    stop_checkpoint = False
    probe = None
    if bar is not None:       # the rate on this machine, from the run's own first steps
        from .estimate import RateProbe, estimate
        probe = RateProbe(solver.num_units, state.step, estimate(case, threads).wall_s)
    try:
        while state.t < t_end * (1.0 - 1e-12):
            if signals is not None and signals.received is not None:
                import signal
                term = signals.received == signal.SIGTERM
                status = "terminated" if term else "interrupted"
                message = (f"{status} ({'SIGTERM' if term else 'SIGINT'}) at t = "
                           f"{state.t:.6g} s (step {state.step})")
                stop_checkpoint = True
                break
            if case.time.max_steps and state.step >= case.time.max_steps:
                status = "stopped"
                message = (f"stopped at time.max_steps = {case.time.max_steps} (t = "
                           f"{state.t:.6g} of {t_end:g} s)")
                stop_checkpoint = True
                break
            vmax = max_speed(state.velocity)
            if vmax > loop.max_speed:
                loop.max_speed, loop.max_speed_time = vmax, state.t
            dt_stable = solver.stable_dt(state, cfl, vmax)
            check_step(model, state, vmax, dt_stable, dt0)
            if state.step % CHECK_EVERY == 0:
                check_state(model, state, account(state))
            dt = dt_stable
            if t_end - state.t < dt:
                dt = max(t_end - state.t, 1e-3 * dt_stable)
            coupler.step(state, dt)
            governor.tick()
            reaction = structure.reaction(state)
            loop.interval_sum += reaction * dt
            if structure_w is not None:       # what drives a compliant or moving structure
                loop.ice_sum += (reaction if structure.model_name == "rigid"
                                 else structure.ice_load(state)) * dt
            loop.interval_time += dt
            cfx, cfy, vz = crushed_contact(state.contact_force, solver.crushed_points(state),
                                           model.boundary, state.velocity, vertical)
            if model.symmetry:        # the crushed ice of the whole, as the reaction is
                cfx, cfy = 2.0 * cfx, 0.0
            history.record(state.t, dt, reaction, cfx, cfy, vz)
            if state.t >= loop.next_out - 1e-9 * out_dt or state.t >= t_end * (1 - 1e-12):
                fr = frame(loop.interval_sum / loop.interval_time, loop.interval_time)
                pressure.panels(loop.interval_time, state.t)
                check_state(model, state, fr.energy)
                if loop.first_failure_time < 0.0 and solver.failed_fraction(state) > 0.0:
                    loop.first_failure_time = state.t
                for w in rows:
                    w.write(fr)
                loop.last_row = fr.reaction.copy()
                loop.interval_sum[:] = 0.0
                loop.ice_sum[:] = 0.0
                loop.interval_time = 0.0
                loop.next_out = next_multiple(state.t + 1e-9 * out_dt, out_dt)
                if frames and state.t >= loop.next_snap - 1e-9 * out_dt:
                    for w in frames:
                        w.write(fr)
                    loop.next_snap = next_multiple(state.t + 1e-9 * out_dt, snap_dt)
            # a periodic checkpoint after a full step (not after the last, shortened one: a
            # resume to a later end must go on as a run straight through would)
            if ckpt_dt > 0 and dt == dt_stable and \
                    state.t >= loop.next_checkpoint - 1e-9 * ckpt_dt:
                loop.next_checkpoint = next_multiple(state.t + 1e-9 * ckpt_dt, ckpt_dt)
                save_checkpoint("interval")
            if probe is not None:
                line = probe.tick(state.step, state.t, dt_stable, t_end, time.perf_counter())
                if line is not None:
                    bar.write(f"iceload: {line}")
            if bar is not None and state.step - loop.shown_at >= 50:
                loop.shown_at = state.step
                bar.n = min(state.t, t_end)
                bar.set_postfix_str(f"step {state.step} dt {dt:.2e} s "
                                    f"F_h {history.current_filtered() / 1e6:.3f} MN",
                                    refresh=False)
                bar.refresh()
        if stop_checkpoint and ckpt_dt > 0:
            save_checkpoint(status)
        if vtk_w and vtk_w.entries and vtk_w.entries[-1][0] < state.t:
            vtk_w.write(frame(loop.last_row, 0.0))
    except SimulationBlowup as exc:
        status, message = "blown_up", str(exc)
        if isinstance(exc, SymmetryLost):
            status = "symmetry_lost"
        if "at t =" not in message:
            message += f" at t = {state.t:.6g} s (step {state.step})"
    except OutputWriteFailed as exc:   # disk full: the previous checkpoint is kept
        status, message = "write_failed", f"{exc} at t = {state.t:.6g} s (step {state.step})"
    except KeyboardInterrupt:          # a second Ctrl-C: at once, mid-step (no checkpoint)
        status, message = "interrupted", f"interrupted (SIGINT) at t = {state.t:.6g} s"
    finally:
        if bar is not None:
            bar.n = min(state.t, t_end)
            bar.close()
        for w in writers:
            w.close()
        pressure.close()

    wall = loop.wall_before + time.perf_counter() - wall0
    cut = status == "write_failed"            # a row may have been cut short
    loads = read_csv(out / "loads.csv", partial=cut)
    energy = read_csv(out / "energy.csv", partial=cut)
    figures = history.figures(_drive_depth(case, control),
                              _width_info(case, structure, model.dim))
    summary = _summary(case, model, state, solver, energy, wall, dt_stable, figures,
                       status, message, width)
    summary.update(pressure.summary())
    summary["resumed_at"] = list(loop.resumed_at)
    summary["max_speed"] = loop.max_speed
    summary["time_of_max_speed"] = loop.max_speed_time
    summary["first_failure_time"] = (loop.first_failure_time
                                     if loop.first_failure_time >= 0.0 else None)
    if coupler.rate is not None:          # the strengths' factor over the run
        summary["rate_law"] = {"law": coupler.rate.law, "width": coupler.rate.width,
                               "reference_strength": coupler.rate.reference_strength,
                               "factor_min": coupler.rate.low, "factor_max": coupler.rate.high}
    # the count the run had, not the one asked for: Numba caps it at the machine's threads
    summary["threads_chosen"] = "auto" if threads is None else _thread_count(threads)
    if threads is not None and int(threads) != _thread_count(threads):
        summary["threads_requested"] = int(threads)
    if governor.active:
        summary.update(governor.summary())
    summary.update(solver.summary(state))    # the method's own (FEM: elements, erosion, ...)
    summary["warnings"] = case.warnings() + _warnings(
        summary, float(np.linalg.norm(case.relative_drift)))
    if status == "write_failed":     # the disk is full: the summary if it fits, no figures
        try:
            write_json(out / "summary.json", seal(summary, out))
        except OSError:
            (out / "summary.json.tmp").unlink(missing_ok=True)
        raise OutputWriteFailed(message)
    write_json(out / "summary.json", seal(summary, out))
    title = f"{case.case.name} - {case.method.name}, spacing {case.ice.spacing:g} m"
    if status != "completed":
        title += f" ({STATUS_WORDS.get(status, status)} at t = {state.t:.3f} s)"
    plot_loads(loads, out / "loads.png", title, references, history.series(), figures,
               f"ISO 19906:{ISO_EDITION}")
    outline = structure.waterline_outline()
    centre = structure.pose[0:2]            # where the structure now is (geometry/pose.py)
    if outline is not None:
        outline = outline + centre
    plot_displacement(model, state, out / "displacement.png",
                      f"{title}\nat t = {state.t:.3f} s", outline,
                      control.drive_displacement(state.t), solver.crushed_points(state),
                      structure.radius, centre)
    if status == "blown_up":
        raise SimulationBlowup(message)
    if status == "symmetry_lost":
        raise SymmetryLost(message)
    return RunResult(out, summary, loads, energy)


STATUS_WORDS = {"blown_up": "blown up", "symmetry_lost": "stopped: symmetry lost",
                "interrupted": "interrupted",
                "terminated": "interrupted (SIGTERM)", "stopped": "stopped at max_steps"}


def next_multiple(t: float, interval: float) -> float:
    """The first multiple of ``interval`` after ``t`` (in one step: an interval far below the
    time step, 1e-266 s say, must not loop for ever, as adding it to t one at a time would)."""
    q = t / interval
    if not q < 2.0 ** 52:            # a subnormal interval: every step is past a multiple
        return math.nextafter(t, math.inf)
    nxt = (math.floor(q) + 1.0) * interval
    return nxt if nxt > t else math.nextafter(t, math.inf)


def _drive_depth(case, control):
    """t -> how far (m) the drive has pushed the ice edge past its start into the structure:
    the horizontal travel of the band relative to the structure, less the initial gap."""
    v = control.relative_drift
    speed = float(np.hypot(v[0], v[1]))
    return lambda t: speed * ramp_integral(t, control.ramp) - case.ice.gap


def _width_info(case, structure, dim):
    """The structure's waterline section for the steady part (None in 2D: a flat wall)."""
    if dim != 3:
        return None
    from ..model.builder import ice_bottom
    z = ice_bottom(case) + 0.5 * case.ice.thickness
    return contact_width(structure.waterline_outline(z), 0.5 * case.ice.width)


def _summary(case, model, state, solver, energy, wall, dt, figures, status,
             message, width) -> dict:
    n = solver.num_units         # "particles" are the elements for FEM (docs/contract.md, Outputs)
    mesh = not method_spec(case.method.name).is_sph
    failed = solver.failed_fraction(state)
    last = {k: float(v[-1]) for k, v in energy.items() if v.size} if mesh else {}
    return {
        "case": case.case.name,
        "method": case.method.name,
        "status": status,
        "message": message,
        "dimension": model.dim,
        "particles": n,
        "spacing": model.spacing,
        "smoothing_length": model.sph.h if model.sph is not None else None,
        "steps": state.step,
        "dt": dt,
        "end_time": state.t,
        "wall_time_s": wall,
        "particle_steps_per_s": n * state.step / wall if wall > 0 else 0.0,
        "neighbors_per_particle": solver.neighbors_per_particle,
        "neighbor_builds": solver.nlist.builds,
        "failed_particles": case.method.failed_particles.value,
        "particles_removed_at_start": model.removed_at_start,
        "ramp_s": case.time.ramp,
        "symmetry": case.case.symmetry,    # 'xz': the loads are the whole structure's
        **figures,
        "failed_fraction": failed,
        "energy_balance_error": float(np.abs(energy["balance_error"]).max())
        if energy["balance_error"].size else 0.0,
        **_energy_split(energy),
        **crushing_summary(case, width),
        "sloping_references": sloping_references(case),
        **solver.structure.summary(),
        "version": __version__,
        **({"hourglass_to_internal": last.get("hourglass_energy", 0.0)
            / max(abs(last.get("internal", 0.0)), 1e-30)} if mesh else {}),
    }


def _energy_split(energy) -> dict:
    """Where the drive's work went by the end (J): the last energy row's terms."""
    keys = ("external_work", "kinetic", "internal", "plastic_work", "crushed_work",
            "crushing_work", "viscous_dissipation", "contact_work")
    if not energy.get("time", np.zeros(0)).size:
        return {}
    return {"energy_end": {k: float(energy[k][-1]) for k in keys if k in energy}}


ENERGY_WARNING = 0.05      # a balance error above this says the run is not to be trusted
# a particle faster than this many times the drift speed (and SPEED_FLOOR m/s): ice thrown
# off by a local instability, not by the crushing (which throws pieces at up to ~9 times the
# drift in the 0.125 m study: max_out_of_plane_speed)
SPEED_WARNING = EJECTA_SPEED_FACTOR
SPEED_FLOOR = EJECTA_SPEED_FLOOR


def _warnings(summary, drift_speed: float = 0.0) -> list:
    """Plain-language warnings about the figures (the run may still have completed);
    ``drift_speed`` (m/s): the ice's, the scale of the particle-speed check."""
    out = []
    err = summary.get("energy_balance_error", 0.0)
    if err > ENERGY_WARNING:
        out.append(f"energy balance error {err:.1%} (> {ENERGY_WARNING:.0%}): a local "
                   "numerical instability; the load figures are not to be trusted")
    vmax = summary.get("max_speed", 0.0)
    if vmax > max(SPEED_WARNING * drift_speed, SPEED_FLOOR):
        out.append(f"a particle reached {vmax:.3g} m/s at t = "
                   f"{summary.get('time_of_max_speed', 0.0):.4g} s, "
                   f"{vmax / max(drift_speed, 1e-300):.0f} times the drift speed: ice thrown off "
                   "by a local numerical instability (docs/faults.md); the loads may hold, "
                   f"but the energy balance (error {err:.2%}) and the frames should be checked, "
                   "and a longer run may stop when the particle leaves the domain")
    if summary.get("steady_drift"):
        m1, m2 = summary["steady_halves"]
        out.append(f"the load drifts within the steady window ({m1 / 1e6:.3f} MN over its first "
                   f"half, {m2 / 1e6:.3f} MN over its second): it is still building up or "
                   "decaying, so the steady mean depends on where the window starts; run longer")
    if summary.get("first_contact_time", 0.0) is None and summary.get("dimension") == 3:
        out.append("the ice never touched the structure: every load figure is zero (is the "
                   "ice.gap, the drift or the structure's position what was meant?)")
    elif summary.get("end_time", 0.0) < summary.get("crushing_window_start", 0.0):
        out.append("the run ended inside the start-up window: no crushing peak (the "
                   "figures are zero; run past the start-up window, time.ramp and "
                   "time.startup after the first contact)")
    removed = summary.get("particles_removed_at_start", 0)
    if removed:
        out.append(f"{removed} ice particles inside the structure (or within the contact "
                   "distance of it) at t = 0 were removed: the structure overlaps the ice")
    return out
