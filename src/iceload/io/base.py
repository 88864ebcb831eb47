"""Writer protocol: the runner only knows open / write(frame) / close."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass
class Frame:
    t: float
    step: int
    model: object
    state: object
    reaction: np.ndarray       # (6,) Fx Fy Fz Mx My Mz, interval mean
    energy: dict
    face_pressure: np.ndarray | None = None   # (faces,) Pa, interval mean
    structure_row: dict | None = None         # structure.csv's values (structure.kinematics)


class Writer(Protocol):
    def open(self) -> None: ...
    def write(self, frame: Frame) -> None: ...
    def close(self) -> None: ...
