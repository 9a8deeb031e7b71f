"""An articulated-object task (the configured ``task``) in SAPIEN 3 physics, on the CPU and
without a renderer.

The task plugin describes itself (description, randomisations, success). This module only
adds the physics: a fresh scene per episode (SAPIEN's state restore is not bitwise exact, a
fresh build is), the Panda from example-robot-data's URDF with joint-position drives and its
links exempt from gravity (ideal gravity compensation, which a per-step passive-force call
would only approximate at a cost), and the articulated object from the environment's URDF
(:mod:`plugins.articulated`) as a fixed-base articulation, its joints with the URDF's damping
and friction, its links colliding with each other but for a link and its parent and for links
that fixed joints join rigidly (:func:`plugins.articulated.rigid_groups`).

Control: see :mod:`plugins.world_base`; under either law the drives are PhysX's own
joint-position drives, gravity-free links their ideal gravity compensation.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import sapien

from mpl.core.geometry import quat_from_matrix
from mpl.method.interfaces import Observation, Shape, Simulator
from plugins import panda
from plugins.articulated import ArticulatedTask, ObjectEnvironment, moved_links, rigid_groups, rot_z
from plugins.held_joints import rest_positions
from plugins.shapes import tessellate
from plugins.world_base import TOUCH_DISTANCE, ArticulatedObjectWorld, Touch

sapien.set_log_level("off")


def _pose(position: np.ndarray, rot: np.ndarray) -> sapien.Pose:
    return sapien.Pose(np.asarray(position, dtype=np.float32), quat_from_matrix(rot).astype(np.float32))


#: PhysX's round shapes (cylinders and capsules along their x-axis), as :func:`plugins.shapes.tessellate` names them.
_ROUND = {sapien.physx.PhysxCollisionShapeCylinder: "cylinder", sapien.physx.PhysxCollisionShapeCapsule: "capsule",
          sapien.physx.PhysxCollisionShapeSphere: "sphere"}

#: Collision-group bit shared by all robot links (shapes sharing a bit in group 2 never collide).
_ROBOT_GROUP = 1 << 30
#: How many of an object's rigid groups get a bit of their own in group 2 (the bits below the robot's).
_OBJECT_GROUPS = 30


class SapienWorld(ArticulatedObjectWorld):
    """Simulator plugin ``simulator=sapien``: see the module docstring."""

    no_render_reason = ("no rendering device: SAPIEN renders through Vulkan, and its renderer finds no device on "
                        "the CPU machines this world is built for, so it simulates physics only")

    def __init__(self, task: ArticulatedTask, home: list[float], **settings: Any) -> None:
        super().__init__(task, home, **settings)
        self._scene: sapien.Scene | None = None
        self._builder: Any = None  # sapien's ArticulationBuilder, once made

    # -- building -----------------------------------------------------------------------
    def _build(self, env: ObjectEnvironment) -> None:
        scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
        scene.set_timestep(self.timestep)
        scene.add_ground(0.0, render=False)
        self._scene = scene
        self._step = scene.physx_system.step  # what Scene.step calls, without its Python wrapper
        self._build_robot(scene)
        self._build_object(scene, env)

    def _robot_builder(self, scene: sapien.Scene):
        """The Panda's articulation builder, parsed from the URDF once and reused for every scene."""
        if self._builder is None:
            builder = scene.create_urdf_loader().load_file_as_articulation_builder(
                str(panda.urdf_path()), package_dir=str(panda.package_dir())
            )
            for link in builder.link_builders:
                link.visual_records = []
                # No self-collision in physics: the convex hulls of neighbouring links (hand and
                # link 7 sit across the fixed link 8) overlap. The planner checks self-collision.
                link.collision_groups[2] |= _ROBOT_GROUP
            self._builder = builder
        return self._builder.set_scene(scene)

    def _build_robot(self, scene: sapien.Scene) -> None:
        robot = self._robot_builder(scene).build(fix_root_link=True)
        for link in robot.links:  # ideal gravity compensation, without a per-step Python call
            link.disable_gravity = True
        robot.set_name("panda")
        joints = {j.name: j for j in robot.active_joints}
        stiffness, damping, force_limit = self.drive
        self._arm = [joints[name] for name in panda.ARM_JOINTS]
        self._fingers = [joints[name] for name in panda.FINGER_JOINTS]
        for joint in robot.active_joints:
            joint.set_drive_property(stiffness, damping, force_limit=self.gripper_force if joint in self._fingers else force_limit)
        qpos = np.zeros(robot.dof)
        for i, joint in enumerate(robot.active_joints):
            if joint.name in panda.ARM_JOINTS:
                qpos[i] = self.home[panda.ARM_JOINTS.index(joint.name)]
            else:
                qpos[i] = panda.FINGER_POSITION
            joint.set_drive_target(qpos[i])
        robot.set_qpos(qpos)
        self._arm_index = np.array([robot.active_joints.index(j) for j in self._arm])
        self._finger_index = np.array([robot.active_joints.index(j) for j in self._fingers])
        self._finger_links = [robot.find_link_by_name(name).entity for name in panda.FINGER_LINKS]
        self._arm_links = {robot.find_link_by_name(name).entity for name in panda.ARM_LINKS}
        self._drive_setters = [j.set_drive_target for j in self._arm]
        self._velocity_setters = [j.set_drive_velocity_target for j in self._arm]
        self._robot = robot
        self._ee = robot.find_link_by_name(panda.EE_FRAME)

    def _build_object(self, scene: sapien.Scene, env: ObjectEnvironment) -> None:
        """The articulated object from its URDF, root fixed at the environment's pose, the acted
        joint at the task's initial position, every other (passive) joint at its rest value
        (:func:`plugins.held_joints.rest_positions`). Its links collide with each other but for
        a link and its parent (PhysX's rule for articulations) and for those of a rigid group (a
        bit of collision group 2 each)."""
        loader = scene.create_urdf_loader()
        builder = loader.load_file_as_articulation_builder(str(env.object.urdf))
        friction = {}
        for link in builder.link_builders:
            link.visual_records = []
            friction[link.joint_record.name] = link.joint_record.friction
        for bit, group in enumerate(rigid_groups(env.object)[:_OBJECT_GROUPS]):
            for link in builder.link_builders:
                if link.name in group:
                    link.collision_groups[2] |= 1 << bit
        articulated = builder.build(fix_root_link=True)
        articulated.set_name(env.object.name)
        pose = env.object_pose
        articulated.set_root_pose(_pose(pose.position, rot_z(pose.yaw)))
        rest = rest_positions(env.object.tree, env.object.joint)
        qpos = np.zeros(articulated.dof)
        for i, joint in enumerate(articulated.active_joints):
            joint.set_friction(friction[joint.name])  # the loader's friction is not applied (SAPIEN 3.0.3)
            if joint.name == env.object.joint:
                qpos[i], self._acted = self.initial_joint, i
            else:
                qpos[i] = rest[joint.name]
        articulated.set_qpos(qpos)
        self._object = articulated
        moved = moved_links(env.object)
        self._moved = [link.entity for link in articulated.links if link.name in moved]
        self._object_links = {link.entity for link in articulated.links}

    def close(self) -> None:
        self._scene = None

    @property
    def scene(self) -> sapien.Scene:
        """The current SAPIEN scene (for benchmarks and debugging)."""
        if self._scene is None:
            raise RuntimeError("no scene yet: call reset(seed) first")
        return self._scene

    # -- for recordings -----------------------------------------------------------------
    def _find_bodies(self) -> dict[str, sapien.physx.PhysxArticulationLinkComponent]:
        links = [(f"robot/{link.name}", link) for link in self._robot.links]
        links += [(f"{self._object.name}/{link.name}", link) for link in self._object.links]
        return {name: link for name, link in links if link.collision_shapes}

    def shapes(self) -> list[Shape]:
        out = []
        for name, link in self._bodies().items():
            for shape in link.collision_shapes:
                pose = shape.local_pose
                local = np.concatenate([pose.p, pose.q]).astype(float)
                if isinstance(shape, sapien.physx.PhysxCollisionShapeBox):
                    out.append(Shape(name, local, half_size=np.asarray(shape.half_size, dtype=float)))
                elif isinstance(shape, sapien.physx.PhysxCollisionShapeConvexMesh):
                    vertices = np.asarray(shape.vertices, dtype=float) * np.asarray(shape.scale, dtype=float)
                    out.append(Shape(name, local, vertices=vertices, triangles=np.asarray(shape.triangles)))
                elif isinstance(shape, tuple(_ROUND)):
                    round_shape: Any = shape  # a sphere, capsule or cylinder: each has a radius
                    vertices, triangles = tessellate(_ROUND[type(shape)], round_shape.radius,
                                                     getattr(shape, "half_length", 0.0), axis=0)
                    out.append(Shape(name, local, vertices=vertices, triangles=triangles))
        return out

    def body_poses(self) -> dict[str, np.ndarray]:
        poses = {name: link.entity_pose for name, link in self._bodies().items()}
        return {name: np.concatenate([pose.p, pose.q]).astype(float) for name, pose in poses.items()}

    # -- Algorithm 1's observe, and the physics of execute ---------------------------------
    def _observe(self) -> Observation:
        pose = self._ee.entity_pose
        qpos = np.asarray(self._robot.qpos, dtype=float)
        fingers = qpos[self._finger_index]
        grasp, struck = self._contact(fingers)
        return Observation(
            ee_pose=self._ee_pose(pose.p, pose.q),
            joints=qpos[self._arm_index],
            object_joints=self._opening(np.asarray(self._object.qpos, dtype=float)[[self._acted]]),
            fingers=fingers,
            grasp=grasp,
            struck=struck,
        )

    def _touch(self, fingers: bool) -> Touch:
        held: set[str] = set()
        struck = False
        for contact in self.scene.get_contacts():
            a, b = (body.entity for body in contact.bodies)
            strikes = (a in self._arm_links and b in self._object_links) or (b in self._arm_links and a in self._object_links)
            finger = next((link for link, part in ((a, b), (b, a)) if link in self._finger_links and part in self._moved),
                          None) if fingers else None
            if (strikes or finger is not None) and min(point.separation for point in contact.points) <= TOUCH_DISTANCE:
                struck = struck or strikes
                held.update([finger.name] if finger is not None else [])
        return Touch(len(held) == len(self._finger_links), struck)

    def _grip(self, finger: float) -> None:
        for joint in self._fingers:
            joint.set_drive_target(finger)

    def _set_targets(self, targets: list[float]) -> None:
        for set_target, value in zip(self._drive_setters, targets):  # Python floats: cheapest for SAPIEN
            set_target(value)

    def _drive(self, targets: list[float], velocities: list[float]) -> None:
        self._set_targets(targets)
        for set_velocity, velocity in zip(self._velocity_setters, velocities):
            set_velocity(velocity)
        step = self._step
        for _ in range(self.substeps):
            step()

    def _substep(self, targets: list[float]) -> None:
        self._set_targets(targets)
        self._step()


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Simulator)
    _simulators: list[type[Simulator]] = [SapienWorld]
