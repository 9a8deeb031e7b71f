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
    """Spherical linear interpolation between unit quaternions along the shorter arc.

    Works on single quaternions (4,) and on batches (..., 4); the result has w >= 0.
    """
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0, -q1, q1)
    dot = np.clip(np.abs(dot), 0.0, 1.0)
    theta = np.arccos(dot)
    sin = np.sin(theta)
    small = sin < 1e-6
    safe = np.where(small, 1.0, sin)
    w0 = np.where(small, 1 - t, np.sin((1 - t) * theta) / safe)
    w1 = np.where(small, t, np.sin(t * theta) / safe)
    out = w0 * q0 + w1 * q1
    out = out / np.linalg.norm(out, axis=-1, keepdims=True)
    return np.where(out[..., :1] < 0, -out, out)


def interpolate_pose(p0: np.ndarray, p1: np.ndarray, t: float) -> np.ndarray:
    """Pose(s) part way from ``p0`` to ``p1``: linear in position, slerp in orientation."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    return np.concatenate([(1 - t) * p0[..., :3] + t * p1[..., :3], slerp(p0[..., 3:], p1[..., 3:], t)], axis=-1)
