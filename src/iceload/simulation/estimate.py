"""What a case will cost, before anything is allocated: particles, steps, memory, disk, wall.

The particle count is the lattice's (ice_sheet.sample_sheet: round(L/dx) x round(W/dx) x
round(h/dx)); the step count that of the CFL step at rest, dt = cfl h_dt / c with c the ice's
P-wave speed (the drift adds |v|/c ~ 1e-3); memory BYTES_PER_PARTICLE per particle (the
measured peak RSS is 1.2-1.8 KB, benchmarks/README.md) plus FIXED_BYTES for the interpreter,
Numba and the structure's distance grid; the wall time from the particle-steps per second per
thread measured on the 2-core development machine (crushing under way, paper-smooth at
0.25 m). Those rates differ by machine and load: the wall figure is an order of magnitude,
the memory figure a bound that a case must fit in.

Before a run (``check_fits``): the memory must fit in what the machine has available now; the
frames and checkpoints in the free space of the output folder's disk; and the work, in
particle-steps (particles x steps, a measure that does not depend on the host), must stay
below MAX_WORK, or be asked for (``--force``; ``force=True`` through the API).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..config.methods import method_spec
from ..config.schema import CaseConfig
from ..constitutive.elastic import p_wave_speed
from ..sph.kernels import kernel_code, support_factor
from ..sph.symmetry import mirror_band
from ..system import available_memory, free_disk

BYTES_PER_PARTICLE = 2048
FIXED_BYTES = 400e6
FRAME_BYTES_PER_PARTICLE = 140      # one VTU frame (measured 137 B on paper-smooth at 0.25 m)
THREAD_EFFICIENCY = 0.85
# checkpoint.h5 (one file, replaced at each checkpoint): state, neighbour and support lists;
# measured 1.2-1.4 kB a particle on the smooth column (symmetric, 0.25 and 0.125 m)
CHECKPOINT_BYTES_PER_PARTICLE = 1400
# particle-steps above which a run must be asked for (--force): ten times the largest study
# run made so far (the calibration point at 0.125 m, 2.1e9), about two days on one core of
# the development machine; a case file with a typo (a spacing of 0.001, an end of 1e5 s)
# asks for far more
MAX_WORK = 1.0e11


@dataclass(frozen=True)
class Estimate:
    particles: int
    steps: int
    memory_bytes: float
    disk_bytes: float
    wall_s: float
    threads: int
    checkpoint_bytes: float = 0.0
    levers: tuple = ()           # the work levers in force, one phrase each (work_levers)

    @property
    def work(self) -> float:
        """particle-steps: particles x steps"""
        return float(self.particles) * float(self.steps)

    def line(self) -> str:
        levers = "; ".join(self.levers) if self.levers else "none"
        return (f"{_count(self.particles)} particles, ~{_count(self.steps)} steps "
                f"(~{self.work:.2g} particle-steps; work levers: {levers}), memory ~"
                f"{_size(self.memory_bytes)}, frames ~{_size(self.disk_bytes)}"
                + (f", checkpoint ~{_size(self.checkpoint_bytes)}" if self.checkpoint_bytes
                   else "") + ", wall ~"
                f"{_duration(self.wall_s)} on {self.threads} thread"
                f"{'s' if self.threads > 1 else ''} (an order of magnitude)")


def particle_count(case: CaseConfig) -> int:
    ice = case.ice
    nx = max(1, round(ice.length / ice.spacing))
    nt = max(1, round(ice.thickness / ice.spacing))
    ny = 1 if case.case.dimension == 2 else max(1, round(ice.width / ice.spacing))
    if case.case.symmetry == "xz":
        ny //= 2                       # the half y > 0 (an even count: the schema)
    return int(nx) * int(ny) * int(nt)


def mirror_rows(case: CaseConfig) -> int:
    """Rows of cells along the symmetry plane that have mirror particles (cell centres
    within sph/symmetry.mirror_band of the plane); 0 without one or for FEM."""
    if case.case.symmetry != "xz" or not method_spec(case.method.name).is_sph:
        return 0
    support = support_factor(kernel_code(case.method.kernel)) * case.smoothing_length
    band = mirror_band(support, case.ice.spacing)
    return int(math.ceil(band / case.ice.spacing - 0.5))


def step_count(case: CaseConfig) -> int:
    mat = case.ice.material
    # SPH mass scaling (method.mass_scale) makes the density s times (1 for FEM: refused)
    c = p_wave_speed(mat.youngs_modulus, mat.poisson_ratio,
                     mat.density * case.method.mass_scale)
    drift = sum(v * v for v in case.relative_drift) ** 0.5
    h_dt = 0.5 * support_factor(kernel_code(case.method.kernel)) * case.smoothing_length
    steps = int(min(case.time.end / (case.time.cfl * h_dt / (c + drift)), 1e18)) + 1
    return min(steps, case.time.max_steps) if case.time.max_steps else steps


def work_levers(case: CaseConfig) -> tuple:
    """The settings in force that cut a run's work (docs/time-step.md), one phrase each."""
    out = []
    s = case.method.mass_scale
    if s != 1.0:
        out.append(f"method.mass_scale = {s:g} (the step ~{math.sqrt(s):.3g}x)")
    if case.method.name == "fem" and case.method.fem.mass_scaling > 0.0:
        out.append(f"method.fem.mass_scaling = {case.method.fem.mass_scaling:g} (selective)")
    return tuple(out)


