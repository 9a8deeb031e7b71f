"""An articulated-object task in PyBullet (``simulator=pybullet``), DIRECT mode, behind the same
interface as SAPIEN and MuJoCo.

The task plugin describes itself; see :mod:`plugins.world_base` for the control period and
laws. A fresh simulation per episode (a Panda without visuals loads in milliseconds).
The same Panda, read from example-robot-data's URDF by PyBullet's importer (collision meshes as
convex hulls; no self-collision, PyBullet's default). Its drives, by control law:

- ``drive``: PyBullet's own position motors (``POSITION_CONTROL``), set once per timestep. They
  are a velocity-level constraint, not a spring: each physics step the solver makes the joint
  velocity ``v' = v + kp (target - q) / dt + kd (target_velocity - v)`` as far as the force cap
  allows. The target is the action, the target velocity the one that moves from the last action
  to it in a timestep (what ``substep``'s interpolated targets move at), ``kd = 1`` and
  ``kp = dt stiffness / damping``, so ``v' = target_velocity + (stiffness / damping) (target - q)``:
  the plan's velocity plus the other simulators' damping-dominated spring's. The constraint holds
  against gravity too, so the cap is the force limit plus the gravity torques at the timestep's
  start (one inverse-dynamics call a timestep): gravity compensation outside the force limit, as
  in the other simulators.
- ``substep``: the drives are computed here, in torque mode, every physics step: the
  joint-position drive of SAPIEN (PhysX), implicit in the next step's velocity,
  ``tau = clip(k (target - q - dt v') - c v', +-force_limit)`` with ``v'`` the velocity that the
  robot's mass matrix and that torque give (contacts aside), plus the gravity torques (ideal
  gravity compensation, outside the force limit as in the other simulators).

The articulated object is the environment's URDF (:mod:`plugins.articulated`), fixed at its pose;
PyBullet keeps its joint limits and damping, and each joint's URDF friction becomes a velocity
motor with target 0 whose force is capped at that friction (Coulomb friction, as MuJoCo's
friction loss); its links collide with each other but for a link and its parent and links joined rigidly, as in SAPIEN.
Links keep no velocity damping of PyBullet's own and touch with SAPIEN's contact friction
(:data:`CONTACT_FRICTION`).
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import itertools
import os
import sys
import weakref
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial import ConvexHull

from mpl.core.checks import integer
from mpl.core.geometry import quat_from_matrix
from mpl.method.interfaces import Observation, Shape, Simulator
from plugins import panda
from plugins.articulated import ArticulatedTask, ObjectEnvironment, moved_links, rigid_groups, rot_z, write_urdf
from plugins.held_joints import rest_positions
from plugins.sensors import DepthCamera
from plugins.shapes import tessellate
from plugins.world_base import TOUCH_DISTANCE, ArticulatedObjectWorld, Touch, panda_urdf_text

_LIBC = ctypes.CDLL(None)


@contextlib.contextmanager
def _quiet(*fds: int):
    """C-level output to the file descriptors ``fds`` goes to /dev/null meanwhile: PyBullet prints
    its build time to both streams on import, and its URDF importer a warning to standard output
    for each link without inertial data (a fixed root link needs none)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(fd) for fd in fds]
    with open(os.devnull, "w") as null:
        for fd in fds:
            os.dup2(null.fileno(), fd)
    try:
        yield
    finally:
        _LIBC.fflush(None)  # C's buffered output goes to /dev/null too
        for fd, copy in zip(fds, saved):
            os.dup2(copy, fd)
            os.close(copy)


with _quiet(1, 2):
    import pybullet as p


_MOVABLE = (p.JOINT_REVOLUTE, p.JOINT_PRISMATIC)
#: PyBullet's round shapes (along their z-axis), as :func:`plugins.shapes.tessellate` names them.
_ROUND = {p.GEOM_CYLINDER: "cylinder", p.GEOM_CAPSULE: "capsule", p.GEOM_SPHERE: "sphere"}
#: Contact friction of every link: SAPIEN's default material (static = dynamic = 0.3); PyBullet's own is 0.5.
CONTACT_FRICTION = 0.3


@functools.cache
def panda_urdf_file() -> str:
    """The published URDF without visuals, its meshes at absolute paths (see :func:`panda_urdf_text`)."""
    return str(write_urdf(panda_urdf_text()))


def _wxyz(quat_xyzw) -> np.ndarray:
    return np.array([quat_xyzw[3], quat_xyzw[0], quat_xyzw[1], quat_xyzw[2]])


