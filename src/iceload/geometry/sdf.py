"""Signed-distance grid of a structure: distance, outward unit gradient and nearest face.

Built once per run around the part of the structure the ice can reach. For every component
mesh, each triangle updates the grid nodes within ``band`` of it with the exact point-triangle
distance (Ericson, Real-Time Collision Detection, 5.1.5); the sign comes from the
angle-weighted pseudo-normal of the closest feature (Baerentzen & Aanaes 2005), which is
exact for watertight meshes. Nodes beyond the band take the sign of the last band node along
their x row (rows start outside the structure). The union of components is the node-wise
minimum. Positive outside. Queries are trilinear (``sample``), inside Numba loops.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..errors import CaseError
from ..records import DistanceOut, Grid, Triangles
from ..system import available_memory

# distance, gradient, face and the per-component temporaries: bytes per grid node
GRID_BYTES_PER_NODE = 8 + 24 + 4 + 8 + 4

FACE, EDGE_AB, EDGE_BC, EDGE_CA, VERT_A, VERT_B, VERT_C = range(7)


@dataclass(frozen=True)
class SDFGrid:
    origin: np.ndarray       # (3,) m, node (0, 0, 0)
    spacing: float           # m
    distance: np.ndarray     # (nx, ny, nz) m, positive outside; +band/-band beyond the band
    gradient: np.ndarray     # (nx, ny, nz, 3) outward unit normal of the closest surface point
    face: np.ndarray         # (nx, ny, nz) int32, index into the merged face list
    band: float              # m
    # a face-only grid (face_only=True) has distance (0, 0, 0) and gradient (0, 0, 0, 3)

    @property
    def shape(self):
        return self.face.shape


def pseudo_normals(vertices: np.ndarray, faces: np.ndarray):
    """Face normals (T,3), edge pseudo-normals (T,3,3) for edges AB, BC, CA and angle-weighted
    vertex pseudo-normals (T,3,3) for corners A, B, C."""
    tri = vertices[faces]
    fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    fn /= np.linalg.norm(fn, axis=1, keepdims=True)
    # edges
    e = np.stack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]], axis=1)  # (T,3,2)
    key = np.sort(e, axis=2).reshape(-1, 2)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    acc = np.zeros((len(uniq), 3))
    np.add.at(acc, inv.ravel(), np.repeat(fn, 3, axis=0))
    en = acc[inv.ravel()].reshape(-1, 3, 3)
    en /= np.linalg.norm(en, axis=2, keepdims=True)
    # vertices, weighted by the corner angle
    vacc = np.zeros((len(vertices), 3))
    for k in range(3):
        a = tri[:, (k + 1) % 3] - tri[:, k]
        b = tri[:, (k + 2) % 3] - tri[:, k]
        cosang = (a * b).sum(1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
        ang = np.arccos(np.clip(cosang, -1.0, 1.0))
        np.add.at(vacc, faces[:, k], ang[:, None] * fn)
    vacc /= np.linalg.norm(vacc, axis=1, keepdims=True)
    vn = vacc[faces]
    return fn, en, vn


@njit(cache=True, inline="always")
def _dot(a0, a1, a2, b0, b1, b2):
    return a0 * b0 + a1 * b1 + a2 * b2


@njit(cache=True)
def closest_point_triangle(p0, p1, p2, tri):
    """Closest point (q0, q1, q2) of triangle tri (3x3, rows a, b, c) to p and the feature it
    lies on (FACE, EDGE_*, VERT_*), after Ericson (2005), 5.1.5."""
    a0, a1, a2 = tri[0, 0], tri[0, 1], tri[0, 2]
    ab0, ab1, ab2 = tri[1, 0] - a0, tri[1, 1] - a1, tri[1, 2] - a2
    ac0, ac1, ac2 = tri[2, 0] - a0, tri[2, 1] - a1, tri[2, 2] - a2
    d1 = _dot(ab0, ab1, ab2, p0 - a0, p1 - a1, p2 - a2)
    d2 = _dot(ac0, ac1, ac2, p0 - a0, p1 - a1, p2 - a2)
    if d1 <= 0.0 and d2 <= 0.0:
        return a0, a1, a2, VERT_A
    b0, b1, b2 = tri[1, 0], tri[1, 1], tri[1, 2]
    d3 = _dot(ab0, ab1, ab2, p0 - b0, p1 - b1, p2 - b2)
    d4 = _dot(ac0, ac1, ac2, p0 - b0, p1 - b1, p2 - b2)
    if d3 >= 0.0 and d4 <= d3:
        return b0, b1, b2, VERT_B
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return a0 + v * ab0, a1 + v * ab1, a2 + v * ab2, EDGE_AB
    c0, c1, c2 = tri[2, 0], tri[2, 1], tri[2, 2]
    d5 = _dot(ab0, ab1, ab2, p0 - c0, p1 - c1, p2 - c2)
    d6 = _dot(ac0, ac1, ac2, p0 - c0, p1 - c1, p2 - c2)
    if d6 >= 0.0 and d5 <= d6:
        return c0, c1, c2, VERT_C
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return a0 + w * ac0, a1 + w * ac1, a2 + w * ac2, EDGE_CA
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return b0 + w * (c0 - b0), b1 + w * (c1 - b1), b2 + w * (c2 - b2), EDGE_BC
    denom = 1.0 / (va + vb + vc)
    v = vb * denom
    w = vc * denom
    return (a0 + ab0 * v + ac0 * w, a1 + ab1 * v + ac1 * w, a2 + ab2 * v + ac2 * w, FACE)


@njit(cache=True)
def _feature_normal(t, feature, fn, en, vn):
    if feature == FACE:
        return fn[t]
    if feature == EDGE_AB:
        return en[t, 0]
    if feature == EDGE_BC:
        return en[t, 1]
    if feature == EDGE_CA:
        return en[t, 2]
    if feature == VERT_A:
        return vn[t, 0]
    if feature == VERT_B:
        return vn[t, 1]
    return vn[t, 2]


@njit(cache=True)
def _narrow_band(tris, grid, band, d2best, out, face0, with_distance):
    """Every node within ``band`` of a triangle: the closest one's index (face0 + t) into
    ``out.face``, and if ``with_distance`` its signed distance and unit gradient (records:
    tris Triangles, grid Grid, out DistanceOut; d2best the squared distance found so far)."""
    tri = tris.tri
    fn = tris.face_normal
    en = tris.edge_normal
    vn = tris.vertex_normal
    origin = grid.origin
    h = grid.spacing
    dims = grid.dims
    dist = out.distance
    grad = out.gradient
    face = out.face
    band2 = band * band
    for t in range(tri.shape[0]):
        T = tri[t]
        ilo = np.empty(3, dtype=np.int64)
        ihi = np.empty(3, dtype=np.int64)
        for a in range(3):
            mn = min(T[0, a], min(T[1, a], T[2, a])) - band
            mx = max(T[0, a], max(T[1, a], T[2, a])) + band
            ilo[a] = max(0, int(math.floor((mn - origin[a]) / h)))
            ihi[a] = min(dims[a] - 1, int(math.ceil((mx - origin[a]) / h)))
        for i in range(ilo[0], ihi[0] + 1):
            p0 = origin[0] + i * h
            for j in range(ilo[1], ihi[1] + 1):
                p1 = origin[1] + j * h
                for k in range(ilo[2], ihi[2] + 1):
                    p2 = origin[2] + k * h
                    q0, q1, q2, feat = closest_point_triangle(p0, p1, p2, T)
                    v0 = p0 - q0
                    v1 = p1 - q1
                    v2 = p2 - q2
                    dd = v0 * v0 + v1 * v1 + v2 * v2
                    if dd >= d2best[i, j, k] or dd > band2:
                        continue
                    d2best[i, j, k] = dd
                    face[i, j, k] = face0 + t
                    if not with_distance:
                        continue
                    n = _feature_normal(t, feat, fn, en, vn)
                    s = 1.0 if v0 * n[0] + v1 * n[1] + v2 * n[2] >= 0.0 else -1.0
                    r = math.sqrt(dd)
                    dist[i, j, k] = s * r
                    if r > 1e-12:
                        grad[i, j, k, 0] = s * v0 / r
                        grad[i, j, k, 1] = s * v1 / r
                        grad[i, j, k, 2] = s * v2 / r
                    else:
                        grad[i, j, k, 0] = n[0]
                        grad[i, j, k, 1] = n[1]
                        grad[i, j, k, 2] = n[2]


@njit(cache=True)
def _fill_far(d2best, dist, band):
    nx, ny, nz = dist.shape
    for j in range(ny):
        for k in range(nz):
            sign = 1.0
            for i in range(nx):
                if d2best[i, j, k] < np.inf:
                    sign = 1.0 if dist[i, j, k] >= 0.0 else -1.0
                else:
                    dist[i, j, k] = sign * band


@njit(cache=True)
def _union(dist, grad, face, d, g, f):
    nx, ny, nz = dist.shape
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                if d[i, j, k] < dist[i, j, k]:
                    dist[i, j, k] = d[i, j, k]
                    face[i, j, k] = f[i, j, k]
                    for a in range(3):
                        grad[i, j, k, a] = g[i, j, k, a]


def build_sdf(components, lo, hi, spacing, band, face_only=False) -> SDFGrid:
    """Grid over the box [lo, hi] (m) with node spacing ``spacing``; ``components`` are
    watertight trimesh meshes whose faces are numbered in order (as in their concatenation).
    ``face_only``: the face map alone (one component only: no union without distances)."""
    if face_only and len(components) != 1:
        raise ValueError("a face-only grid is built for one component")
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    dims = np.maximum(2, np.ceil((hi - lo) / spacing) + 1)
    nodes = float(np.prod(dims))
    total = available_memory()
    if total is not None and nodes * GRID_BYTES_PER_NODE > total:
        raise CaseError(f"contact.sdf_resolution: the structure's distance grid at "
                        f"{spacing:.3g} m would have {nodes:.3g} nodes "
                        f"({nodes * GRID_BYTES_PER_NODE / 1e9:.3g} GB), more than the "
                        f"{total / 1e9:.3g} GB this machine has available: use a coarser contact.sdf_resolution")
    shape = tuple(int(v) for v in dims)
    if face_only:
        dist = np.zeros((0, 0, 0))
        grad = np.zeros((0, 0, 0, 3))
    else:
        dist = np.full(shape, np.inf)
        grad = np.zeros(shape + (3,))
    face = np.full(shape, -1, dtype=np.int32)
    face0 = 0
    for m in components:
        v = np.asarray(m.vertices, dtype=np.float64)
        f = np.asarray(m.faces, dtype=np.int64)
        fn, en, vn = pseudo_normals(v, f)
        d2 = np.full(shape, np.inf)
        if len(components) == 1:      # one mesh: straight into the grid (no second copy)
            d, g, fi = dist, grad, face
        else:
            d = np.zeros(shape)
            g = np.zeros(shape + (3,))
            fi = np.full(shape, -1, dtype=np.int32)
        _narrow_band(Triangles(np.ascontiguousarray(v[f]), fn, en, vn),
                     Grid(lo, float(spacing), dims), band, d2, DistanceOut(d, g, fi), face0,
                     not face_only)
        if not face_only:
            _fill_far(d2, d, band)
        del d2
        if len(components) > 1:
            _union(dist, grad, face, d, g, fi)
        face0 += len(f)
    return SDFGrid(lo, float(spacing), dist, grad, face, float(band))


@njit(cache=True, inline="always")
def nearest_face(origin, h, face, x0, x1, x2):
    """The face index at the grid node nearest (x0, x1, x2); -1 outside the grid or the band.
    Picks the same node as ``sample``."""
    nx, ny, nz = face.shape
    fx = (x0 - origin[0]) / h
    fy = (x1 - origin[1]) / h
    fz = (x2 - origin[2]) / h
    if not (0.0 <= fx < nx - 1 and 0.0 <= fy < ny - 1 and 0.0 <= fz < nz - 1):
        return -1
    return face[int(fx + 0.5), int(fy + 0.5), int(fz + 0.5)]


@njit(cache=True, inline="always")
def sample(origin, h, dist, grad, face, x0, x1, x2):
    """Trilinear signed distance and normalised gradient at (x0, x1, x2), nearest node's face.
    Outside the grid (or at a NaN coordinate): (inf, 0, 0, 0, -1)."""
    nx, ny, nz = dist.shape
    fx = (x0 - origin[0]) / h
    fy = (x1 - origin[1]) / h
    fz = (x2 - origin[2]) / h
    # written so that a NaN coordinate (a blown-up particle) is outside too
    if not (0.0 <= fx < nx - 1 and 0.0 <= fy < ny - 1 and 0.0 <= fz < nz - 1):
        return np.inf, 0.0, 0.0, 0.0, -1
    i = int(fx)
    j = int(fy)
    k = int(fz)
    tx = fx - i
    ty = fy - j
    tz = fz - k
    d = 0.0
    g0 = 0.0
    g1 = 0.0
    g2 = 0.0
    for di in range(2):
        wx = tx if di else 1.0 - tx
        for dj in range(2):
            wy = ty if dj else 1.0 - ty
            for dk in range(2):
                w = wx * wy * (tz if dk else 1.0 - tz)
                d += w * dist[i + di, j + dj, k + dk]
                g0 += w * grad[i + di, j + dj, k + dk, 0]
                g1 += w * grad[i + di, j + dj, k + dk, 1]
                g2 += w * grad[i + di, j + dj, k + dk, 2]
    gn = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
    if gn > 0.0:
        g0 /= gn
        g1 /= gn
        g2 /= gn
    f = face[i + int(tx + 0.5), j + int(ty + 0.5), k + int(tz + 0.5)]
    return d, g0, g1, g2, f
