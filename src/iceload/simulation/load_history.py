"""The support reaction of every step, and the load figures computed from it.

``loads.csv`` rows are means over output intervals, so a figure taken from them would change
with ``time.output_interval`` (a peak read off 0.5 ms rows was 23 times the one read off
50 ms rows). The figures in ``summary.json`` are therefore computed here from every step:

- the **filter** is a trailing moving average of fixed width ``time.load_filter`` (0.02 s by
  default) over the per-step reaction, F_f(t) = (I(t) - I(t - w)) / w with I the impulse
  (exact for any dt; over the first w seconds the mean of what has been);
- the **start-up window** runs from t = 0 to t_s = max(first contact + ``time.startup``,
  ``time.ramp``): the first contact of a straight ice edge is an elastic impact, not crushing;
- the **crushing peak** ``peak_horizontal_force`` is the largest filtered horizontal
  resultant for t >= t_s; the unfiltered per-step peak and the start-up peak are reported
  beside it under their own names;
- the **steady part** starts once the drive has pushed the ice edge so far into the
  structure's waterline section that the nominal contact width (the section's extent across
  the drift within the indented depth) reaches 90 % of the section's full width, and not
  before t_s; its mean horizontal load ``mean_horizontal_force`` is the resultant of the
  time means of Fx and Fy over it (exact, from the impulses). Not the time mean of the
  per-step |F_h|: an elastic column's clamp reaction carries the column's vibration, and
  where that swings through zero (a whole model with lateral loads: pyramids turned 11.25
  degrees to the drift, MLS, 0.25 m) the mean of |F_h| rectified it into 2.86 MN against a
  mean Fx of 0.20 MN. Its spread, standard error and halves are those of the load along the
  mean's direction. When the width is not reached within the run, the steady part is
  the whole run after t_s and ``steady_basis`` says so; so it is when the width is reached
  so late that less than MIN_STEADY (a fifth) of the run after t_s would be left;
- the **uncertainty of the steady mean** ``mean_horizontal_force_stderr``: crushing loads
  fluctuate in correlated cycles (a window of a third of a second can differ from the next by
  a factor 2), so the standard error is std sqrt(tau / N) over 1 ms bins with tau their
  integrated autocorrelation time (``load_correlation_time_s``); N / tau is
  ``steady_independent_samples``. With fewer than MIN_INDEPENDENT of them the error estimate
  is itself rough (a run too short for its cycles; the CLI says so). Two runs' means differ
  significantly only beyond about twice their combined error;
- **drift** ``steady_halves`` (the means of the steady window's two halves) and
  ``steady_drift``: true when they differ by more than DRIFT_FRACTION and more than twice
  their combined error - the load is still building up (or decaying) and the steady mean
  depends on the window; the summary warns. Found on the smooth column at 0.125 m: 1.97 MN
  over 0.43-1 s, 2.56 MN over 1-2 s, while the 0.25 m run was level from 0.3 s.

It also integrates, per step, the horizontal force that failed (crushed) particles put on the
structure, and the largest out-of-plane speed |v_z| of the ice, so that a user sees whether
the crushed layer carries the load and stays in the sheet's plane.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

WIDTH_FRACTION = 0.9     # steady part: nominal contact width >= 90 % of the full width
MIN_STEADY = 0.2         # ... and lasting at least this share of the run after the start-up
UNCERTAINTY_BIN = 1e-3   # s: bins of the steady load for its autocorrelation
SOKAL_C = 5.0            # automatic window of the integrated autocorrelation time (Sokal)
MIN_INDEPENDENT = 10.0   # fewer independent samples than this: the mean's error is itself rough
DRIFT_FRACTION = 0.1     # halves of the steady window differing by more: a drift (if significant)


def integrated_time(x, c: float = SOKAL_C) -> float:
    """Integrated autocorrelation time of the series ``x`` in samples,
    tau = 1 + 2 sum_k rho(k), the sum cut at the first window M >= c tau(M) (Sokal's automatic
    windowing, A. Sokal, "Monte Carlo methods in statistical mechanics", 1997, sec. 3; the
    estimator emcee uses). For uncorrelated samples tau = 1; the standard error of the mean of
    N samples is std(x) sqrt(tau / N). Returns N when no window satisfies the rule (the series
    is one correlated excursion: a single independent sample)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 2:
        return float(max(n, 1))
    y = x - x.mean()
    var = float(y @ y) / n
    if var <= 0.0:
        return 1.0
    size = 1 << (2 * n - 1).bit_length()
    f = np.fft.rfft(y, size)
    acf = np.fft.irfft(f * np.conj(f), size)[:n] / (n * var)   # biased estimator, rho(0) = 1
    taus = 2.0 * np.cumsum(acf) - 1.0
    ok = np.arange(n) >= c * taus
    if not ok.any():
        return float(n)
    return float(min(max(taus[np.argmax(ok)], 1.0), n))


