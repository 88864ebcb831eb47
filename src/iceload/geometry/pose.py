"""The structure as a body: its pose and velocity, the one description of where it is.

A pose is a float64 array of POSE_SIZE numbers: the translation t (3), the rotation R (3 x 3,
row-major) taking the structure's own frame to the world (a point q of the structure is at
x = t + R q), the velocity of the frame's origin v (3) and the angular velocity w (3, world
frame), so that the structure's surface point at x moves at v + w x (x - t). The structure's
own frame is the one its geometry was built in (the column's axis on z, the waterline at
z = 0). The contact pass reads nothing else of the structure's motion, so a rigid structure
pushed at a prescribed velocity, an elastic column bending under the ice and an oscillator on
its spring are one thing to the ice.

Pure functions; the structure models (structure/structure.py) own their pose arrays, the
contact pass (contact/loops.py) reads them.
"""
from __future__ import annotations

import math

import numpy as np

TRANSLATION = slice(0, 3)
ROTATION = slice(3, 12)
VELOCITY = slice(12, 15)
ANGULAR_VELOCITY = slice(15, 18)
POSE_SIZE = 18


def identity_pose() -> np.ndarray:
    """At rest in its own frame: no translation, no rotation, no velocity."""
    pose = np.zeros(POSE_SIZE)
    pose[ROTATION] = np.eye(3).ravel()
    return pose


def set_axis_pose(pose: np.ndarray, offset, twist: float, velocity, twist_rate: float) -> None:
    """A translation ``offset`` (3,) and a rotation ``twist`` (rad) about the vertical axis
    through it, with their rates (``velocity`` (3,), ``twist_rate`` rad/s): the waterline
    section of an elastic column or the whole of a translating structure."""
    c, s = math.cos(twist), math.sin(twist)
    pose[TRANSLATION] = offset
    pose[ROTATION] = (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    pose[VELOCITY] = velocity
    pose[ANGULAR_VELOCITY] = (0.0, 0.0, twist_rate)


def to_body(pose: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Points x (k, 3) of the world in the structure's own frame: R^T (x - t)."""
    r = pose[ROTATION].reshape(3, 3)
    return (np.asarray(x, dtype=float) - pose[TRANSLATION]) @ r


def to_world(pose: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Points q (k, 3) of the structure's own frame in the world: t + R q."""
    r = pose[ROTATION].reshape(3, 3)
    return pose[TRANSLATION] + np.asarray(q, dtype=float) @ r.T


def surface_velocity(pose: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Velocity (k, 3) of the structure's material at the world points x: v + w x (x - t)."""
    return pose[VELOCITY] + np.cross(pose[ANGULAR_VELOCITY],
                                     np.asarray(x, dtype=float) - pose[TRANSLATION])
