"""Structure shapes as watertight triangle meshes (trimesh).

The column is the z axis through x = y = 0 from ``base_z`` to ``top_z``. An add-on is a
separate closed solid that overlaps the column (its inner face lies ``EMBED`` inside the
column wall), so the structure is the union of its components; its signed distance is the
minimum of theirs (geometry/sdf.py). Every component is checked: watertight, consistently
wound, outward normals (positive volume).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from ..errors import CaseError

SECTIONS = 256          # facets around the circumference (radial facet error 0.008 % of R)
EMBED = 0.1             # m, how far an add-on reaches into the column


@dataclass(frozen=True)
class StructureGeometry:
    """The structure's closed components and whether it is the analytic smooth column."""
    components: tuple          # of trimesh.Trimesh
    analytic_cylinder: bool
    radius: float              # column radius (m)

    def merged(self) -> trimesh.Trimesh:
        return trimesh.util.concatenate(list(self.components))


def cylinder(radius: float, base_z: float, top_z: float) -> trimesh.Trimesh:
    m = trimesh.creation.cylinder(radius=radius, height=top_z - base_z, sections=SECTIONS)
    m.apply_translation([0.0, 0.0, 0.5 * (base_z + top_z)])
    return m


def pyramid(radius, count_index, count, base_height, base_width, protrusion, apex_z, phase_deg):
    """One pyramid: rectangular base on (inside) the column surface, apex protruding radially."""
    phi = math.radians(phase_deg) + 2.0 * math.pi * count_index / count
    r_in = radius - EMBED
    # half-width measured on the column surface; the base corners sit at radius r_in
    hw = 0.5 * base_width
    hh = 0.5 * base_height
    local = np.array([
        [r_in, -hw, apex_z - hh], [r_in, hw, apex_z - hh],
        [r_in, hw, apex_z + hh], [r_in, -hw, apex_z + hh],
        [radius + protrusion, 0.0, apex_z],
    ])
    faces = np.array([[0, 2, 1], [0, 3, 2],            # base (facing the axis)
                      [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    c, s = math.cos(phi), math.sin(phi)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    m = trimesh.Trimesh(local @ rot.T, faces, process=True)
    trimesh.repair.fix_normals(m)
    return m


def ring(radius, outer_diameter, upper_angle_deg, lower_angle_deg, edge_z):
    """Knife-edge collar: solid of revolution of the profile (r, z) inner-bottom -> edge ->
    inner-top, closed along the inner radius (inside the column wall)."""
    ro = 0.5 * outer_diameter
    r_in = radius - EMBED
    run = ro - r_in
    z_top = edge_z + run * math.tan(math.radians(upper_angle_deg))
    z_bot = edge_z - run * math.tan(math.radians(lower_angle_deg))
    profile = np.array([[r_in, z_top], [ro, edge_z], [r_in, z_bot], [r_in, z_top]])
    m = trimesh.creation.revolve(profile, sections=SECTIONS)
    trimesh.repair.fix_normals(m)
    return m


def check_stl(path) -> None:
    """CaseError unless the file is a binary STL (84 header bytes and 50 per triangle, the
    count the header gives) or ASCII STL ("solid" ... "facet" ... in ASCII). Random bytes
    otherwise reached trimesh's text decoding, whose error named a missing optional package
    (charset_normalizer) instead of the file."""
    p = Path(path)
    size = p.stat().st_size
    with open(p, "rb") as f:
        head = f.read(84)
        if size >= 84 and 84 + 50 * int.from_bytes(head[80:84], "little") == size:
            return
        f.seek(0)
        text = f.read(min(size, 4096))
    try:
        start = text.decode("ascii").lstrip().lower()
    except UnicodeDecodeError:
        start = ""
    if start.startswith("solid") and ("facet" in start or size <= len(text)):
        return
    count = int.from_bytes(head[80:84], "little") if size >= 84 else 0
    raise CaseError(f"structure.mesh.file = {str(path)!r}: not an STL file: not ASCII STL, and "
                    f"as binary STL its header gives {count:,} triangles, which take "
                    f"{84 + 50 * count:,} bytes, against the file's {size:,}")


def load_mesh(cfg) -> trimesh.Trimesh:
    if Path(cfg.file).suffix.lower() == ".stl" and Path(cfg.file).is_file():
        check_stl(cfg.file)
    try:
        m = trimesh.load(cfg.file, force="mesh")
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise CaseError(f"structure.mesh.file = {cfg.file!r}: cannot be read ({exc})") from None
    if not isinstance(m, trimesh.Trimesh) or len(m.faces) == 0:
        raise CaseError(f"structure.mesh.file = {cfg.file!r}: contains no triangles")
    m = m.copy()
    m.apply_scale(cfg.scale)
    th = math.radians(cfg.rotation_z)
    m.apply_transform(trimesh.transformations.rotation_matrix(th, [0, 0, 1]))
    m.apply_translation(cfg.offset)
    return m


def check_component(m: trimesh.Trimesh, what: str) -> None:
    if not m.is_watertight:
        raise CaseError(f"{what}: the mesh is not watertight ({len(m.faces)} faces, open edges); "
                        "close its holes")
    if not m.is_winding_consistent:
        raise CaseError(f"{what}: the mesh's triangles are not consistently oriented")
    if m.volume <= 0.0:
        raise CaseError(f"{what}: the mesh's normals point inwards (volume {m.volume:.3g} m^3); "
                        "flip the faces")


def build_structure(structure) -> StructureGeometry:
    """StructureSection -> StructureGeometry (raises CaseError for unusable meshes)."""
    shape = structure.shape.value
    radius = 0.5 * structure.diameter
    col = cylinder(radius, structure.base_z, structure.top_z)
    if shape == "cylinder":
        comps = (col,)
    elif shape == "pyramids":
        p = structure.pyramids
        comps = (col,) + tuple(pyramid(radius, k, p.count, p.base_height, p.base_width,
                                       p.protrusion, p.apex_z, p.phase) for k in range(p.count))
    elif shape == "ring":
        r = structure.ring
        comps = (col, ring(radius, r.outer_diameter, r.upper_angle, r.lower_angle, r.edge_z))
    else:
        comps = (load_mesh(structure.mesh),)
    for k, m in enumerate(comps):
        what = (f"structure.mesh.file = {structure.mesh.file!r}" if shape == "mesh"
                else f"structure.shape = {shape!r} (component {k})")
        check_component(m, what)
    return StructureGeometry(comps, shape == "cylinder", radius)


def front_x(geom: StructureGeometry, z_lo: float, z_hi: float, half_width: float) -> float:
    """Smallest x of the structure within the ice's z range and |y| <= half_width (the point
    the drifting ice reaches first). Raises CaseError if the structure does not reach the ice."""
    xs = []
    for m in geom.components:
        for z in np.linspace(z_lo, z_hi, 5):
            v = waterline_segments(m, z).reshape(-1, 3)
            v = v[np.abs(v[:, 1]) <= half_width]
            if len(v):
                xs.append(v[:, 0].min())
    if not xs:
        raise CaseError(f"the structure does not reach the ice: no part of it lies between "
                        f"z = {z_lo:g} and {z_hi:g} m within |y| <= {half_width:g} m")
    return float(min(xs))


def loaded_width(geom: StructureGeometry, z_lo: float, z_hi: float,
                 drift=(1.0, 0.0)) -> tuple[float, float]:
    """The structure's width as the ice meets it, the one definition every reference load
    uses: the largest extent across the drift (horizontal, perpendicular to ``drift``; along
    y for a still sheet) of the structure's sections at LEVELS heights through the ice's
    thickness [z_lo, z_hi], and the height where it is largest. A vertical column gives its
    diameter; a cone or the ring its section at the level of the ice (the ring's knife edge
    when it lies in the ice), the pyramids the column with their protrusion. (0, z_lo) where
    no part of the structure lies at the ice's heights."""
    d = np.asarray(drift, dtype=np.float64)[:2]
    n = np.hypot(*d)
    across = np.array([0.0, 1.0]) if n == 0.0 else np.array([-d[1], d[0]]) / n
    best, level = 0.0, float(z_lo)
    for z in np.linspace(z_lo, z_hi, LEVELS):
        pts = [waterline_segments(m, z).reshape(-1, 3)[:, :2] for m in geom.components]
        pts = np.concatenate(pts) if pts else np.zeros((0, 2))
        if not len(pts):
            continue
        proj = pts @ across
        w = float(proj.max() - proj.min())
        if geom.analytic_cylinder:           # the exact column, not its polygon
            w = 2.0 * geom.radius
        if w > best * (1.0 + 1e-9):
            best, level = w, float(z)
    return best, level


LEVELS = 9


def waterline_segments(mesh: trimesh.Trimesh, z: float) -> np.ndarray:
    """The mesh's section by the plane at height z as line segments (k, 2, 3)."""
    seg = trimesh.intersections.mesh_plane(mesh, plane_normal=[0.0, 0.0, 1.0],
                                           plane_origin=[0.0, 0.0, z])
    return np.asarray(seg, dtype=np.float64).reshape(-1, 2, 3)