def _pose(position, quat_xyzw) -> np.ndarray:
    return np.concatenate([np.asarray(position, dtype=float), _wxyz(quat_xyzw)])


class PybulletWorld(ArticulatedObjectWorld):
    """Simulator plugin ``simulator=pybullet``: see the module docstring."""

    renders = True  # TinyRenderer, on the CPU

    def __init__(self, task: ArticulatedTask, home: list[float], solver_iterations: int = 50,
                 camera: DepthCamera | None = None, **settings: Any) -> None:
        super().__init__(task, home, camera=camera, **settings)
        self.solver_iterations = integer("simulator.solver_iterations", solver_iterations, 1)
        # The camera is fixed: its view and projection matrices are made once, not per frame.
        self._camera_matrices = None if camera is None else (
            p.computeViewMatrix(list(camera.position), list(camera.look_at), list(camera.up)),
            p.computeProjectionMatrixFOV(camera.fov_y, camera.aspect, camera.near, camera.far))
        self._client = p.connect(p.DIRECT)
        # What the drive law (_substep) holds constant, made once: the implicit step's diagonal
        # dt (damping + dt stiffness) I, and the zero velocities and accelerations of the gravity torques.
        stiffness, damping, _ = self.drive
        drives = len(panda.ARM_JOINTS) + len(panda.FINGER_JOINTS)
        self._implicit_drive = self.timestep * (damping + self.timestep * stiffness) * np.eye(drives)
        self._no_motion = [0.0] * drives
        self._motor_gains = ([self.timestep * stiffness / damping] * drives, [1.0] * drives)  # law drive: kp, kd
        weakref.finalize(self, p.disconnect, self._client)  # one connection for all episodes (a new one costs ~15 ms)

    def _call(self, function, *args, **kwargs):
        return function(*args, **kwargs, physicsClientId=self._client)

    # -- building -----------------------------------------------------------------------
    def _build(self, env: ObjectEnvironment) -> None:
        """Into the simulation :meth:`close` has just emptied (``reset`` closes before it builds)."""
        self._call(p.setGravity, 0.0, 0.0, -9.81)
        self._call(p.setTimeStep, self.timestep)
        self._call(p.setPhysicsEngineParameter, numSolverIterations=self.solver_iterations)
        self._build_robot()
        self._build_object(env)

    def _load(self, path: str, flags: int = 0, **pose: list[float]) -> int:
        """A fixed-base URDF, its links with :data:`CONTACT_FRICTION` and without PyBullet's default
        velocity damping (the other simulators have none); its cylinders as cylinders (PyBullet's
        default is a tessellated hull); PyBullet's ``flags`` beside."""
        with _quiet(1):
            body = self._call(p.loadURDF, path, useFixedBase=True, flags=p.URDF_USE_IMPLICIT_CYLINDER | flags, **pose)
        for link in range(-1, self._call(p.getNumJoints, body)):
            self._call(p.changeDynamics, body, link, linearDamping=0.0, angularDamping=0.0)
            # A separate call: with the damping keys in the same call, pybullet 3.2.7 ignores the friction.
            self._call(p.changeDynamics, body, link, lateralFriction=CONTACT_FRICTION)
        return body

    def _movable(self, body: int) -> list[tuple]:
        infos = [self._call(p.getJointInfo, body, j) for j in range(self._call(p.getNumJoints, body))]
        return [info for info in infos if info[2] in _MOVABLE]

    def _build_robot(self) -> None:
        robot = self._load(panda_urdf_file())
        joints = {info[1].decode(): info[0] for info in self._movable(robot)}
        links = {self._call(p.getJointInfo, robot, j)[12].decode(): j for j in range(self._call(p.getNumJoints, robot))}
        names = (*panda.ARM_JOINTS, *panda.FINGER_JOINTS)
        self._drive_index = [joints[name] for name in names]
        self._fingers = [panda.FINGER_POSITION] * len(panda.FINGER_JOINTS)
        self._finger_links = [links[name] for name in panda.FINGER_LINKS]
        self._arm_links = {links.get(name, -1) for name in panda.ARM_LINKS}  # the base link (panda_link0) is -1: no joint's child
        self._caps = [self.drive[2]] * len(panda.ARM_JOINTS) + [self.gripper_force] * len(panda.FINGER_JOINTS)
        for index, value in zip(self._drive_index, [*self.home, *self._fingers]):
            self._call(p.resetJointState, robot, index, value)
        self._robot, self._tcp = robot, links[panda.EE_FRAME]
        if self.control == "drive":
            self._drive_motors([*self.home, *self._fingers], self._no_motion, self._caps)
        else:  # the velocity motors off: the drives are torques (see the module docstring)
            self._call(p.setJointMotorControlArray, robot, self._drive_index, p.VELOCITY_CONTROL,
                       forces=[0.0] * len(names))

    def _build_object(self, env: ObjectEnvironment) -> None:
        """The articulated object from its URDF, root fixed at the environment's pose, the acted
        joint at the task's initial position, every other (passive) joint at its rest value
        (:func:`plugins.held_joints.rest_positions`). Its links collide with each other but for a
        link and its parent (PyBullet's self-collision, parents excluded) and links joined
        rigidly (:meth:`_unpair_rigid`), as in SAPIEN."""
        pose = env.object_pose
        w, x, y, z = quat_from_matrix(rot_z(pose.yaw))
        body = self._load(str(env.object.urdf), p.URDF_USE_SELF_COLLISION, basePosition=list(pose.position),
                          baseOrientation=[x, y, z, w])
        rest = rest_positions(env.object.tree, env.object.joint)
        for info in self._movable(body):
            index, friction, name = info[0], info[7], info[1].decode()
            self._call(p.setJointMotorControl2, body, index, p.VELOCITY_CONTROL, targetVelocity=0.0, force=friction)
            if name == env.object.joint:
                self._call(p.resetJointState, body, index, self.initial_joint)
                self._acted = index
            else:
                self._call(p.resetJointState, body, index, rest[name])
        self._object, self._object_name = body, env.object.name
        self._unpair_rigid(body, rigid_groups(env.object))
        moved = moved_links(env.object)
        self._moved = {j for j in range(self._call(p.getNumJoints, body)) if self._call(p.getJointInfo, body, j)[12].decode() in moved}

    def _unpair_rigid(self, body: int, groups: list[frozenset[str]]) -> None:
        """No contacts between links of ``body`` that one of ``groups`` joins rigidly (:func:`rigid_groups`)."""
        index = {self._call(p.getBodyInfo, body)[0].decode(): -1}
        index |= {self._call(p.getJointInfo, body, j)[12].decode(): j for j in range(self._call(p.getNumJoints, body))}
        for group in groups:
            for a, b in itertools.combinations(sorted(index[link] for link in group if link in index), 2):
                self._call(p.setCollisionFilterPair, body, body, a, b, 0)

    def close(self) -> None:
        if p.isConnected(self._client):
            self._call(p.resetSimulation)

    # -- for recordings -----------------------------------------------------------------
    def _find_bodies(self) -> dict[str, tuple[int, int]]:
        out: dict[str, tuple[int, int]] = {}
        for body, prefix in ((self._robot, "robot"), (self._object, self._object_name)):
            links = [(-1, self._call(p.getBodyInfo, body)[0].decode())]
            links += [(j, self._call(p.getJointInfo, body, j)[12].decode()) for j in range(self._call(p.getNumJoints, body))]
            out |= {f"{prefix}/{name}": (body, link) for link, name in links if self._call(p.getCollisionShapeData, body, link)}
        return out

    def _inertial(self, body: int, link: int) -> tuple:
        """The link's inertial frame in its link frame (PyBullet places shapes and bases in it)."""
        info = self._call(p.getDynamicsInfo, body, link)
        return info[3], info[4]

    def shapes(self) -> list[Shape]:
        out = []
        for name, (body, link) in self._bodies().items():
            inertial = self._inertial(body, link)
            for index, data in enumerate(self._call(p.getCollisionShapeData, body, link)):
                position, quat = p.multiplyTransforms(*inertial, data[5], data[6])
                local = _pose(position, quat)
                if data[2] == p.GEOM_BOX:
                    out.append(Shape(name, local, half_size=np.asarray(data[3], dtype=float) / 2))
                elif data[2] == p.GEOM_MESH:  # its vertices come placed in the inertial frame already
                    vertices = np.array(self._call(p.getMeshData, body, link, collisionShapeIndex=index)[1], dtype=float)
                    out.append(Shape(name, _pose(*inertial), vertices=vertices, triangles=ConvexHull(vertices).simplices))
                elif data[2] in _ROUND:  # dimensions: (length, radius) or, a sphere's, (radius,) * 3
                    length, radius = (0.0, data[3][0]) if data[2] == p.GEOM_SPHERE else data[3][:2]
                    vertices, triangles = tessellate(_ROUND[data[2]], radius, length / 2)
                    out.append(Shape(name, local, vertices=vertices, triangles=triangles))
        return out

    def _link_pose(self, body: int, link: int) -> tuple:
        if link >= 0:
            state = self._call(p.getLinkState, body, link, computeForwardKinematics=True)
            return state[4], state[5]
        com = self._call(p.getBasePositionAndOrientation, body)
        return p.multiplyTransforms(*com, *p.invertTransform(*self._inertial(body, -1)))

    def body_poses(self) -> dict[str, np.ndarray]:
        return {name: _pose(*self._link_pose(*handle)) for name, handle in self._bodies().items()}

    # -- Algorithm 1's observe, and the physics of execute ---------------------------------
    def _observe(self) -> Observation:
        drives = np.array([s[0] for s in self._call(p.getJointStates, self._robot, self._drive_index)])
        position, quat = self._link_pose(self._robot, self._tcp)
        fingers = drives[len(self.home):]
        grasp, struck = self._contact(fingers)
        return Observation(
            ee_pose=self._ee_pose(position, _wxyz(quat)),
            joints=drives[: len(self.home)],
            object_joints=self._opening(np.array([self._call(p.getJointState, self._object, self._acted)[0]])),
            fingers=fingers,
            grasp=grasp,
            struck=struck,
        )

    def _touch(self, fingers: bool) -> Touch:
        touching = [(point[3], point[4]) for point in self._call(p.getContactPoints, bodyA=self._robot, bodyB=self._object)
                    if point[8] <= TOUCH_DISTANCE]
        held = {link for link, part in touching if link in self._finger_links and part in self._moved} if fingers else set()
        return Touch(len(held) == len(self._finger_links), any(link in self._arm_links for link, _ in touching))

    def _grip(self, finger: float) -> None:
        self._fingers = [finger] * len(panda.FINGER_JOINTS)

    def _render_depth(self) -> np.ndarray:
        """TinyRenderer's depth buffer (non-linear in [0, 1]) as metres along the optical axis."""
        c, matrices = self.camera, self._camera_matrices
        assert c is not None and matrices is not None, "only a world with a camera renders"
        _, _, _, buffer, _ = self._call(p.getCameraImage, c.width, c.height, *matrices, renderer=p.ER_TINY_RENDERER)
        return c.linearize(np.reshape(buffer, (c.height, c.width)))

    def _drive_motors(self, targets: list[float], velocities: list[float], forces: list[float]) -> None:
        """PyBullet's position motors towards ``targets`` at ``velocities`` (arm and fingers), capped at ``forces``."""
        self._call(p.setJointMotorControlArray, self._robot, self._drive_index, p.POSITION_CONTROL,
                   targetPositions=targets, targetVelocities=velocities, forces=forces,
                   positionGains=self._motor_gains[0], velocityGains=self._motor_gains[1])

    def _drive(self, targets: list[float], velocities: list[float]) -> None:
        q = [s[0] for s in self._call(p.getJointStates, self._robot, self._drive_index)]
        gravity = self._call(p.calculateInverseDynamics, self._robot, q, self._no_motion, self._no_motion)
        self._drive_motors([*targets, *self._fingers], velocities + self._no_motion[len(targets):],
                           [cap + abs(g) for cap, g in zip(self._caps, gravity)])
        for _ in range(self.substeps):
            self._call(p.stepSimulation)

    def _substep(self, targets: list[float]) -> None:
        states = self._call(p.getJointStates, self._robot, self._drive_index)
        q = [s[0] for s in states]
        v = np.array([s[1] for s in states])
        mass = np.array(self._call(p.calculateMassMatrix, self._robot, q))
        gravity = np.array(self._call(p.calculateInverseDynamics, self._robot, q, self._no_motion, self._no_motion))
        stiffness, damping, _ = self.drive
        force_limit = np.array(self._caps)
        error = np.array([*targets, *self._fingers]) - q
        dt = self.timestep
        v_next = panda.solve_damped(mass + self._implicit_drive, np.dot(mass, v) + dt * stiffness * error)
        torque = np.minimum(np.maximum(stiffness * (error - dt * v_next) - damping * v_next, -force_limit), force_limit) + gravity
        self._call(p.setJointMotorControlArray, self._robot, self._drive_index, p.TORQUE_CONTROL, forces=torque.tolist())
        self._call(p.stepSimulation)


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Simulator)
    _simulators: list[type[Simulator]] = [PybulletWorld]