def halves(impulse_times, impulse, t0, t1):
    """([mean over the first half, mean over the second half] of [t0, t1], and whether they
    differ significantly: by more than DRIFT_FRACTION of the mean and more than twice their
    combined standard error - the load is still building up or decaying, and the steady mean
    depends on where the window starts)."""
    tm = 0.5 * (t0 + t1)
    i0, im, i1 = np.interp([t0, tm, t1], impulse_times, impulse)
    m1, m2 = (im - i0) / (tm - t0), (i1 - im) / (t1 - tm)
    e1 = mean_uncertainty(impulse_times, impulse, t0, tm, UNCERTAINTY_BIN)[0]
    e2 = mean_uncertainty(impulse_times, impulse, tm, t1, UNCERTAINTY_BIN)[0]
    mean = 0.5 * (m1 + m2)
    drift = bool(e1 is not None and e2 is not None and abs(mean) > 0.0
                 and abs(m2 - m1) > DRIFT_FRACTION * abs(mean)
                 and abs(m2 - m1) > 2.0 * math.hypot(e1, e2))
    return [float(m1), float(m2)], drift


def mean_uncertainty(impulse_times, impulse, t0, t1, bin_width):
    """(standard error of the time mean of F over [t0, t1], correlation time in s, number of
    independent samples) from the cumulative impulse: F is averaged exactly over bins of
    ``bin_width`` and the bins' integrated autocorrelation time gives the error."""
    nb = int((t1 - t0) / bin_width)
    if nb < 4:
        return None, None, None
    edges = t0 + bin_width * np.arange(nb + 1)
    ie = np.interp(edges, impulse_times, impulse)
    x = np.diff(ie) / bin_width
    tau = integrated_time(x)
    err = float(x.std() * math.sqrt(tau / nb))
    return err, tau * bin_width, nb / tau


@njit(cache=True)
def crushed_contact(contact_force, crushed, boundary, velocity, vertical):
    """(Fx, Fy) that the points flagged ``crushed`` put on the structure (N, the reaction's
    sign) and the largest |v_vertical| of the points off the prescribed band (m/s)."""
    fx = 0.0
    fy = 0.0
    vmax = 0.0
    for i in range(contact_force.shape[0]):
        if crushed[i]:
            fx -= contact_force[i, 0]
            fy -= contact_force[i, 1]
        if not boundary[i]:
            s = abs(velocity[i, vertical])
            if s > vmax:
                vmax = s
    return fx, fy, vmax


class _Growing:
    """Columns of float64 that grow by doubling (no per-step allocation)."""

    def __init__(self, columns: int, capacity: int = 4096):
        self.data = np.zeros((capacity, columns))
        self.n = 0

    def append(self, row):
        if self.n == self.data.shape[0]:
            self.data = np.concatenate([self.data, np.zeros_like(self.data)])
        self.data[self.n] = row
        self.n += 1

    def view(self) -> np.ndarray:
        return self.data[:self.n]


def moving_average(t, impulse, width):
    """Trailing mean over [t_k - width, t_k] from the cumulative impulse at the step times
    (t ascending, impulse[k] = int_0^t_k F dt, both without the t = 0 point)."""
    tt = np.concatenate([[0.0], t])
    ii = np.concatenate([[0.0], impulse])
    before = np.interp(t - width, tt, ii)
    span = np.minimum(width, t)
    return (impulse - before) / np.maximum(span, 1e-300)


