"""The Franka Panda from example-robot-data's published URDF, as a Pinocchio model.

Kinematics (forward, Jacobians, damped least-squares IK with joint limits) and collision
checking (coal, through Pinocchio's geometry model, on the convex hulls of the URDF's collision
meshes) for the 7 arm joints; the finger joints are locked closed, as the simulators hold them.
"""

from __future__ import annotations

import functools
import math
import sysconfig
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
EE_FRAME = "panda_hand_tcp"
HAND_FRAME = "panda_hand"
#: The finger links, whose contacts make a grasp (each finger joint moves its own).
FINGER_LINKS = ("panda_leftfinger", "panda_rightfinger")
#: The arm's links before the hand: no plan puts them on the object (a touch is a collision).
ARM_LINKS = tuple(f"panda_link{i}" for i in range(8))
#: Closed fingers: where they start, and where the planner's model holds them.
FINGER_POSITION = 0.0
#: How far each finger travels from closed (the URDF's finger joint limit): the hand opens 0.08 m.
FINGER_TRAVEL = 0.04
#: The fingers' opening (m, both together) at or under which they have met: closed on nothing.
FINGERS_SHUT = 1e-3


@functools.cache
def description_dir() -> Path:
    """Folder of the Panda description installed by the ``example-robot-data`` wheel."""
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    path = share / "example-robot-data" / "robots" / "panda_description"
    if not (path / "urdf" / "panda.urdf").is_file():
        raise FileNotFoundError(
            f"Panda URDF not found under {path}: install example-robot-data==6.0.0 (see README)"
        )
    return path


def urdf_path() -> Path:
    return description_dir() / "urdf" / "panda.urdf"


def srdf_path() -> Path:
    return description_dir() / "srdf" / "panda.srdf"


def package_dir() -> Path:
    """Directory that ``package://example-robot-data/...`` mesh URIs resolve against."""
    return description_dir().parents[2]


def use_convex_hulls(geom: pin.GeometryModel) -> None:
    """Replace each collision mesh by its convex hull: the shape SAPIEN's physics collides with,
    so the planner's model is never more permissive than the simulated robot."""
    for obj in geom.geometryObjects:
        mesh = obj.geometry
        if hasattr(mesh, "buildConvexHull") and mesh.buildConvexHull(True, "Qt"):
            obj.geometry = mesh.convex


