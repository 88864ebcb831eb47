"""``iceload paper``: the study's 3 shapes x 4 methods, in parallel on Dask, then a report.

Each run is one ``iceload run`` of a built-in ``paper-<shape>`` case with the user's overrides
and ``method.name`` set, in its own folder ``<out>/<shape>-<method>``: the crushed-ice model
(the built-in cases' default). Beside them, unless the overrides choose a failed-particle mode
themselves, the same runs with the study's nominal setting (``method.failed_particles =
"zero_stress"``: failed particles carry no stress; FEM erodes failed elements) in
``<out>/study-setting/<shape>-<method>``, so that the report can show Table 3 for both. A run whose folder holds
a completed ``summary.json`` and the same resolved ``case.toml`` is reused, not recomputed
(a changed override recomputes); a run killed before it finished goes on from its last
checkpoint (``checkpoint.h5``, every ``time.checkpoint_interval``). Runs go to a Dask
``LocalCluster`` of single-threaded worker processes (``workers``), or to an existing scheduler
(``scheduler = "tcp://host:port"``), one task per run; a run that fails is reported with its
message and does not stop the others.

Sensitivity runs (``sensitivity``: names from SENSITIVITY): where a formulation's add-ons do
not move the load the way the study's do, or its smooth-column peak is off the study's by more
than a factor MAGNITUDE_FACTOR, the suspects are varied one at a time (the
failed-particle model, the contact stiffness, the resolution), each variant a second set of
runs of that formulation (all shapes of the study, the same overrides plus the variant's) in
``<out>/sensitivity/<variant>/<shape>-<method>``. Formulations that agree with the study are
not re-run. The report's discussion says which variant moves the direction and by how much.
"""
from __future__ import annotations

import json
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from ..config.methods import METHOD_NAMES
from ..config.methods import SPH_METHODS as REGISTERED_SPH

SHAPES = ("smooth", "pyramids", "ring")

# Table 3 of the study (Filatov 2022): maximum total support reaction, N
STUDY_TABLE3 = {
    ("smooth", "symmetric"): 3.152e6, ("smooth", "total_lagrangian"): 2.812e6,
    ("smooth", "mls"): 3.597e6, ("smooth", "fem"): 7.419e6,
    ("pyramids", "symmetric"): 8.034e6, ("pyramids", "total_lagrangian"): 0.744e6,
    ("pyramids", "mls"): 1.062e6, ("pyramids", "fem"): 11.53e6,
    ("ring", "symmetric"): 4.283e6, ("ring", "total_lagrangian"): 0.754e6,
    ("ring", "mls"): 1.032e6, ("ring", "fem"): 5.792e6,
}

# the study's methods: the registered ones that Table 3 has (registry order)
METHODS = tuple(m for m in METHOD_NAMES if ("smooth", m) in STUDY_TABLE3)
SPH_METHODS = tuple(m for m in METHODS if m in REGISTERED_SPH)
ADDONS = ("pyramids", "ring")
STUDY_GROUP = "study-setting"          # the runs with the study's failed-particle setting
STUDY_SETTING = {"method.failed_particles": "zero_stress"}


def direction(ratios):
    """'lower', 'raise' or 'mixed' for the add-ons' loads relative to the smooth column."""
    if not ratios:
        return None
    if all(r < 1.0 for r in ratios):
        return "lower"
    if all(r > 1.0 for r in ratios):
        return "raise"
    return "mixed"


# what the study's add-ons do to each formulation's load (Table 3)
STUDY_DIRECTION = {m: direction([STUDY_TABLE3[(s, m)] / STUDY_TABLE3[("smooth", m)]
                                 for s in ADDONS]) for m in METHODS}


@dataclass(frozen=True)
class Variant:
    """One sensitivity run set: ``key`` set to ``value``, or to ``factor`` x the base run's."""
    name: str                      # folder under <out>/sensitivity/
    label: str                     # for the report
    suspect: str                   # the suspect of the discussion it tests
    key: str
    value: object = None
    factor: float | None = None
    methods: tuple = METHODS       # the formulations the key means something for

    def overrides(self, base_case) -> dict:
        if self.factor is None:
            return {self.key: self.value}
        v = base_case
        for part in self.key.split("."):
            v = getattr(v, part)
        return {self.key: float(v) * self.factor}


SENSITIVITY = {v.name: v for v in (
    Variant("failed-pressure", "failed particles keeping their compressive pressure",
            "the failed-particle model", "method.failed_particles", value="pressure_only",
            methods=SPH_METHODS),
    Variant("failed-remove", "failed particles removed", "the failed-particle model",
            "method.failed_particles", value="remove", methods=SPH_METHODS),
    Variant("penalty-x4", "contact 4x stiffer", "the contact stiffness",
            "contact.penalty_scale", factor=4.0),
    Variant("penalty-x0.25", "contact 4x softer", "the contact stiffness",
            "contact.penalty_scale", factor=0.25),
    Variant("spacing-x0.67", "spacing 2/3 of the base", "the resolution", "ice.spacing",
            factor=2.0 / 3.0),
)}


