"""The planner's collision model: the Panda's meshes against a hypothesised articulated object.

The object is the task's URDF (:mod:`plugins.articulated`), loaded by Pinocchio with its coal
collision geometry (:mod:`plugins.object_model`); its acted joint (revolute: an angle, prismatic:
an opening in metres) is set from the planner's value, every other joint at 0.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pinocchio as pin

from mpl.core.checks import ConfigError
from plugins.articulated import Layout, rot_z
from plugins.cabinet import Cabinet, CabinetTask
from plugins.object_model import ObjectModel, load_object
from plugins.panda import PandaModel


def _root(cabinet: Cabinet, layout: Layout) -> pin.SE3:
    """Where the root frame of ``cabinet``'s object (laid out by ``layout``) stands in the world."""
    position, yaw = layout.root(cabinet.pose.position, cabinet.pose.yaw)
    return pin.SE3(rot_z(yaw), np.asarray(position, dtype=float))


class CabinetCollisionModel:
    """Self-collision (SRDF pairs) plus every robot link against the articulated object.

    ``contact_links`` may touch the parts that the acted joint moves (the door, the drawer): they
    are the pushing end of the arm, and the planned contact puts them on the leaf's surface.
    """

    def __init__(self, robot: PandaModel, task: CabinetTask, contact_links: Iterable[str]) -> None:
        if robot.geom is None:
            raise ValueError("the collision model needs a PandaModel built with collision=True")
        self.robot = robot
        self.task = task
        self.object = load_object(task.articulated_object(task.geometry))
        self._model_of: tuple[object, ObjectModel] = (task.geometry, self.object)
        geom = robot.geom.clone()
        robot_ids = list(range(geom.ngeoms))
        self._ids = [geom.addGeometryObject(pin.GeometryObject(g.name, 0, pin.SE3.Identity(), g.geometry))
                     for g in self.object.geom.geometryObjects]
        allowed = set(contact_links)
        known = {robot.model.frames[g.parentFrame].name for g in geom.geometryObjects[: len(robot_ids)]}
        unknown = allowed - known
        if unknown:
            raise ConfigError(f"planner.contact_links: unknown links {sorted(unknown)}; known: {sorted(known)}")
        for gid in robot_ids:
            link = robot.model.frames[geom.geometryObjects[gid].parentFrame].name
            for k, oid in enumerate(self._ids):
                if link not in allowed or k not in self.object.moving:
                    geom.addCollisionPair(pin.CollisionPair(gid, oid))
        self.geom = geom
        self.data = geom.createData()
        self._cabinet: Cabinet | None = None
        self._root: pin.SE3 | None = None  # the placed cabinet's (_root)
        self._placed: dict[float, list[pin.SE3]] = {}

    def set_cabinet(self, cabinet: Cabinet) -> None:
        """Place the hypothesised object; reload its shapes if its geometry gives another URDF."""
        obj = self.model_of(cabinet)
        if obj is not self.object:
            for oid, g in zip(self._ids, obj.geom.geometryObjects):
                self.geom.geometryObjects[oid].geometry = g.geometry
            self.object = obj
            self.data = self.geom.createData()  # collision objects are made from the geometries
        self._cabinet, self._root = cabinet, _root(cabinet, obj.layout)
        self._placed = {}

    def model_of(self, cabinet: Cabinet) -> ObjectModel:
        """The object model of ``cabinet``'s geometry. The last one is kept: a plan asks for it at
        every waypoint, and writing and hashing its URDF each time doubled the planning time."""
        geometry, model = self._model_of
        if cabinet.geometry is not geometry and cabinet.geometry != geometry:
            model = load_object(self.task.articulated_object(cabinet.geometry))
            self._model_of = (cabinet.geometry, model)
        return model

    def world_placements(self, cabinet: Cabinet, angle: float) -> list[pin.SE3]:
        """The collision objects of ``cabinet`` (a hypothesis) in the world, the acted joint at
        ``angle`` (not to be changed in place). Those of the placed cabinet (:meth:`set_cabinet`) are
        kept by angle: a plan asks at each waypoint's angle twice, for the hand's target and for
        the collision check."""
        if cabinet is not self._cabinet:
            return self._world_placements(cabinet, angle)
        if angle not in self._placed:
            self._placed[angle] = self._world_placements(cabinet, angle)
        return self._placed[angle]

    def _world_placements(self, cabinet: Cabinet, angle: float) -> list[pin.SE3]:
        model = self.model_of(cabinet)
        root = self._root if cabinet is self._cabinet else _root(cabinet, model.layout)
        return [root * m for m in model.placements(angle)]

    def surface_point(self, cabinet: Cabinet, angle: float, distance: float, height: float,
                      face: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A point on the leaf's outer (``face`` 1) or inner (-1) face, the face's outward normal
        and the leaf's direction away from its hinge, in the world (``distance`` from the
        hinge's (slide origin's) edge, ``height`` from the bottom edge)."""
        leaf = self.model_of(cabinet).leaf
        placement = self.world_placements(cabinet, angle)[leaf.index]
        return (placement.act(leaf.point(distance, height, face)), placement.rotation @ leaf.outward(face),
                placement.rotation @ leaf.along())

    def _place(self, angle: float) -> None:
        assert self._cabinet is not None, "set_cabinet() first"
        for oid, placement in zip(self._ids, self.world_placements(self._cabinet, angle)):
            self.geom.geometryObjects[oid].placement = placement

    def collides(self, q: np.ndarray, angle: float) -> bool:
        self._place(angle)
        return bool(pin.computeCollisions(self.robot.model, self.robot.data, self.geom, self.data, q, True))

    def colliding_pairs(self, q: np.ndarray, angle: float) -> list[tuple[str, str]]:
        """Names of the colliding pairs, for diagnostics and tests."""
        self._place(angle)
        pin.computeCollisions(self.robot.model, self.robot.data, self.geom, self.data, q, False)
        names = [g.name for g in self.geom.geometryObjects]
        return [
            (names[p.first], names[p.second])
            for p, res in zip(self.geom.collisionPairs, self.data.collisionResults)
            if res.isCollision()
        ]