def estimate(case: CaseConfig, threads: int | None = None) -> Estimate:
    import numba
    threads = int(threads or numba.get_num_threads())
    n = particle_count(case)
    steps = step_count(case)
    # the mirror particles run the passes too (and have their arrays)
    rows = max(1, round(case.ice.width / case.ice.spacing) // 2)
    work = n * (1.0 + mirror_rows(case) / rows)
    # a frame at most every step (an interval below the step writes one each step)
    frames = 0 if case.time.snapshot_interval <= 0 else \
        int(min(case.time.end / case.time.snapshot_interval, steps)) + 1
    rate = method_spec(case.method.name).rate_per_thread * (1 + THREAD_EFFICIENCY * (threads - 1))
    return Estimate(n, steps, FIXED_BYTES + BYTES_PER_PARTICLE * work,
                    FRAME_BYTES_PER_PARTICLE * n * frames, work * steps / rate, threads,
                    CHECKPOINT_BYTES_PER_PARTICLE * n if case.time.checkpoint_interval > 0
                    else 0.0, work_levers(case))


def check_fits(est: Estimate, out_dir=None, force: bool = False) -> None:
    """Refuse (CaseError, exit 2) a case that needs more memory than the machine has
    available; unless ``force``, one whose frames and checkpoints do not fit on the output
    folder's disk or whose work exceeds MAX_WORK particle-steps."""
    from ..errors import CaseError
    avail = available_memory()
    if avail is not None and est.memory_bytes > avail:
        raise CaseError(f"the case needs ~{_size(est.memory_bytes)} of memory for "
                        f"{_count(est.particles)} particles, this machine has "
                        f"{_size(avail)} available: use a coarser ice.spacing or a smaller ice "
                        "field")
    if force:
        return
    disk = est.disk_bytes + 2.0 * est.checkpoint_bytes     # frames, checkpoint and its .tmp
    free = free_disk(out_dir) if out_dir is not None else None
    if free is not None and disk > free:
        raise CaseError(f"the run writes ~{_size(disk)} (frames ~{_size(est.disk_bytes)}, "
                        f"checkpoints ~{_size(2.0 * est.checkpoint_bytes)}) and the disk of "
                        f"{out_dir} has {_size(free)} free: a larger time.snapshot_interval "
                        "(0 = no frames), another --out, or --force")
    if est.work > MAX_WORK:
        raise CaseError(f"the case asks for ~{est.work:.3g} particle-steps "
                        f"({_count(est.particles)} particles x {_count(est.steps)} steps), "
                        f"above the limit of {MAX_WORK:.0e} (wall ~{_duration(est.wall_s)}): "
                        "a coarser ice.spacing or a shorter time.end, or --force (force=True) "
                        "if it is meant")


def _count(n: int) -> str:
    return f"{n:,}" if n < 10 ** 12 else f"{n:.3g}"


def _size(b: float) -> str:
    for unit, f in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if b >= f:
            return f"{b / f:.3g} {unit}"
    return f"{b / 1e3:.3g} kB"


def _duration(s: float) -> str:
    if s >= 86400:
        return f"{s / 86400:.3g} days"
    if s >= 3600:
        return f"{s / 3600:.3g} h"
    if s >= 60:
        return f"{s / 60:.3g} min"
    return f"{s:.2g} s"


class RateProbe:
    """The run's own rate, measured on the machine it runs on: over ``span`` steps once
    ``warm`` steps have passed (the first ones compile and fill caches), then the time to the
    end from it, one line beside the start's estimate (which assumes a rate measured on the
    development machine, and can be several times off on another host)."""

    def __init__(self, units: int, first_step: int, estimate_wall: float,
                 warm: int = 20, span: int = 200):
        self.units = units
        self.start = first_step + warm
        self.stop = first_step + warm + span
        self.estimate_wall = estimate_wall
        self.t0 = None
        self.rate = None                 # particle-steps per second, once measured

    def tick(self, step: int, t: float, dt: float, t_end: float, wall: float) -> str | None:
        """Called after each step (``wall``: perf_counter); the line to show, once."""
        if step == self.start:
            self.t0 = wall
        elif step == self.stop and self.t0 is not None and wall > self.t0:
            self.rate = self.units * (self.stop - self.start) / (wall - self.t0)
            left = max(t_end - t, 0.0) / dt if dt > 0.0 else 0.0
            return (f"measured {self.rate / 1e6:.3g} M particle-steps/s over steps "
                    f"{self.start}-{self.stop}: ~{_duration(left * self.units / self.rate)} "
                    f"to the end (~{_count(int(left))} steps; the start's estimate was "
                    f"~{_duration(self.estimate_wall)} for the whole run)")
        return None