def solve_damped(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for one damped, so never singular, system (the IK's, PyBullet's
    drive law's): the same LAPACK kernel (gesv) that it calls, called directly, without its
    per-call checks, which cost four times a 6 x 6 solve."""
    return _GESV(a, b, signature="dd->d")


#: The gufunc behind ``np.linalg.solve`` for a vector right-hand side.
_GESV = np.linalg._umath_linalg.solve1


@dataclass(frozen=True)
class IKResult:
    q: np.ndarray
    success: bool
    error: float
    iterations: int


class PandaModel:
    """7-DOF Panda kinematics and collision geometry (Pinocchio + coal)."""

    def __init__(self, collision: bool = True) -> None:
        full = pin.buildModelFromUrdf(str(urdf_path()))
        q_lock = pin.neutral(full)
        locked = []
        for name in FINGER_JOINTS:
            jid = full.getJointId(name)
            q_lock[full.joints[jid].idx_q] = FINGER_POSITION
            locked.append(jid)
        if collision:
            geom = pin.buildGeomFromUrdf(
                full, str(urdf_path()), pin.GeometryType.COLLISION, package_dirs=[str(package_dir())]
            )
            self.model, self.geom = pin.buildReducedModel(full, geom, locked, q_lock)
            use_convex_hulls(self.geom)
            self.geom.addAllCollisionPairs()
            pin.removeCollisionPairs(self.model, self.geom, str(srdf_path()))
        else:
            self.model = pin.buildReducedModel(full, locked, q_lock)
            self.geom = None
        self.data = self.model.createData()
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        # What ik() holds constant: where a joint counts as on its limit, and the 6 x 6 identity.
        self._at_lower, self._at_upper = self.lower + 1e-9, self.upper - 1e-9
        self._identity6 = np.eye(6)
        self.velocity_limit = self.model.velocityLimit.copy()
        self.ee_frame = self.model.getFrameId(EE_FRAME)
        self.hand_frame = self.model.getFrameId(HAND_FRAME)
        if any(joint.shortname() != "JointModelRZ" for joint in self.model.joints[1:]):
            raise ValueError("PandaModel.joint_placements expects joints that all turn about their own z")
        # joint_placements' chain: per joint, its parent, its origin in the parent's frame, its coordinate.
        self._chain = [(parent, placement.homogeneous, joint.idx_q) for parent, placement, joint
                       in zip(self.model.parents, self.model.jointPlacements, self.model.joints)][1:]

    @property
    def nq(self) -> int:
        return self.model.nq

    def joint_placements(self, qs: np.ndarray) -> np.ndarray:
        """Every joint's placement in the world (homogeneous, the universe's first), (n, joints,
        4, 4), for each row of ``qs`` (n, 7): Pinocchio's forward kinematics (``oMi``) for many
        configurations in a few array operations, where a call per configuration would cost
        more in reading its results than in computing them. Each joint turns about its z."""
        qs = np.atleast_2d(qs)
        n = len(qs)
        cos, sin = np.cos(qs), np.sin(qs)
        out = np.empty((len(self._chain) + 1, n, 4, 4))  # joint-major: each joint's rows are one block
        out[0] = np.eye(4)
        for i, (parent, origin, k) in enumerate(self._chain, 1):
            # The parent's placement, then the joint's origin: one (n x 4, 4) @ (4, 4) product.
            fixed = np.dot(out[parent].reshape(4 * n, 4), origin).reshape(n, 4, 4)
            c, s = cos[:, k, None], sin[:, k, None]
            placed = out[i]
            placed[:, :, 2:] = fixed[:, :, 2:]
            placed[:, :, 0] = fixed[:, :, 0] * c + fixed[:, :, 1] * s  # then the turn about z
            placed[:, :, 1] = fixed[:, :, 1] * c - fixed[:, :, 0] * s
        return out.transpose(1, 0, 2, 3)

    def frame_pose(self, q: np.ndarray, frame: int | None = None) -> pin.SE3:
        frame = self.ee_frame if frame is None else frame
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[frame].copy()

    def ik(
        self,
        target: pin.SE3,
        q0: np.ndarray,
        frame: int | None = None,
        tol: float = 1e-4,
        max_iters: int = 100,
        damping: float = 1e-4,
        step: float = 1.0,
    ) -> IKResult:
        """Damped least squares on the frame error (``log6``), within joint limits.

        Joints that sit on a limit and whose step would push further out are frozen for
        that iteration (a small active set): plain clipping stalls there.
        """
        frame = self.ee_frame if frame is None else frame
        lower, upper = self.lower, self.upper
        q = np.clip(np.asarray(q0, dtype=float), lower, upper)
        model, data = self.model, self.data
        frames = data.oMf  # the frames' placements, which each iteration's kinematics updates in place
        regulariser = damping * self._identity6
        err_norm = np.inf
        # np.dot and ndarray.dot where @ would give the same values: on these small arrays @ costs
        # 30-50% more, and an ensemble's plans run about 1200 iterations.
        for it in range(1, max_iters + 1):
            pin.framesForwardKinematics(model, data, q)
            i_m_d = frames[frame].actInv(target)
            err = pin.log6(i_m_d).vector
            err_norm = math.sqrt(err.dot(err))
            if err_norm < tol:
                return IKResult(q, True, err_norm, it)
            jac = np.dot(pin.Jlog6(i_m_d.inverse()), pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL))
            dq = np.dot(jac.T, solve_damped(np.dot(jac, jac.T) + regulariser, err))
            at_lower, at_upper = q <= self._at_lower, q >= self._at_upper
            if (at_lower | at_upper).any():  # only a joint on a limit can be blocked: most iterations have none
                blocked = (at_lower & (dq < 0)) | (at_upper & (dq > 0))
                if blocked.any():
                    free = ~blocked
                    jf = jac[:, free]
                    dq = np.zeros(self.nq)
                    dq[free] = jf.T @ np.linalg.solve(jf @ jf.T + regulariser, err)
            q = np.minimum(np.maximum(q + step * dq, lower), upper)  # np.clip's values, at a third of its cost
        return IKResult(q, False, err_norm, max_iters)
