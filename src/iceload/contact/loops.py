"""Contact loop driver: every particle against the structure's signed-distance function.

The structure is either the exact smooth column (ANALYTIC) or a signed-distance grid (GRID).
Where it is and how it moves is its pose (geometry/pose.py: translation t, rotation R,
velocity v, angular velocity w): the query point is mapped into the structure's own frame
(R^T (x - t)), the normal back to the world frame (R n), and friction and damping act on the
velocity relative to the surface (v + w x (x - t)). A prescribed translation, the bending of
an elastic column and an oscillator's swing are all a pose.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..geometry.cylinder import cylinder_sdf
from ..geometry.sdf import nearest_face, sample
from ..records import Surface
from .penalty import penalty_force

ANALYTIC = 0
GRID = 1


@njit(cache=True, parallel=True)
def contact_pass(x, v, mass, ignore, surface, law, dt, out):
    """out.force[i] = contact force on particle i (N); out.point[i] = its surface point (m);
    out.face[i] = index of the structure face it touches (-1 if none).

    Records (records.py): surface Surface (its pose: geometry/pose.py, t = pose[0:3],
    R = pose[3:12] row-major, v = pose[12:15], w = pose[15:18]), law Penalty, out ContactOut.
    ``ignore[i]`` excludes a particle (failed particles when failed_contact is off).
    """
    kind = surface.kind
    radius = surface.radius
    dim = surface.dim
    pose = surface.pose
    origin = surface.origin
    h = surface.spacing
    dist = surface.distance
    grad = surface.gradient
    face = surface.face
    force = out.force
    point = out.point
    face_out = out.face
    n = x.shape[0]
    t0, t1, t2 = pose[0], pose[1], pose[2]
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = (pose[3], pose[4], pose[5], pose[6], pose[7],
                                                   pose[8], pose[9], pose[10], pose[11])
    sv0, sv1, sv2 = pose[12], pose[13], pose[14]
    om0, om1, om2 = pose[15], pose[16], pose[17]
    for i in prange(n):
        force[i, 0] = 0.0
        force[i, 1] = 0.0
        force[i, 2] = 0.0
        face_out[i] = -1
        if ignore[i]:
            continue
        # into the structure's frame: q = R^T (x - t)
        y0 = x[i, 0] - t0
        y1 = x[i, 1] - t1
        y2 = x[i, 2] - t2
        q0 = r00 * y0 + r10 * y1 + r20 * y2
        q1 = r01 * y0 + r11 * y1 + r21 * y2
        q2 = r02 * y0 + r12 * y1 + r22 * y2
        f = -1
        if kind == ANALYTIC:
            d, m0, m1, m2 = cylinder_sdf(q0, q1, q2, radius, dim)
        else:
            d, m0, m1, m2, f = sample(origin, h, dist, grad, face, q0, q1, q2)
        if d >= law.distance:
            continue
        if kind == ANALYTIC and face.size > 0:
            f = nearest_face(origin, h, face, q0, q1, q2)
        # the normal back into the world: R m
        n0 = r00 * m0 + r01 * m1 + r02 * m2
        n1 = r10 * m0 + r11 * m1 + r12 * m2
        n2 = r20 * m0 + r21 * m1 + r22 * m2
        # velocity relative to the surface there: v_i - (v + w x (x - t))
        w0 = v[i, 0] - (sv0 + om1 * y2 - om2 * y1)
        w1 = v[i, 1] - (sv1 + om2 * y0 - om0 * y2)
        w2 = v[i, 2] - (sv2 + om0 * y1 - om1 * y0)
        f0, f1, f2 = penalty_force(d, n0, n1, n2, w0, w1, w2, mass[i], law, dt)
        force[i, 0] = f0
        force[i, 1] = f1
        force[i, 2] = f2
        point[i, 0] = x[i, 0] - d * n0
        point[i, 1] = x[i, 1] - d * n1
        point[i, 2] = x[i, 2] - d * n2
        face_out[i] = f


@njit(cache=True)
def support_reaction(force, point, base):
    """Total reaction on the structure (Fx, Fy, Fz, Mx, My, Mz): minus the sum of the contact
    forces on the ice, moments about ``base`` of the forces applied at the surface points."""
    out = np.zeros(6)
    for i in range(force.shape[0]):
        f0 = -force[i, 0]
        f1 = -force[i, 1]
        f2 = -force[i, 2]
        if f0 == 0.0 and f1 == 0.0 and f2 == 0.0:
            continue
        r0 = point[i, 0] - base[0]
        r1 = point[i, 1] - base[1]
        r2 = point[i, 2] - base[2]
        out[0] += f0
        out[1] += f1
        out[2] += f2
        out[3] += r1 * f2 - r2 * f1
        out[4] += r2 * f0 - r0 * f2
        out[5] += r0 * f1 - r1 * f0
    return out


@njit(cache=True)
def accumulate_faces(force, face_of, dt, face_impulse):
    """face_impulse[f] += -force_i dt for every particle touching face f (N s, on the structure)."""
    for i in range(force.shape[0]):
        f = face_of[i]
        if f >= 0:
            face_impulse[f, 0] -= force[i, 0] * dt
            face_impulse[f, 1] -= force[i, 1] * dt
            face_impulse[f, 2] -= force[i, 2] * dt


@njit(cache=True)
def accumulate_panels(force, point, face_of, origin, size, dt, panel_impulse):
    """Bin the contact forces (on the structure) into cubes of side ``size`` (m) from ``origin``."""
    nx, ny, nz = panel_impulse.shape[:3]
    for i in range(force.shape[0]):
        if face_of[i] < 0 and force[i, 0] == 0.0 and force[i, 1] == 0.0 and force[i, 2] == 0.0:
            continue
        a = int(math.floor((point[i, 0] - origin[0]) / size))
        b = int(math.floor((point[i, 1] - origin[1]) / size))
        c = int(math.floor((point[i, 2] - origin[2]) / size))
        if 0 <= a < nx and 0 <= b < ny and 0 <= c < nz:
            for q in range(3):
                panel_impulse[a, b, c, q] -= force[i, q] * dt


def signed_distances(structure, position):
    """Signed distance of each point to the structure's surface (m), in its undeformed pose."""
    d = np.empty(position.shape[0])
    _distances(np.ascontiguousarray(position), surface_record(structure, sdf_arrays(structure)),
               d)
    return d


