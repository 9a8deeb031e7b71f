"""The planner's collision model: the Panda's meshes against a hypothesised cabinet (coal)."""

from __future__ import annotations

from collections.abc import Iterable

import coal
import numpy as np
import pinocchio as pin

from plugins.cabinet import Cabinet, CabinetGeometry, door_box_pose
from plugins.panda import PandaModel


def _box(half_size: np.ndarray) -> coal.Box:
    return coal.Box(*(2 * np.asarray(half_size, dtype=float)))


class CabinetCollisionModel:
    """Self-collision (SRDF pairs) plus every robot link against the cabinet body and door.

    ``contact_links`` may touch the door: they are the pushing end of the arm, and the planned
    contact puts them on the door's surface.
    """

    def __init__(self, robot: PandaModel, geometry: CabinetGeometry, contact_links: Iterable[str]) -> None:
        if robot.geom is None:
            raise ValueError("the collision model needs a PandaModel built with collision=True")
        self.robot = robot
        self.geometry = geometry
        geom = robot.geom.clone()
        robot_ids = list(range(geom.ngeoms))
        self._body = self._add_box(geom, "cabinet_body", geometry.body_half_size)
        self._door = self._add_box(geom, "cabinet_door", geometry.door_half_size)
        allowed = set(contact_links)
        known = {robot.model.frames[g.parentFrame].name for g in geom.geometryObjects[: len(robot_ids)]}
        unknown = allowed - known
        if unknown:
            raise ValueError(f"planner.contact_links: unknown links {sorted(unknown)}; known: {sorted(known)}")
        for gid in robot_ids:
            geom.addCollisionPair(pin.CollisionPair(gid, self._body))
            link = robot.model.frames[geom.geometryObjects[gid].parentFrame].name
            if link not in allowed:
                geom.addCollisionPair(pin.CollisionPair(gid, self._door))
        self.geom = geom
        self.data = geom.createData()
        self._cabinet: Cabinet | None = None

    @staticmethod
    def _add_box(geom: pin.GeometryModel, name: str, half_size: np.ndarray) -> int:
        return geom.addGeometryObject(pin.GeometryObject(name, 0, pin.SE3.Identity(), _box(half_size)))

    def set_cabinet(self, cabinet: Cabinet) -> None:
        """Place the hypothesised cabinet; resize its boxes if its geometry differs."""
        g = cabinet.geometry
        if g != self.geometry:
            for gid, half_size in ((self._body, g.body_half_size), (self._door, g.door_half_size)):
                self.geom.geometryObjects[gid].geometry = _box(half_size)
            self.geometry = g
            self.data = self.geom.createData()  # collision objects are made from the geometries
        pose = cabinet.pose
        self.geom.geometryObjects[self._body].placement = pin.SE3(pose.rotation(), pose.to_world(g.body_center))
        self._cabinet = cabinet

    def _place_door(self, angle: float) -> None:
        rot, center = door_box_pose(self.geometry, self._cabinet.pose, angle)
        self.geom.geometryObjects[self._door].placement = pin.SE3(rot, center)

    def collides(self, q: np.ndarray, door_angle: float) -> bool:
        self._place_door(door_angle)
        return bool(pin.computeCollisions(self.robot.model, self.robot.data, self.geom, self.data, q, True))

    def colliding_pairs(self, q: np.ndarray, door_angle: float) -> list[tuple[str, str]]:
        """Names of the colliding pairs, for diagnostics and tests."""
        self._place_door(door_angle)
        pin.computeCollisions(self.robot.model, self.robot.data, self.geom, self.data, q, False)
        names = [g.name for g in self.geom.geometryObjects]
        return [
            (names[p.first], names[p.second])
            for p, res in zip(self.geom.collisionPairs, self.data.collisionResults)
            if res.isCollision()
        ]
