"""Row-by-row CSV writers (flushed after every row, so an interrupted run keeps its rows)."""
from __future__ import annotations

import csv
from pathlib import Path

LOAD_COLUMNS = ("time", "Fx", "Fy", "Fz", "Mx", "My", "Mz")
ENERGY_COLUMNS = ("time", "kinetic", "internal", "plastic_work", "contact_work",
                  "external_work", "balance_error", "crushed_work", "crushing_work",
                  "viscous_dissipation")
# crushed_work: dissipated in the crushed state (constitutive/crushed.py); crushing_work: that
# plus the intact ice's plastic work, the work the ice absorbs in crushing;
# viscous_dissipation: artificial viscosity, stabilisation and hourglass control (part of
# "internal", which is the stress work plus this)
# FEM (method.name = "fem") adds: hourglass dissipation, mass of the eroded elements, mass
# taken off the nodes (erosion_mass = "remove"), stress work of the eroded elements, kinetic
# energy of the removed mass
FEM_ENERGY_COLUMNS = ("hourglass_energy", "eroded_mass", "removed_mass", "eroded_energy",
                      "eroded_kinetic", "added_mass", "scaling_kinetic")


class RowWriter:
    def __init__(self, path: Path, columns):
        self.path = Path(path)
        self.columns = tuple(columns)
        self._fh = None
        self._csv = None

    def open(self):
        self._fh = open(self.path, "w", newline="")
        self._csv = csv.writer(self._fh)
        self._csv.writerow(self.columns)
        self._fh.flush()

    def size(self) -> int:
        """Bytes written so far (every row is flushed)."""
        return self._fh.tell() if self._fh is not None else 0

    def digest(self) -> str:
        """SHA-256 of what was written so far."""
        import hashlib
        self._fh.flush()
        with open(self.path, "rb") as fh:
            return hashlib.sha256(fh.read(self.size())).hexdigest()

    def reopen(self, size: int, digest: str | None = None):
        """Continue a file from a checkpoint: cut it back to its first ``size`` bytes (the
        rows written by the checkpoint's time, whose SHA-256 must be ``digest``) and append
        from there."""
        import hashlib
        from ..errors import CaseError
        try:
            with open(self.path, "rb") as fh:
                head = fh.read(size)
        except OSError as exc:
            raise CaseError(f"cannot resume {self.path.name}: {exc}") from None
        if len(head) < size or (digest is not None
                                and hashlib.sha256(head).hexdigest() != digest):
            raise CaseError(f"cannot resume: {self.path.name} was changed or truncated since "
                            "the checkpoint was written")
        fh = open(self.path, "r+", newline="")
        fh.truncate(size)
        fh.seek(size)
        self._fh = fh
        self._csv = csv.writer(fh)

    def row(self, values):
        try:
            self._csv.writerow([f"{float(v):.9g}" for v in values])
            self._fh.flush()
        except OSError as exc:                   # disk full, quota, file-size limit
            from ..errors import OutputWriteFailed
            raise OutputWriteFailed(f"writing {self.path} failed ({exc.strerror or exc})") \
                from None

    def close(self):
        if self._fh is not None:
            try:
                self._fh.close()
            except OSError:           # the rows that did not fit: the write already failed
                pass
            self._fh = None


class LoadsWriter(RowWriter):
    """loads.csv: time, Fx..Mz in s, N, N m (reaction on the structure, interval means)."""

    def __init__(self, out_dir):
        super().__init__(Path(out_dir) / "loads.csv", LOAD_COLUMNS)

    def write(self, frame):
        self.row([frame.t, *frame.reaction])


# structure.csv: where the structure is and how it moves at the row's time (its pose at the
# waterline: the translation, the twist about the vertical axis, their rates, the
# translation's acceleration), then the ice's load on it over the row's interval (the mean, as
# loads.csv's), which loads.csv's support reaction differs from by the structure's own
# inertia, spring and damping; an elastic column adds its top's displacement and velocity
# (the structure model's extra_columns)
STRUCTURE_COLUMNS = ("time", "ux", "uy", "uz", "rz", "vx", "vy", "vz", "wz", "ax", "ay", "az",
                     "ice_Fx", "ice_Fy", "ice_Fz", "ice_Mx", "ice_My", "ice_Mz")


class StructureWriter(RowWriter):
    """structure.csv in s, m, rad, m/s, rad/s, m/s^2, N, N m (STRUCTURE_COLUMNS)."""

    def __init__(self, out_dir, extra_columns=()):
        super().__init__(Path(out_dir) / "structure.csv", STRUCTURE_COLUMNS + tuple(extra_columns))

    def write(self, frame):
        row = frame.structure_row
        self.row([frame.t] + [row[k] for k in self.columns[1:]])


class EnergyWriter(RowWriter):
    """energy.csv in J."""

    def __init__(self, out_dir, extra_columns=()):
        super().__init__(Path(out_dir) / "energy.csv", ENERGY_COLUMNS + tuple(extra_columns))

    def write(self, frame):
        e = frame.energy
        self.row([frame.t] + [e[k] for k in self.columns[1:]])


def read_csv(path, partial: bool = False) -> dict:
    """Read one of our CSV files into {column: numpy array}; ``partial``: skip a last row cut
    short (a write that failed part way)."""
    import warnings

    import numpy as np
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # the skipped row is reported by the caller
        data = np.genfromtxt(path, delimiter=",", names=True, ndmin=1,
                             invalid_raise=not partial)
    if data.size == 0:
        with open(path) as fh:
            cols = fh.readline().strip().split(",")
        return {c: np.zeros(0) for c in cols}
    return {name: np.atleast_1d(data[name]).astype(float) for name in data.dtype.names}