def sdf_arrays(structure):
    """(origin, spacing, distance, gradient, face) of the structure's grid (empty in 2D)."""
    sdf = structure.sdf
    if sdf is None:
        return (np.zeros(3), 1.0, np.zeros((0, 0, 0)), np.zeros((0, 0, 0, 3)),
                np.zeros((0, 0, 0), dtype=np.int32))
    return sdf.origin, sdf.spacing, sdf.distance, sdf.gradient, sdf.face


def surface_record(structure, grid) -> Surface:
    """The structure's records.Surface for the contact pass: its kind, radius, dimension, the
    grid ``grid`` (sdf_arrays, kept by the solver) and its current pose."""
    return Surface(structure.kind, structure.radius, structure.dim, *grid, structure.pose)


@njit(cache=True, parallel=True)
def _distances(x, surface, out):
    kind = surface.kind
    radius = surface.radius
    dim = surface.dim
    origin = surface.origin
    h = surface.spacing
    dist = surface.distance
    grad = surface.gradient
    face = surface.face
    for i in prange(x.shape[0]):
        if kind == ANALYTIC:
            out[i] = cylinder_sdf(x[i, 0], x[i, 1], x[i, 2], radius, dim)[0]
        else:
            out[i] = sample(origin, h, dist, grad, face, x[i, 0], x[i, 1], x[i, 2])[0]