@dataclass(frozen=True)
class RunSpec:
    """One cell of the table: a shape, a method and the overrides applied to the case;
    ``group``: the sensitivity variant it belongs to ('' for the study itself)."""
    shape: str
    method: str
    overrides: tuple = ()          # ((key, value), ...), hashable for Dask
    group: str = ""

    @property
    def name(self) -> str:
        cell = f"{self.shape}-{self.method}"
        if self.group == STUDY_GROUP:
            return f"{STUDY_GROUP}/{cell}"
        return f"sensitivity/{self.group}/{cell}" if self.group else cell

    def case(self):
        from ..config.loader import load_case
        return load_case(f"paper-{self.shape}", {**dict(self.overrides), "method.name": self.method})


@dataclass
class RunOutcome:
    spec: RunSpec
    status: str                    # completed | reused | failed | blown_up | interrupted | terminated | stopped
    summary: dict = field(default_factory=dict)
    message: str = ""
    wall_time_s: float = 0.0

    @property
    def ok(self) -> bool:
        return self.status in ("completed", "reused")


def plan(shapes=None, methods=None, overrides=None, study_setting=True) -> list[RunSpec]:
    """The runs of the study, shapes x methods, each with the same overrides; then (unless
    ``study_setting`` is False or the overrides choose ``method.failed_particles``) the same
    runs with the study's setting (STUDY_SETTING) in the STUDY_GROUP."""
    shapes = list(shapes or SHAPES)
    methods = list(methods or METHODS)
    for s in shapes:
        if s not in SHAPES:
            from ..errors import CaseError
            raise CaseError(f"--shapes {s!r}: allowed {', '.join(SHAPES)}")
    for m in methods:
        if m not in METHODS:
            from ..errors import CaseError
            raise CaseError(f"--methods {m!r}: allowed {', '.join(METHODS)}")
    overrides = overrides or {}
    items = tuple(sorted(overrides.items()))
    specs = [RunSpec(s, m, items) for s in shapes for m in methods]
    if study_setting and not any(k in overrides for k in STUDY_SETTING):
        study = tuple(sorted({**overrides, **STUDY_SETTING}.items()))
        specs += [RunSpec(s, m, study, STUDY_GROUP) for s in shapes for m in methods]
    return specs


def peak(outcome):
    """The run's maximum horizontal support reaction (N), None if it did not finish."""
    return outcome.summary.get("peak_horizontal_force") if outcome and outcome.ok else None


def smooth_shares(values, method):
    """{add-on shape: its value / the smooth column's} for ``method`` over ``values``
    ({(shape, method): load or None}); empty without a smooth-column value."""
    p0 = values.get(("smooth", method))
    if not p0:
        return {}
    return {sh: values[(sh, method)] / p0 for sh in ADDONS if values.get((sh, method))}


def addon_shares(cells, method):
    """``smooth_shares`` of the peaks of ``cells`` ({(shape, method): outcome})."""
    return smooth_shares({k: peak(o) for k, o in cells.items()}, method)


MAGNITUDE_FACTOR = 2.0   # a smooth-column peak off the study's by more than this differs


def differing_methods(outcomes):
    """The formulations whose add-ons move the peak load another way than the study's, or
    whose smooth-column peak is off the study's by more than MAGNITUDE_FACTOR."""
    cells = main_cells(outcomes)
    out = []
    for m in METHODS:
        shares = addon_shares(cells, m)
        p0 = peak(cells.get(("smooth", m)))
        off = p0 is not None and not (1.0 / MAGNITUDE_FACTOR
                                      <= p0 / STUDY_TABLE3[("smooth", m)] <= MAGNITUDE_FACTOR)
        if off or (shares and direction(list(shares.values())) != STUDY_DIRECTION[m]):
            out.append(m)
    return out


def main_cells(outcomes) -> dict:
    """{(shape, method): outcome} of the study's runs with the case's own settings."""
    return {(o.spec.shape, o.spec.method): o for o in outcomes if not o.spec.group}


def study_cells(outcomes) -> dict:
    """{(shape, method): outcome} of the runs with the study's failed-particle setting."""
    return {(o.spec.shape, o.spec.method): o for o in outcomes if o.spec.group == STUDY_GROUP}


def sustained(outcome):
    """The run's mean horizontal load over its steady part (N), None if it did not finish."""
    return outcome.summary.get("mean_horizontal_force") if outcome and outcome.ok else None


