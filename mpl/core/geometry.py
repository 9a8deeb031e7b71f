"""Rotation and pose arithmetic on (position, quaternion w-x-y-z) poses.

Conversions between matrices and quaternions are Pinocchio's. A rotation has two quaternions,
q and -q; :func:`hemisphere` picks, for every rotation, the one within 90 degrees (in 4-D) of a
fixed reference, so that orientations which change smoothly have quaternions that change
smoothly. (Picking w >= 0 instead flips the sign of x, y and z by rounding noise whenever the
rotation is near a half turn, as a hand pointing down is.)
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def quat_from_matrix(rot: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Pinocchio's conversion)."""
    quat = pin.Quaternion(np.asarray(rot, dtype=float))
    quat.normalize()
    x, y, z, w = quat.coeffs()
    return np.array([w, x, y, z])


def matrix_from_quat(quat: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z), normalised first (Pinocchio's conversion)."""
    w, x, y, z = np.asarray(quat, dtype=float)
    return pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()


def hemisphere(quat: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``quat`` or ``-quat`` (the same rotation), whichever has a non-negative dot product with
    ``reference``. Works on single quaternions (4,) and on batches (..., 4)."""
    quat = np.asarray(quat, dtype=float)
    flip = quat @ np.asarray(reference, dtype=float) < 0  # a matmul: a third of np.sum's cost on one quaternion
    if quat.ndim == 1:  # one quaternion (each observation's): a third of np.where's cost
        return -quat if flip else quat.copy()
    return np.where(flip[..., None], -quat, quat)


def slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    """Spherical linear interpolation between unit quaternions along the shorter arc.

    Works on single quaternions (4,) and on batches (..., 4). The result is on the arc that
    starts at ``q0`` itself (``q1`` is negated if that is shorter), so it keeps ``q0``'s sign:
    quaternions in one hemisphere give results in the same one.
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
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def interpolate_pose(p0: np.ndarray, p1: np.ndarray, t: float) -> np.ndarray:
    """Pose(s) part way from ``p0`` to ``p1``: linear in position, slerp in orientation."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    return np.concatenate([(1 - t) * p0[..., :3] + t * p1[..., :3], slerp(p0[..., 3:], p1[..., 3:], t)], axis=-1)
