"""ParaView output: VTU particle frames (meshio) indexed by a PVD collection, and the
structure surface. The PVD index is rewritten after every frame, so it is valid at any time.
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np



def _von_mises(stress: np.ndarray) -> np.ndarray:
    p = np.trace(stress, axis1=1, axis2=2) / 3.0
    dev = stress - p[:, None, None] * np.eye(3)
    return np.sqrt(1.5 * np.einsum("nij,nij->n", dev, dev))


def particle_fields(model, state) -> dict[str, np.ndarray]:
    stress = state.stress
    return {
        "displacement": state.position - model.position0,
        "velocity": state.velocity,
        "stress": stress.reshape(-1, 9),
        "von_mises": _von_mises(stress),
        "pressure": -np.trace(stress, axis1=1, axis2=2) / 3.0,
        "plastic_strain": state.plastic_strain,
        "failed": state.failed.astype(np.int32),
        "density": state.density,
        "contact_force": state.contact_force,
    }


def cylinder_surface(radius: float, z0: float, z1: float, segments: int = 64):
    """Triangulated lateral surface of the column (points, triangles)."""
    ang = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    ring = np.stack([radius * np.cos(ang), radius * np.sin(ang)], axis=1)
    pts = np.vstack([np.column_stack([ring, np.full(segments, z0)]),
                     np.column_stack([ring, np.full(segments, z1)])])
    k = np.arange(segments)
    k1 = (k + 1) % segments
    tris = np.vstack([np.column_stack([k, k1, k + segments]),
                      np.column_stack([k1, k1 + segments, k + segments])])
    return pts, tris


class VTKWriter:
    """particles.pvd + vtk/particles_NNNNN.vtu; vtk/structure.vtu written once."""

    def __init__(self, out_dir, structure_mesh=None):
        self.out_dir = Path(out_dir)
        self.vtk_dir = self.out_dir / "vtk"
        self.structure_mesh = structure_mesh
        self.entries: list[tuple[float, str]] = []

    def open(self):
        self.vtk_dir.mkdir(parents=True, exist_ok=True)
        if self.structure_mesh is not None:
            pts, tris = self.structure_mesh
            meshio.write(self.vtk_dir / "structure.vtu",
                         meshio.Mesh(pts, [("triangle", tris)]), binary=True)

    def write(self, frame):
        name = f"particles_{len(self.entries):05d}.vtu"
        x = frame.state.position
        cells = [("vertex", np.arange(x.shape[0]).reshape(-1, 1))]
        mesh = meshio.Mesh(x, cells, point_data=particle_fields(frame.model, frame.state))
        meshio.write(self.vtk_dir / name, mesh, binary=True)
        self.entries.append((frame.t, f"vtk/{name}"))
        self._write_pvd()

    def _write_pvd(self):
        lines = ['<?xml version="1.0"?>',
                 '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
                 "  <Collection>"]
        for t, f in self.entries:
            lines.append(f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>')
        if self.structure_mesh is not None:
            lines.append('    <DataSet timestep="0" group="" part="1" file="vtk/structure.vtu"/>')
        lines += ["  </Collection>", "</VTKFile>", ""]
        tmp = self.out_dir / "particles.pvd.tmp"
        tmp.write_text("\n".join(lines))
        tmp.replace(self.out_dir / "particles.pvd")

    def close(self):
        pass
