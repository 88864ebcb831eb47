"""The thread count on a shared machine: chosen while the run goes, from its own speed.

Numba's parallel loops run on OpenMP threads (libgomp) that split each loop evenly and meet at
its end. On a quiet machine 2 threads ran the demo 1.35x faster than 1. Beside one busy
process on 2 cores they ran it 2.6-3x *slower* than 1 thread: the thread that shares its core
with the other process falls behind, and the one that is waiting for it spins (libgomp spins
about 3 ms before it sleeps) on the CPU that the late one needs. Passive waits
(OMP_WAIT_POLICY=PASSIVE) removed that loss but also the gain on a quiet machine (each loop
then pays for waking its threads: 2 threads no faster than 1). No fixed setting is right for
both, and a machine's load changes during a long run, so when the user does not give a
thread count the runner measures: ``ThreadGovernor`` times the steps at the current count
over periods of about PERIOD_S seconds, now and then runs one period at the other count, and
switches when the other count's steps were faster in that period and in the next one (a
lucky period alone does not switch: under contention single periods varied 4x). The results do not depend on the thread count (the passes are written so
that every sum has a fixed order: runs are byte-identical on 1 and 2 threads), so switching
changes only the speed. Figures: docs/threads.md, benchmarks/bench_contention.py.
"""
from __future__ import annotations

import time

PERIOD_S = 0.5          # wall seconds a measurement period lasts (at least MIN_STEPS steps)
MIN_STEPS = 20
FIRST_GAP = 1           # the other count is tried right after the first measured period
SWITCH_GAP = 4          # periods before the next probe after a switch
MAX_GAP = 64            # the gap doubles each time a probe confirms the choice, up to this
MAX_REPORTED = 500      # periods listed in summary.json (the last ones)
BETTER = 0.9            # the other count is taken when its step takes < 90 % of the time


class ThreadGovernor:
    """Chooses between ``most`` threads and 1 while the run goes (call ``tick`` once a step)."""

    def __init__(self, most: int, clock=time.perf_counter, set_threads=None):
        if set_threads is None:
            import numba
            set_threads = numba.set_num_threads
        self.most = max(1, int(most))
        self.clock = clock
        self.set_threads = set_threads
        self.current = self.most
        self.gap = FIRST_GAP
        self.until_probe = FIRST_GAP
        self.probing_from = None            # the count a probe will return to
        self.confirming_from = None         # the count left after one won probe
        self.per_step: dict[int, float] = {}
        self.switches = 0
        self.history: list[tuple[int, float]] = []    # (threads, s per step) of every period
        self._start = None
        self._steps = 0
        self._warm = False
        set_threads(self.current)

    @property
    def active(self) -> bool:
        return self.most > 1

    def tick(self) -> None:
        if not self.active:
            return
        now = self.clock()
        if self._start is None:
            self._start, self._steps = now, 0
            return
        self._steps += 1
        # a probe lasts half a period: at the slow count it costs less
        length = PERIOD_S * (0.5 if self.probing_from is not None else 1.0)
        if self._steps < MIN_STEPS or now - self._start < length:
            return
        per_step = (now - self._start) / self._steps
        self._start, self._steps = now, 0
        if not self._warm:                  # the first period: lazy compiles, first touches
            self._warm = True
            return
        self.per_step[self.current] = per_step
        self.history.append((self.current, per_step))
        self._decide()

    def _use(self, n: int) -> None:
        if n != self.current:
            self.current = n
            self.switches += 1
            self.set_threads(n)

    def _decide(self) -> None:
        other = 1 if self.current == self.most else self.most
        if self.probing_from is not None:   # a probe period just ended: compare
            back = self.probing_from
            self.probing_from = None
            if self.per_step[self.current] < BETTER * self.per_step[back]:
                self.confirming_from = back  # won once: stay a period to be sure
            else:
                self._use(back)
                self.gap = min(2 * self.gap, MAX_GAP)
                self.until_probe = self.gap
            return
        if self.confirming_from is not None:  # the period after a won probe: win again
            back = self.confirming_from
            self.confirming_from = None
            if self.per_step[self.current] < BETTER * self.per_step[back]:
                self.gap = SWITCH_GAP       # a new regime: look again soon
            else:                           # a lucky period: back, as after a lost probe
                self._use(back)
                self.gap = min(2 * self.gap, MAX_GAP)
            self.until_probe = self.gap
            return
        self.until_probe -= 1
        if self.until_probe <= 0:
            self.probing_from = self.current
            self._use(other)

    def summary(self) -> dict:
        mean = {n: sum(s for k, s in self.history if k == n) / max(1, sum(
            1 for k, _ in self.history if k == n)) for n in {k for k, _ in self.history}}
        return {"threads_at_end": self.current, "thread_switches": self.switches,
                "seconds_per_step_by_threads": {str(k): v for k, v in sorted(mean.items())},
                "thread_periods": [[k, s] for k, s in self.history[-MAX_REPORTED:]]}
