"""Quaternion conversions (Pinocchio's) and the hemisphere rule that keeps orientations continuous."""

import numpy as np
import pinocchio as pin

from mpl.core.geometry import hemisphere, matrix_from_quat, quat_from_matrix, slerp


def half_turn(axis):
    """The exact matrix of a half turn about ``axis``: symmetric, so its off-diagonal differences are 0."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return 2 * np.outer(a, a) - np.eye(3)


def test_half_turn_about_a_horizontal_axis_converts_back_to_itself():
    rot = half_turn([0.949, -0.316, 0.0])
    quat = quat_from_matrix(rot)
    assert np.allclose(np.abs(quat), np.abs(np.r_[0.0, [0.949, -0.316, 0.0] / np.linalg.norm([0.949, -0.316])]))
    assert np.abs(matrix_from_quat(quat) - rot).max() < 1e-9


def test_matrix_quaternion_round_trip_on_random_rotations_and_half_turns():
    rng = np.random.default_rng(0)
    rotations = [pin.exp3(rng.normal(size=3)) for _ in range(200)]
    rotations += [half_turn(rng.normal(size=3)) for _ in range(50)]
    for rot in rotations:
        quat = quat_from_matrix(rot)
        assert np.isclose(np.linalg.norm(quat), 1)
        assert np.abs(matrix_from_quat(quat) - rot).max() < 1e-9


def test_hemisphere_picks_the_sign_near_the_reference_and_keeps_the_rotation():
    reference = np.array([0.0, 0.9238795, 0.3826834, 0.0])
    rng = np.random.default_rng(1)
    quats = rng.normal(size=(100, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    picked = hemisphere(quats, reference)
    assert np.all(picked @ reference >= 0)
    assert np.allclose(np.abs(picked), np.abs(quats))
    for q, p in zip(quats, picked):
        assert np.allclose(matrix_from_quat(q), matrix_from_quat(p))


def test_a_hand_pointing_down_and_turning_has_continuous_quaternions():
    """Rz(psi) Rx(pi), psi from 0 to 97 degrees, each with a tilt of rounding size: the w >= 0 rule
    flipped x, y and z whenever w's sign came from the noise; the hemisphere rule never does."""
    reference = np.array([0.0, 0.9238795, 0.3826834, 0.0])
    rng = np.random.default_rng(2)
    quats = []
    for psi in np.radians(np.linspace(0, 97, 200)):
        rot = pin.exp3(np.array([0.0, 0.0, psi])) @ pin.exp3(np.array([np.pi, 0.0, 0.0])) @ pin.exp3(rng.normal(scale=1e-3, size=3))
        quats.append(hemisphere(quat_from_matrix(rot), reference))
    assert np.abs(np.diff(quats, axis=0)).max() < 0.02


def test_slerp_keeps_the_sign_of_its_start():
    q0 = np.array([0.0, 0.9238795, 0.3826834, 0.0])
    q1 = np.array([0.0, 0.70710678, 0.70710678, 0.0])
    for start in (q0, -q0):
        mid = slerp(start, q1, 0.5)
        assert mid @ start > 0.9
