"""The cabinet-door task in SAPIEN 3 physics, on the CPU and without a renderer.

See :class:`plugins.cabinet.CabinetDoorTask` for the task's description, randomisations and
success condition. This module only adds the physics: a fresh scene per episode (SAPIEN's
state restore is not bitwise exact, a fresh build is), the Panda from example-robot-data's
URDF with joint-position drives and its links exempt from gravity (ideal gravity compensation,
which a per-step passive-force call would only approximate at a cost), and the cabinet as a
fixed-base articulation whose door hinge has the environment's friction and damping.

Control: see :class:`plugins.world_base.CabinetDoorWorld`.
"""

from __future__ import annotations

import warnings

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import sapien

from mpl.geometry import quat_from_matrix
from mpl.interfaces import Observation, Shape
from plugins import panda
from plugins.cabinet import CabinetDoorTask, CabinetGeometry, Environment, rot_z
from plugins.world_base import CabinetDoorWorld

sapien.set_log_level("off")


def _pose(position: np.ndarray, rot: np.ndarray) -> sapien.Pose:
    return sapien.Pose(np.asarray(position, dtype=np.float32), quat_from_matrix(rot).astype(np.float32))


#: Collision-group bit shared by all robot links (shapes sharing a bit in group 2 never collide).
_ROBOT_GROUP = 1 << 30

#: Rotation taking the joint frame's x-axis (SAPIEN's revolute axis) to the cabinet's -z.
_HINGE_AXIS = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


class SapienWorld(CabinetDoorWorld):
    """Simulator plugin ``simulator=sapien``: see the module docstring."""

    def __init__(self, task: CabinetDoorTask, home: list[float], **settings: float) -> None:
        super().__init__(task, home, **settings)
        self._scene: sapien.Scene | None = None
        self._builder = None

    # -- building -----------------------------------------------------------------------
    def _build(self, env: Environment) -> None:
        scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
        scene.set_timestep(self.timestep)
        scene.add_ground(0.0, render=False)
        self._scene = scene
        self._build_robot(scene)
        self._build_cabinet(scene, env)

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
        for joint in robot.active_joints:
            joint.set_drive_property(stiffness, damping, force_limit=force_limit)
        qpos = np.zeros(robot.dof)
        for i, joint in enumerate(robot.active_joints):
            if joint.name in panda.ARM_JOINTS:
                qpos[i] = self.home[panda.ARM_JOINTS.index(joint.name)]
            else:
                qpos[i] = panda.FINGER_POSITION
            joint.set_drive_target(qpos[i])
        robot.set_qpos(qpos)
        self._arm_index = np.array([robot.active_joints.index(j) for j in self._arm])
        self._drive_setters = [j.set_drive_target for j in self._arm]
        self._robot = robot
        self._ee = robot.find_link_by_name(panda.EE_FRAME)

    def _build_cabinet(self, scene: sapien.Scene, env: Environment) -> None:
        g: CabinetGeometry = env.cabinet.geometry
        builder = scene.create_articulation_builder()
        body = builder.create_link_builder()
        body.set_name("cabinet_body")
        body.add_box_collision(sapien.Pose(g.body_center.astype(np.float32)), half_size=g.body_half_size)
        door = builder.create_link_builder(body)
        door.set_name("cabinet_door")
        door.set_joint_name("door_hinge")
        door.set_joint_properties(
            "revolute",
            limits=[[0.0, np.pi / 2]],
            pose_in_parent=_pose(g.hinge_origin, _HINGE_AXIS),
            pose_in_child=_pose(np.zeros(3), _HINGE_AXIS),
            damping=env.door_damping,
        )
        volume = float(np.prod(2 * g.door_half_size))
        door.add_box_collision(
            sapien.Pose(g.door_center_in_door.astype(np.float32)),
            half_size=g.door_half_size,
            density=self.door_mass / volume,
        )
        cabinet = builder.build(fix_root_link=True)
        cabinet.set_name("cabinet")
        pose = env.cabinet.pose
        cabinet.set_root_pose(_pose(pose.position, rot_z(pose.yaw)))
        hinge = cabinet.active_joints[0]
        hinge.set_friction(env.door_friction)
        cabinet.set_qpos(np.array([self.task.initial_door_angle]))
        self._cabinet = cabinet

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
        links += [(f"cabinet/{link.name.removeprefix('cabinet_')}", link) for link in self._cabinet.links]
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
        return out

    def body_poses(self) -> dict[str, np.ndarray]:
        poses = {name: link.entity_pose for name, link in self._bodies().items()}
        return {name: np.concatenate([pose.p, pose.q]).astype(float) for name, pose in poses.items()}

    # -- Algorithm 1's observe, and the physics of execute ---------------------------------
    def observe(self) -> Observation:
        pose = self._ee.entity_pose
        return Observation(
            ee_pose=self._ee_pose(pose.p, pose.q),
            joints=np.asarray(self._robot.qpos, dtype=float)[self._arm_index],
            object_joints=np.asarray(self._cabinet.qpos, dtype=float),
        )

    def _substep(self, targets: list[float]) -> None:
        for set_target, value in zip(self._drive_setters, targets):  # Python floats: cheapest for SAPIEN
            set_target(value)
        self._scene.step()
