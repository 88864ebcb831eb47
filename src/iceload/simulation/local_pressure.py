"""The local pressures of a run on a mesh structure: the face pressures of the VTP frames and
the local-pressure history (local_pressure.csv), from the structure's face and panel impulses
(structure/structure.record_structure_loads)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.csv import RowWriter


class LocalPressure:
    """Face pressures for the VTP frames and the local-pressure history (local_pressure.csv:
    time, peak panel pressure and the panel's centre): the largest mean contact force over an
    output interval on any 0.5 m cube of a fixed grid over the structure's surface, divided by
    the panel area 0.25 m^2 (our equivalent of a 0.5 x 0.5 m design panel)."""
    CHECKPOINT_EXCLUDE = ("writer",)       # its file is cut back and reopened on resume

    def __init__(self, structure, out_dir):
        self.structure = structure
        self.active = getattr(structure, "mesh", None) is not None
        self._last = structure.panel_impulse.copy() if self.active else None
        self.peak = 0.0
        self.time_of_peak = 0.0
        self.writer = None
        if self.active:
            self.writer = RowWriter(Path(out_dir) / "local_pressure.csv",
                                    ("time", "peak_panel_pressure", "x", "y", "z"))

    def open(self):
        if self.writer is not None:
            self.writer.open()

    def close(self):
        if self.writer is not None:
            self.writer.close()

    def faces(self, interval):
        if not self.active:
            return None
        if interval <= 0.0:
            return np.zeros(len(self.structure.face_area))
        return self.structure.interval_face_pressure(interval)

    def panels(self, interval, t):
        if not self.active or interval <= 0.0:
            return
        imp = self.structure.panel_impulse
        f = np.linalg.norm(imp - self._last, axis=-1) / interval
        self._last[:] = imp
        if not f.size:
            return
        k = np.unravel_index(int(np.argmax(f)), f.shape)
        size = self.structure.panel_size
        p = float(f[k]) / size ** 2
        centre = self.structure.panel_origin + (np.array(k) + 0.5) * size
        self.writer.row([t, p, *centre])
        if p > self.peak:
            self.peak, self.time_of_peak = p, t

    def summary(self):
        if not self.active:
            return {}
        return {"peak_local_pressure": self.peak,
                "time_of_peak_local_pressure": self.time_of_peak,
                "local_pressure_panel_m": self.structure.panel_size,
                "structure_model": self.structure.model_name}
