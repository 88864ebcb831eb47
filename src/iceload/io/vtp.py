"""Minimal VTK XML PolyData (.vtp) writer for triangle surfaces with cell data.

meshio, our VTU writer, does not write PolyData; this writes the ASCII XML form that
ParaView reads (points, triangle connectivity, float64 cell arrays of 1 or 3 components).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _array(name, values, ncomp):
    flat = " ".join(f"{v:.9g}" for v in np.asarray(values, dtype=np.float64).ravel())
    return (f'        <DataArray type="Float64" Name="{name}" NumberOfComponents="{ncomp}" '
            f'format="ascii">{flat}</DataArray>')


def write_vtp(path: Path, points: np.ndarray, triangles: np.ndarray,
              cell_data: dict[str, np.ndarray]) -> None:
    points = np.asarray(points, dtype=np.float64)
    triangles = np.asarray(triangles, dtype=np.int64)
    nt = len(triangles)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">',
             "  <PolyData>",
             f'    <Piece NumberOfPoints="{len(points)}" NumberOfVerts="0" NumberOfLines="0" '
             f'NumberOfStrips="0" NumberOfPolys="{nt}">',
             "      <Points>", _array("Points", points, 3), "      </Points>",
             "      <Polys>",
             '        <DataArray type="Int64" Name="connectivity" format="ascii">'
             + " ".join(map(str, triangles.ravel())) + "</DataArray>",
             '        <DataArray type="Int64" Name="offsets" format="ascii">'
             + " ".join(map(str, 3 * np.arange(1, nt + 1))) + "</DataArray>",
             "      </Polys>",
             "      <CellData>"]
    for name, values in cell_data.items():
        values = np.asarray(values)
        lines.append(_array(name, values, 1 if values.ndim == 1 else values.shape[1]))
    lines += ["      </CellData>", "    </Piece>", "  </PolyData>", "</VTKFile>", ""]
    Path(path).write_text("\n".join(lines))