def parse_variant(text: str):
    """'name' or 'name:method,method' -> (Variant, methods or None); CaseError if unknown."""
    from ..errors import CaseError
    name, _, only = text.partition(":")
    if name not in SENSITIVITY:
        raise CaseError(f"--sensitivity {name!r}: allowed {', '.join(SENSITIVITY)} "
                        "(optionally name:method,method)")
    methods = tuple(m for m in only.split(",") if m) or None
    for m in methods or ():
        if m not in METHODS:
            raise CaseError(f"--sensitivity {text!r}: method {m!r}; allowed "
                            f"{', '.join(METHODS)}")
    return SENSITIVITY[name], methods


def sensitivity_plan(names, outcomes, overrides=None) -> list[RunSpec]:
    """The variant runs for the formulations of ``outcomes`` that differ from the study:
    every shape of the study for each, the study's overrides plus the variant's. A name
    'variant:m1,m2' restricts that variant to those formulations (of the differing ones)."""
    variants = [parse_variant(n) for n in names]
    methods = differing_methods(outcomes)
    shapes = [s for s in SHAPES if any(o.spec.shape == s and not o.spec.group
                                       for o in outcomes)]
    if not methods or "smooth" not in shapes:
        return []
    base = RunSpec("smooth", methods[0], tuple(sorted((overrides or {}).items()))).case()
    specs = []
    for v, only in variants:
        items = tuple(sorted({**(overrides or {}), **v.overrides(base)}.items()))
        specs += [RunSpec(s, m, items, v.name) for m in methods
                  if m in v.methods and (only is None or m in only) for s in shapes]
    return specs


def reusable(spec: RunSpec, run_dir: Path):
    """The finished summary of this exact run in ``run_dir``, or None. The run's case.toml
    is resolved again (keys added since it was written take their defaults) and compared with
    the spec's resolved case (config.loader.run_identity: other methods' option tables do not
    count); its summary and outputs must match the checksums the run
    recorded (a hand-edited summary.json or loads.csv is run again) and its iceload version
    this one."""
    from ..config.loader import load_case, run_identity
    from ..simulation.run_folder import check_seal
    toml = run_dir / "case.toml"
    if not toml.exists():
        return None
    data, _ = check_seal(run_dir)      # outputs and summary as the run wrote them, same version
    if data is None or data.get("status") != "completed":
        return None
    try:
        same = run_identity(load_case(str(toml))) == run_identity(spec.case())
    except Exception:
        return None
    return data if same else None


def run_one(spec: RunSpec, run_dir: str, threads: int = 1) -> RunOutcome:
    """Run one cell (in a Dask worker or here); never raises: failures are outcomes."""
    from ..errors import OutputWriteFailed, SimulationBlowup
    from ..simulation.checkpoint import compatible_checkpoint
    from ..simulation.runner import run_case
    t0 = time.perf_counter()
    out = Path(run_dir)
    try:
        case = spec.case()
        # a task run a second time (a Dask worker that lost its scheduler is restarted and
        # its task run again) may find its run finished: that run is the result, not run
        # again (a 2 h run was redone from t = 0 that way)
        done = reusable(spec, out)
        if done is not None:
            return RunOutcome(spec, "reused", done, "", time.perf_counter() - t0)
        # a run killed before it finished goes on from its last checkpoint (one that finished
        # but is not reusable, its outputs changed say, is run again from the start)
        finished = _read_summary(out).get("status") == "completed"
        # the study manages its folders (execute says on the console what it replaces)
        result = run_case(case, out, progress=False, threads=threads,
                          resume=None if finished else compatible_checkpoint(case, out),
                          overwrite=True, force=True)     # execute checked the work
        s = result.summary
        return RunOutcome(spec, s.get("status", "completed"), s, s.get("message", ""),
                          time.perf_counter() - t0)
    except (SimulationBlowup, OutputWriteFailed) as exc:  # the summary says which (or a
        summary = _read_summary(out)                       # full disk kept it from being written)
        default = "write_failed" if isinstance(exc, OutputWriteFailed) else "blown_up"
        return RunOutcome(spec, summary.get("status", default), summary, str(exc),
                          time.perf_counter() - t0)
    except Exception as exc:  # a failed cell is reported, the study goes on
        msg = f"{type(exc).__name__}: {exc}"
        out.mkdir(parents=True, exist_ok=True)
        (out / "error.txt").write_text(msg + "\n\n" + traceback.format_exc())
        return RunOutcome(spec, "failed", _read_summary(out), msg, time.perf_counter() - t0)


