"""An articulated-object task in MuJoCo (``simulator=mujoco``), behind the same interface as SAPIEN.

The task plugin describes itself; see :mod:`plugins.world_base` for the control period and
laws (under ``drive`` the arm's targets are set once a timestep, as a velocity that MuJoCo's
integrated-velocity actuators follow from the last action to the new one, and ``mj_step`` steps
the whole timestep in one call). The same Panda, read from example-robot-data's URDF by MuJoCo's own URDF
importer (collision meshes, which MuJoCo collides as convex hulls, as SAPIEN does);
joint-position actuators with the same stiffness, damping and force limit; gravity compensated
on the robot's bodies (``gravcomp``); the robot's links collide with the object but not with
each other, as in SAPIEN; the object's links collide with each other but for a link and its
parent (SAPIEN's and PyBullet's rule) and bodies welded together (MuJoCo's own rule, which
SAPIEN and PyBullet are given). The articulated object is the environment's URDF
(:mod:`plugins.articulated`) read by the same importer and attached at its pose; its joints
keep the URDF's damping and friction (as friction loss), and its passive joints start at their
rest values (:mod:`plugins.held_joints`; held joints are fixed in it). An object given as an MJCF file is
that file, read by MuJoCo itself (:class:`plugins.mjcf.MjcfFile`), its acted joint with the
environment's damping and friction loss, its held joints deleted and their bodies posed at
their values (:meth:`plugins.mjcf.MjcfFile.spec`).

With a ``camera`` (``sensors=depth``) the model holds it as a fixed MJCF camera, and
``mujoco.Renderer`` renders its depth offscreen through EGL (``MUJOCO_GL=egl``, set by this
package before MuJoCo is imported unless already set; Mesa's llvmpipe renders on the CPU).
The renderer's near and far planes are the camera's, so its depth (already linear metres
along the optical axis) is exact within them. Where no EGL device is found, a camera is refused
with one error that says so (:func:`rendering_error`).
"""

from __future__ import annotations

import copy
import functools
import os
import re
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from mpl.core.checks import ConfigError, choice, integer
from mpl.core.geometry import quat_from_matrix
from mpl.method.interfaces import Observation, Shape, Simulator
from plugins import panda
from plugins.articulated import ArticulatedTask, ObjectEnvironment, acted_dynamics, moved_links, rot_z
from plugins.held_joints import rest_positions
from plugins.mjcf import MjcfFile
from plugins.sensors import DepthCamera
from plugins.shapes import tessellate
from plugins.world_base import TOUCH_DISTANCE, ArticulatedObjectWorld, Touch, panda_urdf_text, without_visuals

