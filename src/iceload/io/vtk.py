"""ParaView output: VTU particle frames (meshio) indexed by a PVD collection, and the
structure surface. The PVD index is rewritten after every frame, so it is valid at any time.
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from .vtp import write_vtp



def von_mises_field(stress: np.ndarray) -> np.ndarray:
    """Von Mises stress of (n, 3, 3) stresses."""
    p = np.trace(stress, axis1=1, axis2=2) / 3.0
    dev = stress - p[:, None, None] * np.eye(3)
    return np.sqrt(1.5 * np.einsum("nij,nij->n", dev, dev))


def particle_fields(model, state) -> dict[str, np.ndarray]:
    stress = state.stress
    return {
        "displacement": state.position - model.position0,
        "velocity": state.velocity,
        "stress": stress.reshape(-1, 9),
        "von_mises": von_mises_field(stress),
        "pressure": -np.trace(stress, axis1=1, axis2=2) / 3.0,
        "plastic_strain": state.plastic_strain,
        "crushed_strain": state.crush[:, 0],
        "volumetric_strain": state.crush[:, 1],
        "failed": state.failed.astype(np.int32),
        "density": state.density / model.mass_scale,   # the ice's own (method.mass_scale)
        "contact_force": state.contact_force,
    }


class VTKWriter:
    """particles.pvd + vtk/particles_NNNNN.vtu, and vtk/structure_NNNNN.vtp with the contact
    pressure on every face of the structure (mean over the last output interval, peak so far,
    impulse so far) as part 1 of the same time step."""

    def __init__(self, out_dir, structure=None, cells=None):
        """``cells(state)``: the frame's VTK cells and cell data (a mesh method's elements),
        or None for vertices (particles); the solver's ``vtk_cells``."""
        self.out_dir = Path(out_dir)
        self.cells = cells
        self.vtk_dir = self.out_dir / "vtk"
        self.structure = structure if getattr(structure, "mesh", None) is not None else None
        self.entries: list[tuple[float, str, str | None]] = []

    def open(self):
        self.vtk_dir.mkdir(parents=True, exist_ok=True)

    def write(self, frame):
        try:
            self._write(frame)
        except OSError as exc:                   # disk full, quota, file-size limit
            from ..errors import OutputWriteFailed
            raise OutputWriteFailed(f"writing the frame {exc.filename or self.vtk_dir} failed "
                                    f"({exc.strerror or exc})") from None

    def _write(self, frame):
        k = len(self.entries)
        name = f"particles_{k:05d}.vtu"
        x = frame.state.position
        own = self.cells(frame.state) if self.cells is not None else None
        if own is not None:                      # e.g. FEM: the live hexahedra, element data
            cells, cell_data = own
        else:
            cells = [("vertex", np.arange(x.shape[0]).reshape(-1, 1))]
            cell_data = None
        mesh = meshio.Mesh(x, cells, point_data=particle_fields(frame.model, frame.state),
                           cell_data=cell_data)
        meshio.write(self.vtk_dir / name, mesh, binary=True)
        sname = None
        if self.structure is not None:
            s = self.structure
            sname = f"structure_{k:05d}.vtp"
            write_vtp(self.vtk_dir / sname, s.world_vertices(), s.mesh.faces,
                      {"contact_pressure": frame.face_pressure,
                       "peak_contact_pressure": s.face_peak_pressure,
                       "contact_impulse": s.face_impulse,
                       "face_area": s.face_area})
        self.entries.append((frame.t, f"vtk/{name}", f"vtk/{sname}" if sname else None))
        self._write_pvd()

    def resume(self, entries):
        """Continue from a checkpoint: its frames are ``entries``; later ones are removed."""
        self.open()
        self.entries = list(entries)
        k = len(self.entries)
        for pattern in ("particles_*.vtu", "structure_*.vtp"):
            for f in self.vtk_dir.glob(pattern):
                stem = f.stem.rsplit("_", 1)[-1]
                if stem.isdigit() and int(stem) >= k:
                    f.unlink()
        self._write_pvd()

    def _write_pvd(self):
        lines = ['<?xml version="1.0"?>',
                 '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
                 "  <Collection>"]
        for t, f, sf in self.entries:
            lines.append(f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>')
            if sf:
                lines.append(f'    <DataSet timestep="{t:.9g}" group="" part="1" '
                             f'file={quoteattr(sf)}/>')
        lines += ["  </Collection>", "</VTKFile>", ""]
        tmp = self.out_dir / "particles.pvd.tmp"
        tmp.write_text("\n".join(lines))
        tmp.replace(self.out_dir / "particles.pvd")

    def close(self):
        pass
