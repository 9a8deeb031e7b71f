"""Rotation and pose arithmetic on (position, quaternion w-x-y-z) poses, with numpy only."""

from __future__ import annotations

import numpy as np


def canonical(quat: np.ndarray) -> np.ndarray:
    """The same rotation with w >= 0, so equal rotations have equal quaternions."""
    quat = np.asarray(quat, dtype=float)
    return -quat if quat[0] < 0 else quat


def quat_from_matrix(rot: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix."""
    m = np.asarray(rot, dtype=float)
    w = np.sqrt(max(0.0, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1 + m[0, 0] - m[1, 1] - m[2, 2])) / 2, m[2, 1] - m[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1 - m[0, 0] + m[1, 1] - m[2, 2])) / 2, m[0, 2] - m[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1 - m[0, 0] - m[1, 1] + m[2, 2])) / 2, m[1, 0] - m[0, 1])
    quat = np.array([w, x, y, z])
    return canonical(quat / np.linalg.norm(quat))


def slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    """Spherical linear interpolation between unit quaternions, along the shorter arc."""
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    dot = float(np.dot(q0, q1))
    if dot < 0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        out = q0 + t * (q1 - q0)
    else:
        theta = np.arccos(dot)
        out = (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)
    return canonical(out / np.linalg.norm(out))


def interpolate_pose(p0: np.ndarray, p1: np.ndarray, t: float) -> np.ndarray:
    """Pose part way from ``p0`` to ``p1``: linear in position, slerp in orientation."""
    return np.concatenate([(1 - t) * p0[:3] + t * p1[:3], slerp(p0[3:], p1[3:], t)])