#: contype/conaffinity bits: robot geoms touch the object's geoms, and the object's touch each
#: other (a link and its parent excluded: :meth:`MujocoWorld._exclude_parents`); robot geoms do not.
_ROBOT_BITS, _OBJECT_BITS = (2, 1), (5, 6)
#: MuJoCo's round geoms (along their z-axis; size: radius, half-length), as :func:`plugins.shapes.tessellate` names them.
_ROUND = {int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder", int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
          int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere"}
#: The name of the sensor's camera in the model.
_CAMERA = "sensor_camera"


def mujoco_urdf(text: str) -> str:
    """A URDF as MuJoCo should read it: no visuals, no fused links (every link stays a body)."""
    compiler = '<mujoco><compiler fusestatic="false" discardvisual="true" strippath="false"/></mujoco>'
    return re.sub(r"(<robot\b[^>]*>)", r"\1" + compiler, without_visuals(text), count=1)


@functools.cache
def rendering_error() -> str | None:
    """Why MuJoCo cannot render in this process (None: it can), found once by making and freeing
    a 1 x 1 offscreen context of its configured backend."""
    try:
        context = mujoco.GLContext(1, 1)
        context.make_current()
        context.free()
    except Exception as err:  # noqa: BLE001 - any backend failure (missing libEGL, no device) means no rendering
        backend = os.environ.get("MUJOCO_GL", "")
        return (f"no {backend.upper() or 'OpenGL'} device: MuJoCo (MUJOCO_GL={backend!r}) could not make an offscreen "
                f"context ({type(err).__name__}: {str(err).strip()}); install the system's EGL (Mesa's libEGL, e.g. "
                f"apt-get install libegl1 libgl1-mesa-dri) or run without sensors")
    return None


@functools.cache
def mujoco_panda_urdf() -> str:
    """The published URDF, readable by MuJoCo (see :func:`mujoco_urdf`)."""
    return mujoco_urdf(panda_urdf_text())


class MujocoWorld(ArticulatedObjectWorld):
    """Simulator plugin ``simulator=mujoco``: see the module docstring."""

    renders = True

    def __init__(self, task: ArticulatedTask, home: list[float], integrator: str = "implicitfast",
                 cone: str = "pyramidal", noslip_iterations: int = 0, camera: DepthCamera | None = None,
                 **settings: Any) -> None:
        if camera is not None and (error := rendering_error()):
            raise ConfigError(f"sensors: simulator=mujoco cannot render here: {error}")
        super().__init__(task, home, camera=camera, **settings)
        # The built world's model, data and renderer: None until reset (mujoco's types are Any to the type checker)
        self._renderer: mujoco.Renderer = None
        integrators = {"euler": mujoco.mjtIntegrator.mjINT_EULER, "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
                       "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}
        self.integrator = choice("simulator.integrator", integrator, integrators)
        cones = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
        self.cone = choice("simulator.cone", cone, cones)
        self.noslip_iterations = integer("simulator.noslip_iterations", noslip_iterations, 0)
        self.model: mujoco.MjModel = None
        self.data: mujoco.MjData = None
        self._panda: mujoco.MjSpec | None = None

    def _robot_spec(self) -> mujoco.MjSpec:
        """A copy of the Panda's spec with this world's options and drives, prepared once: parsing
        and preparing it for every episode took a third of a reset, and a copy of a parsed spec,
        its meshes read already, also compiles faster."""
        if self._panda is None:
            spec = mujoco.MjSpec.from_string(mujoco_panda_urdf())
            spec.option.timestep = self.timestep
            spec.option.integrator = self.integrator
            spec.option.cone, spec.option.noslip_iterations = self.cone, self.noslip_iterations
            for body in spec.bodies[1:]:
                body.gravcomp = 1.0
            for geom in spec.geoms:
                geom.contype, geom.conaffinity = _ROBOT_BITS
            for name in panda.FINGER_JOINTS:  # closed at the gripper's force, MuJoCo's default limits let the light fingers through
                self._hard_limit(spec.joint(name))
            self._add_actuators(spec)
            self._panda = spec
        return self._panda.copy()

    # -- building -----------------------------------------------------------------------
    def _build(self, env: ObjectEnvironment) -> None:
        spec = self._robot_spec()
        self._robot_bodies = len(spec.bodies)
        prefix = self._add_object(spec, env)
        if self.camera is not None:
            self._add_camera(spec, self.camera)
        model = spec.compile()
        data = mujoco.MjData(model)
        self._arm_q = np.array([model.jnt_qposadr[model.joint(name).id] for name in panda.ARM_JOINTS])
        self._finger_q = np.array([model.jnt_qposadr[model.joint(name).id] for name in panda.FINGER_JOINTS])
        self._finger_bodies = [model.body(name).id for name in panda.FINGER_LINKS]
        # Per body of the model: 1 for an arm link, 2 for a part of the object (their bodies follow the robot's), else 0.
        self._body_kind = np.zeros(model.nbody, dtype=np.int8)
        self._body_kind[[model.body(name).id for name in panda.ARM_LINKS]] = 1
        self._body_kind[self._robot_bodies:] = 2
        named = (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, prefix + link) for link in moved_links(env.object))
        self._moved = {body for body in named if body >= 0}
        self._acted_q = model.jnt_qposadr[model.joint(prefix + env.object.joint).id]
        for name, value in rest_positions(env.object.tree, env.object.joint).items():  # not an MJCF joint's ref
            data.qpos[model.jnt_qposadr[model.joint(prefix + name).id]] = value
        data.qpos[self._arm_q] = self.home
        data.qpos[self._acted_q] = self.initial_joint
        arm = len(panda.ARM_JOINTS)
        if self.control == "drive":
            data.act[:arm] = self.home  # the arm's targets (see _add_actuators); their control, 0, holds them
        else:
            data.ctrl[:arm] = self.home
        mujoco.mj_forward(model, data)
        self.model, self.data = model, data
        self._tcp = model.body(panda.EE_FRAME).id
        if self.camera is not None:
            self._renderer = self._depth_renderer(model, self.camera)

    def _hard_limit(self, joint: mujoco.MjsJoint) -> None:
        """A URDF's limits are hard: MuJoCo's stiffest stable ones (2 timesteps, impedance 0.99+)."""
        joint.solref_limit, joint.solimp_limit = [2 * self.timestep, 1.0], [0.99, 0.999, 0.001, 0.5, 2.0]

    @staticmethod
    def _exclude_parents(spec: mujoco.MjSpec, prefix: str) -> None:
        """No contact between an object body and its parent body (SAPIEN's and PyBullet's rule;
        MuJoCo's own parent filter spares bodies welded to the world). The world body is the
        parent of the object's top bodies: it holds the geoms of an MJCF file's own world body
        (the converted URDF's root link)."""
        for body in spec.bodies[1:]:
            if body.name.startswith(prefix) and (body.parent.name.startswith(prefix) or body.parent == spec.worldbody):
                spec.add_exclude(bodyname1=body.parent.name, bodyname2=body.name)

    def _add_actuators(self, spec: mujoco.MjSpec) -> None:
        """Joint-position actuators of the drives' stiffness, damping and force limit. Under
        ``control=drive`` each arm joint's drive is two actuators whose forces its joint caps at
        the force limit together: a spring of the stiffness towards a target held in an activation
        that integrates the control (MuJoCo's integrated-velocity actuator, the force from the
        activation after its step), and a damper of the damping towards the same control as a
        velocity. The control is the velocity that moves the target from the last action to the
        new one over the timestep: the targets move as ``substep``'s do, inside one call, and the
        damper pulls towards the plan's velocity rather than towards rest (PhysX's drive with a
        velocity target)."""
        stiffness, damping, force_limit = self.drive
        drive = self.control == "drive"
        for name in (*panda.ARM_JOINTS, *panda.FINGER_JOINTS):
            actuator = spec.add_actuator(name=f"drive_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            arm = drive and name in panda.ARM_JOINTS
            actuator.set_to_position(kp=stiffness, kv=0.0 if arm else damping)
            if arm:
                actuator.dyntype, actuator.actearly = mujoco.mjtDyn.mjDYN_INTEGRATOR, True
                joint = spec.joint(name)
                joint.actfrclimited, joint.actfrcrange = True, [-force_limit, force_limit]
            else:
                cap = self.gripper_force if name in panda.FINGER_JOINTS else force_limit
                actuator.forcelimited, actuator.forcerange = True, [-cap, cap]
        if drive:  # after the others: controls [0, arm) and [arm + fingers, ...) both take the velocity
            for name in panda.ARM_JOINTS:
                spec.add_actuator(name=f"damp_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT).set_to_velocity(kv=damping)

    def _add_object(self, spec: mujoco.MjSpec, env: ObjectEnvironment) -> str:
        """Attach the articulated object at the environment's pose (its MJCF file where it came
        from one, else its URDF); returns its name prefix."""
        pose = env.object_pose
        frame = spec.worldbody.add_frame(pos=pose.position, quat=quat_from_matrix(rot_z(pose.yaw)))
        prefix = f"{env.object.name}/"
        if isinstance(env.object.native, MjcfFile):
            child = env.object.native.spec(env.object.joint, *acted_dynamics(env.object))
            # The world's sizes win: an attach keeps the parent's anyway, but warns at every build of a file that sets its own.
            child.njmax, child.nconmax = spec.njmax, spec.nconmax
            for geom in child.geoms:  # visual-only geoms (both 0) stay out of contact
                if geom.contype or geom.conaffinity:
                    geom.contype, geom.conaffinity = _OBJECT_BITS
            spec.attach(child, prefix=prefix, frame=frame)
        else:
            child = mujoco.MjSpec.from_string(mujoco_urdf(env.object.text()))
            for geom in child.geoms:
                geom.contype, geom.conaffinity = _OBJECT_BITS
            for joint in child.joints:
                self._hard_limit(joint)
            frame.attach_body(child.worldbody.first_body(), prefix, "")
        self._exclude_parents(spec, prefix)
        return prefix

    @staticmethod
    def _add_camera(spec: mujoco.MjSpec, camera: DepthCamera) -> None:
        spec.worldbody.add_camera(name=_CAMERA, pos=camera.position, quat=quat_from_matrix(camera.rotation),
                                  fovy=camera.fov_y)
        spec.visual.global_.offwidth = max(spec.visual.global_.offwidth, camera.width)
        spec.visual.global_.offheight = max(spec.visual.global_.offheight, camera.height)

    @staticmethod
    def _depth_renderer(model: mujoco.MjModel, camera: DepthCamera) -> mujoco.Renderer:
        """An offscreen depth renderer of ``model`` whose clipping planes are the camera's
        (MuJoCo states them as fractions of the model's extent). A depth image needs no shadows,
        no multisampling, no text and no room for 10000 geoms (MuJoCo's defaults): without them a
        new world's renderer is made in about 5 ms instead of 55."""
        model.vis.map.znear = camera.near / model.stat.extent
        model.vis.map.zfar = camera.far / model.stat.extent
        model.vis.quality.shadowsize = 0
        model.vis.quality.offsamples = 0
        renderer = mujoco.Renderer(model, camera.height, camera.width, max_geom=2 * model.ngeom + 10,
                                   font_scale=mujoco.mjtFontScale.mjFONTSCALE_50)
        renderer.enable_depth_rendering()
        return renderer

    def _render_depth(self) -> np.ndarray:
        self._renderer.update_scene(self.data, camera=_CAMERA)
        return self._renderer.render()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
        self.model = self.data = self._renderer = None

    # -- for recordings -----------------------------------------------------------------
    def _find_bodies(self) -> dict[str, int]:
        m = self.model
        with_geoms = set(m.geom_bodyid.tolist())
        robot = range(1, self._robot_bodies)
        return {(f"robot/{m.body(b).name}" if b in robot else m.body(b).name): b for b in sorted(with_geoms) if b > 0}

    def shapes(self) -> list[Shape]:
        m, out = self.model, []
        bodies = {b: name for name, b in self._bodies().items()}
        for gid in range(m.ngeom):
            body = bodies.get(int(m.geom_bodyid[gid]))
            if body is None:
                continue
            local = np.concatenate([m.geom_pos[gid], m.geom_quat[gid]])
            if m.geom_type[gid] == mujoco.mjtGeom.mjGEOM_BOX:
                out.append(Shape(body, local, half_size=m.geom_size[gid].copy()))
            elif m.geom_type[gid] == mujoco.mjtGeom.mjGEOM_MESH:
                mesh = m.geom_dataid[gid]
                v0, nv = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
                f0, nf = m.mesh_faceadr[mesh], m.mesh_facenum[mesh]
                out.append(Shape(body, local, vertices=m.mesh_vert[v0 : v0 + nv].astype(float),
                                 triangles=m.mesh_face[f0 : f0 + nf].copy()))
            elif int(m.geom_type[gid]) in _ROUND:
                vertices, triangles = tessellate(_ROUND[int(m.geom_type[gid])], *m.geom_size[gid][:2])
                out.append(Shape(body, local, vertices=vertices, triangles=triangles))
        return out

    def body_poses(self) -> dict[str, np.ndarray]:
        d = self.data
        return {name: np.concatenate([d.xpos[b], d.xquat[b]]) for name, b in self._bodies().items()}

    # -- Algorithm 1's observe, and the physics of execute ---------------------------------
    def _observe(self) -> Observation:
        d = self.data
        fingers = d.qpos[self._finger_q]
        grasp, struck = self._contact(fingers)
        return Observation(
            ee_pose=self._ee_pose(d.xpos[self._tcp], d.xquat[self._tcp]),
            joints=d.qpos[self._arm_q],
            object_joints=self._opening(d.qpos[[self._acted_q]]),
            fingers=fingers,
            grasp=grasp,
            struck=struck,
        )

    def _touch(self, fingers: bool) -> Touch:
        n, contact = self.data.ncon, self.data.contact
        bodies = self.model.geom_bodyid[contact.geom[:n][contact.dist[:n] <= TOUCH_DISTANCE]]
        kinds = self._body_kind[bodies]
        struck = bool(np.any(kinds[:, 0] * kinds[:, 1] == 2))  # an arm link (1) and an object part (2)
        if not fingers:
            return Touch(False, struck)
        touching = {a if a in self._finger_bodies else b for a, b in bodies.tolist()
                    if (a in self._finger_bodies and b in self._moved) or (b in self._finger_bodies and a in self._moved)}
        return Touch(len(touching) == len(self._finger_bodies), struck)

    def _grip(self, finger: float) -> None:
        arm = len(self.home)
        self.data.ctrl[arm : arm + len(panda.FINGER_JOINTS)] = finger

    def _drive(self, targets: list[float], velocities: list[float]) -> None:
        arm = len(targets)
        self.data.act[:arm] = self._target  # the last action, exactly: where the targets start
        self.data.ctrl[:arm] = self.data.ctrl[-arm:] = velocities
        mujoco.mj_step(self.model, self.data, nstep=self.substeps)

    def _substep(self, targets: list[float]) -> None:
        self.data.ctrl[: len(targets)] = targets
        mujoco.mj_step(self.model, self.data)

    # -- the hindsight ceiling's scratch copies: MuJoCo copies its state exactly -------------------
    def _engine_state(self) -> mujoco.MjData:
        return copy.copy(self.data)

    def _set_engine_state(self, state: mujoco.MjData) -> None:
        mujoco.mj_copyData(self.data, self.model, state)


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Simulator)
    _simulators: list[type[Simulator]] = [MujocoWorld]