def folder_action(spec: RunSpec, run_dir: Path) -> str:
    """What the study does with a run folder it cannot reuse, in words ('' if it is empty)."""
    from ..simulation.checkpoint import compatible_checkpoint
    from ..simulation.run_folder import check_seal, previous_run
    held = previous_run(run_dir)
    if held is None:
        return ""
    summary, changed = check_seal(run_dir)
    if _read_summary(run_dir).get("status") != "completed":      # as run_one decides
        try:
            ckpt = compatible_checkpoint(spec.case(), run_dir)
        except Exception:
            ckpt = None
        if ckpt is not None:
            return f"resumes from its checkpoint at t = {ckpt.t:.6g} s ({run_dir})"
    why = changed or ("its settings or the code changed" if summary is not None
                      and summary.get("status") == "completed"
                      else f"it is {summary.get('status')}" if summary is not None else "")
    return f"replaces {held} ({why}) in {run_dir}"


def _read_summary(out: Path) -> dict:
    try:
        data = json.loads((out / "summary.json").read_text())
    except Exception:
        return {}
    return data if isinstance(data, dict) else {}


def check_work(specs, out_dir, force: bool = False, threads: int = 1) -> None:
    """What ``--force`` lifts, checked for every run before any starts: memory, disk and work
    (estimate.check_fits) and a mesh's width. CaseError naming the runs over a limit, so that
    a study is refused whole and at once. A run whose case or structure cannot be read at all
    is left to fail on its own, reported beside the others."""
    from ..errors import CaseError
    from ..simulation.estimate import check_fits, estimate
    from ..simulation.reference_loads import check_mesh_width, structure_width
    bad = []
    for spec in specs:
        try:
            case = spec.case()
            structure_width(case)
        except CaseError:
            continue
        try:
            check_fits(estimate(case, threads), Path(out_dir), force=force)
            if not force:
                check_mesh_width(case)
        except CaseError as exc:
            bad.append(f"{spec.name}: {exc}")
    if bad:
        more = f" (and {len(bad) - 3} more)" if len(bad) > 3 else ""
        raise CaseError(f"{len(bad)} of {len(specs)} runs refused before any started{more}; "
                        + "; ".join(bad[:3]))


def execute(specs, out_dir, workers: int = 2, scheduler: str | None = None,
            threads: int = 1, progress=print, force: bool = False) -> list[RunOutcome]:
    """Run every spec not already finished in ``out_dir``; returns outcomes in spec order.
    The runs to make are checked first (check_work: refused whole, unless ``force``)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    outcomes: dict[str, RunOutcome] = {}
    todo = []
    for spec in specs:
        done = reusable(spec, out / spec.name)
        if done is not None:
            outcomes[spec.name] = RunOutcome(spec, "reused", done, "",
                                             float(done.get("wall_time_s", 0.0)))
            progress(f"{spec.name:28s} reused ({out / spec.name})")
        else:
            todo.append(spec)
            action = folder_action(spec, out / spec.name)
            if action:
                progress(f"{spec.name:28s} {action}")
    if todo:
        check_work(todo, out, force, threads)
        for o in _dask_map(todo, out, workers, scheduler, threads, progress):
            outcomes[o.spec.name] = o
    return [outcomes[s.name] for s in specs]


def _slots(client) -> int:
    """Runs the cluster can take at once: one per worker thread."""
    return sum(client.nthreads().values())


def _dask_map(specs, out: Path, workers, scheduler, threads, progress):
    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=max(1, min(workers, len(specs))), threads_per_worker=1,
                               processes=True, dashboard_address=None)
        client = Client(cluster)
        client.wait_for_workers(len(cluster.workers))
    try:
        # one run per free worker, handed out in the plan's order: Dask's own placement of
        # many tasks submitted at once neither kept that order (the 0.125 m study started
        # ring-mls before smooth-mls) nor, with priorities, kept both workers busy (one sat
        # idle with ten runs to go); a study stopped part way now has whole rows finished
        pending = list(specs)
        futures = {}
        running = as_completed()

        def fill():
            # as many runs in flight as the cluster has worker threads (at least one: a
            # scheduler whose workers are still starting gets one now, more as they come)
            while pending and len(futures) < max(1, _slots(client)):
                spec = pending.pop(0)
                fut = client.submit(run_one, spec, str((out / spec.name).resolve()), threads,
                                    key=f"iceload-{spec.name}-{time.time_ns()}", pure=False)
                futures[fut] = spec
                running.add(fut)

        fill()
        for fut in running:
            spec = futures.pop(fut)
            try:
                o = fut.result()
            except Exception as exc:  # the worker itself died (memory, signal)
                o = RunOutcome(spec, "failed", {}, f"worker lost: {type(exc).__name__}: {exc}")
            progress(f"{spec.name:28s} {o.status:10s} {o.wall_time_s:8.1f} s"
                     + (f"  {o.message}" if o.message and not o.ok else ""))
            fill()
            yield o
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