def contact_width(outline, half_width):
    """(front x, full width, w(depth)) of a waterline section given as segments (k, 2, 2):
    w(depth) is the section's extent in y within ``depth`` of its front, restricted to
    |y| <= half_width (the ice's half width). None when the section is empty."""
    if outline is None or len(outline) == 0:
        return None
    # densify the segments so that the extent is resolved between their end points
    seg = np.asarray(outline, dtype=float)
    a = seg[:, 0]
    b = seg[:, 1]
    s = np.linspace(0.0, 1.0, 9)[None, :, None]
    pts = (a[:, None, :] + s * (b - a)[:, None, :]).reshape(-1, 2)
    pts = pts[np.abs(pts[:, 1]) <= half_width]
    if not len(pts):
        return None
    order = np.argsort(pts[:, 0])
    x = pts[order, 0]
    ymax = np.maximum.accumulate(pts[order, 1])
    ymin = np.minimum.accumulate(pts[order, 1])
    front = float(x[0])
    full = float(ymax[-1] - ymin[-1])

    def width(depth):
        k = np.searchsorted(x, front + depth, side="right") - 1
        return 0.0 if k < 0 else float(ymax[k] - ymin[k])

    return front, full, width


class LoadHistory:
    """Per-step record: time, the cumulative impulses of Fx, Fy, of the horizontal resultant
    |F_h| and of the crushed particles' Fx, and the largest out-of-plane speed."""

    def __init__(self, filter_width: float, startup: float, ramp: float):
        self.filter_width = float(filter_width)
        self.startup = float(startup)
        self.ramp = float(ramp)
        self._rows = _Growing(6)
        self._acc = np.zeros(4)
        self.first_contact = math.nan

    def record(self, t, dt, reaction, crushed_fx, crushed_fy, vz_max):
        fx, fy = float(reaction[0]), float(reaction[1])
        fh = math.hypot(fx, fy)
        if fh > 0.0 and math.isnan(self.first_contact):
            self.first_contact = t - dt
        self._acc += dt * np.array([fx, fy, fh, crushed_fx])
        self._rows.append((t, *self._acc, vz_max))

    @property
    def steps(self) -> int:
        return self._rows.n

    def current_filtered(self) -> float:
        """The filtered horizontal load at the last step (N), for the progress line."""
        d = self._rows.view()
        if not len(d):
            return 0.0
        t = d[-1, 0]
        k = np.searchsorted(d[:, 0], t - self.filter_width)
        k0 = max(0, k - 1)
        span = t - d[k0, 0] if k > 0 else t
        if span <= 0.0:
            return 0.0
        base = d[k0, 1:3] if k > 0 else 0.0
        fx, fy = (d[-1, 1:3] - base) / span
        return math.hypot(fx, fy)

    def startup_end(self) -> float:
        t_c = self.first_contact if math.isfinite(self.first_contact) else 0.0
        return max(t_c + self.startup, self.ramp)

    def series(self):
        """(t, filtered Fx, filtered Fy, filtered |F_h|, per-step |F_h|) arrays."""
        d = self._rows.view()
        if not len(d):
            z = np.zeros(0)
            return z, z, z, z, z
        t = d[:, 0]
        fx = moving_average(t, d[:, 1], self.filter_width)
        fy = moving_average(t, d[:, 2], self.filter_width)
        dt = np.diff(np.concatenate([[0.0], t]))
        raw = np.diff(np.concatenate([[0.0], d[:, 3]])) / np.maximum(dt, 1e-300)
        return t, fx, fy, np.hypot(fx, fy), raw

    def figures(self, drive_depth, width_info) -> dict:
        """The summary's load figures. ``drive_depth(t)``: how far (m) the drive has pushed
        the ice edge into the structure by time t; ``width_info``: contact_width() of the
        structure's waterline section, or None (2D: the wall's full width from the start)."""
        d = self._rows.view()
        t, fx, fy, fh, raw = self.series()
        ts = self.startup_end()
        out = {"load_filter": f"trailing moving average of {self.filter_width:g} s over every "
                              "step's support reaction",
               "load_filter_width_s": self.filter_width,
               "first_contact_time": self.first_contact if math.isfinite(self.first_contact)
               else None,
               "crushing_window_start": ts}
        if not len(t):
            out.update(peak_horizontal_force=0.0, peak_Fx=0.0, time_of_peak=0.0,
                       peak_horizontal_force_unfiltered=0.0, peak_first_contact=0.0,
                       peak_first_contact_unfiltered=0.0, mean_horizontal_force=0.0,
                       steady_window=None, steady_basis="no steps", crushed_load_fraction=None,
                       max_out_of_plane_speed=0.0)
            return out
        late = t >= ts
        early = ~late
        if late.any():
            k = int(np.flatnonzero(late)[np.argmax(fh[late])])
            out["peak_horizontal_force"] = float(fh[k])
            out["time_of_peak"] = float(t[k])
            out["peak_Fx"] = float(fx[late].max())
        else:
            out.update(peak_horizontal_force=0.0, time_of_peak=0.0, peak_Fx=0.0)
        out["peak_horizontal_force_unfiltered"] = float(raw.max())
        out["peak_first_contact"] = float(fh[early].max()) if early.any() else 0.0
        out["peak_first_contact_unfiltered"] = float(raw[early].max()) if early.any() else 0.0
        t0, basis = ts, ("after the start-up window (the nominal contact width did not reach "
                         f"{WIDTH_FRACTION:.0%} of the structure's within the run)")
        t1 = float(t[-1])
        if width_info is None:
            basis = "after the start-up window (plane strain: full contact width)"
        else:
            _, full, width = width_info
            reached = [tk for tk in t[late] if width(drive_depth(tk)) >= WIDTH_FRACTION * full] \
                if full > 0 else []
            if reached and t1 - reached[0] >= MIN_STEADY * (t1 - ts):
                t0 = float(reached[0])
                basis = (f"nominal contact width >= {WIDTH_FRACTION:.0%} of the structure's "
                         f"{full:.3g} m (from t = {t0:.3g} s)")
            elif reached:
                basis = ("after the start-up window (the nominal contact width reached "
                         f"{WIDTH_FRACTION:.0%} of the structure's {full:.3g} m only at "
                         f"t = {reached[0]:.3g} s)")
        out["steady_window"] = [t0, t1]
        out["steady_basis"] = basis
        if t1 > t0:
            ic0 = np.interp(t0, t, d[:, 4])
            mean_x = (d[-1, 1] - np.interp(t0, t, d[:, 1])) / (t1 - t0)
            mean_y = (d[-1, 2] - np.interp(t0, t, d[:, 2])) / (t1 - t0)
            # the load along its mean direction: the steady mean is the resultant of the
            # time means of Fx and Fy, not the time mean of |F_h| (which rectifies a reaction
            # that vibrates through zero: an elastic column's clamp, module docstring)
            mean_h = math.hypot(mean_x, mean_y)
            ex, ey = (mean_x / mean_h, mean_y / mean_h) if mean_h > 0.0 else (1.0, 0.0)
            along = ex * d[:, 1] + ey * d[:, 2]
            out["mean_horizontal_force"] = float(mean_h)
            out["crushed_load_fraction"] = float((d[-1, 4] - ic0) / (t1 - t0) / mean_x) \
                if abs(mean_x) > 0.0 else None
            steady = t >= t0
            out["peak_steady"] = float(fh[steady].max())
            out["std_horizontal_force"] = float((ex * fx + ey * fy)[steady].std())
            err, tau_s, n_ind = mean_uncertainty(t, along, t0, t1, UNCERTAINTY_BIN)
            out["mean_horizontal_force_stderr"] = err
            out["load_correlation_time_s"] = tau_s
            out["steady_independent_samples"] = n_ind
            out["steady_halves"], out["steady_drift"] = halves(t, along, t0, t1)
        else:
            out.update(mean_horizontal_force=0.0, crushed_load_fraction=None, peak_steady=0.0,
                       std_horizontal_force=0.0, mean_horizontal_force_stderr=None,
                       load_correlation_time_s=None, steady_independent_samples=None,
                       steady_halves=None, steady_drift=None)
        out["max_out_of_plane_speed"] = float(d[late, 5].max()) if late.any() else 0.0
        return out
