"""The planner's collision model: the Panda's meshes against a hypothesised articulated object.

The object is the task's URDF (:mod:`plugins.articulated`), loaded by Pinocchio with its coal
collision geometry (:mod:`plugins.object_model`); its acted joint (revolute: an angle, prismatic:
an opening in metres) is set from the planner's value, every other joint at 0.
:meth:`CabinetCollisionModel.first_colliding_motion` checks the motions between a path's
waypoints too, at configurations no further apart than a resolution in metres.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np
import pinocchio as pin

from mpl.core.checks import ConfigError
from plugins.articulated import Layout, rot_z
from plugins.cabinet import Cabinet, CabinetTask
from plugins.object_model import ObjectModel, bounding_box, box_corners, load_object
from plugins.panda import PandaModel


def _link_boxes(robot: PandaModel) -> tuple[list[int], np.ndarray]:
    """The moving joints of ``robot`` that carry collision shapes, and for each the corners of the
    box, in the joint's frame, that holds them all: (joints, 4, 8), in homogeneous coordinates."""
    assert robot.geom is not None
    corners: dict[int, list[np.ndarray]] = {}
    for g in robot.geom.geometryObjects:
        if g.parentJoint > 0:
            corners.setdefault(g.parentJoint, []).append(box_corners(g.placement, *bounding_box(g.geometry)))
    joints = sorted(corners)
    boxes = []
    for joint in joints:
        stacked = np.hstack(corners[joint])
        low, high = stacked.min(axis=1), stacked.max(axis=1)
        boxes.append(np.vstack([box_corners(pin.SE3.Identity(), (low + high) / 2, (high - low) / 2), np.ones((1, 8))]))
    return joints, np.stack(boxes)


def _shape_boxes(geom: pin.GeometryModel, ids: Iterable[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For collision objects ``ids`` of ``geom``, the boxes that hold them in their parent
    joint's frame: rotations (n, 3, 3), centres (n, 3), half-sizes (n, 3)."""
    boxes = [(g.placement, *bounding_box(g.geometry)) for g in (geom.geometryObjects[i] for i in ids)]
    return (np.array([m.rotation for m, _, _ in boxes]), np.array([m.act(c) for m, c, _ in boxes]),
            np.array([h for _, _, h in boxes]))


def _apart(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray], offset: np.ndarray,
           gap: float) -> np.ndarray:
    """Whether boxes ``a`` and ``b`` (rotations (n, 3, 3) and half-sizes (n, 3) in the world, b's
    centre ``offset`` (n, 3) from a's) stand more than ``gap`` apart along the normal of one of
    their faces: a separating axis, so whatever each holds is apart too. (The axes across pairs of
    edges are not tried: a pair that only they would part is taken as near.)"""
    (ra, ha), (rb, hb) = a, b
    rotation = np.matmul(ra.transpose(0, 2, 1), rb)  # b's axes in a's frame
    local = np.sum(ra * offset[:, :, None], axis=1)  # the offset in a's frame
    spread = np.abs(rotation)
    along_a = np.abs(local) > ha + np.sum(spread * hb[:, None, :], axis=2) + gap
    along_b = np.abs(np.sum(local[:, :, None] * rotation, axis=1)) > np.sum(ha[:, :, None] * spread, axis=1) + hb + gap
    return along_a.any(axis=1) | along_b.any(axis=1)


#: How far apart (m) two shapes' boxes must stand for the pair to be left out of a path's checks.
_GAP = 1e-3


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
        self._link_joints, self._link_boxes = _link_boxes(robot)
        self._robot_ids = robot_ids
        self._shape_joints = np.array([geom.geometryObjects[i].parentJoint for i in robot_ids])
        self._shapes = _shape_boxes(geom, robot_ids)
        self._radii = np.sqrt(np.sum(self._shapes[2] ** 2, axis=1)) + _GAP  # the balls around the robot's boxes, and the gap
        # Per moving joint, its shapes and their boxes' centres in its frame (homogeneous, (4, shapes)).
        self._centers = [(joint, shapes, np.vstack([self._shapes[1][shapes].T, np.ones((1, len(shapes)))]))
                         for joint in np.unique(self._shape_joints) for shapes in [np.flatnonzero(self._shape_joints == joint)]]
        self._cabinet: Cabinet | None = None
        self._root: pin.SE3 | None = None  # the placed cabinet's (_root)
        self._placed: dict[float, list[pin.SE3]] = {}
        self._static_world: list[pin.SE3] | None = None  # the placed cabinet's shapes in the world, as first placed
        self._angle: float | None = None  # the acted joint's value that the shapes stand at (_place)
        self._candidate_boxes: tuple | None = None  # _candidates'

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
        self._static_world = None
        self._angle = None
        self._candidate_boxes = None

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
        local = model.placements(angle)
        if cabinet is not self._cabinet:
            root = _root(cabinet, model.layout)
            return [root * m for m in local]
        if self._static_world is None:  # the placed cabinet's static shapes: placed once
            self._static_world = [self._root * m for m in local]
        placed = list(self._static_world)
        for k in model.moving:
            placed[k] = self._root * local[k]
        return placed

    def surface_point(self, cabinet: Cabinet, angle: float, distance: float, height: float,
                      face: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A point on the leaf's outer (``face`` 1) or inner (-1) face, the face's outward normal
        and the leaf's direction away from its hinge, in the world (``distance`` from the
        hinge's (slide origin's) edge, ``height`` from the bottom edge)."""
        leaf = self.model_of(cabinet).leaf
        placement = self.world_placements(cabinet, angle)[leaf.index]
        rotation = placement.rotation
        return placement.act(leaf.point(distance, height, face)), rotation @ leaf.outward(face), rotation @ leaf.along()

    def _place(self, angle: float) -> None:
        """Stand the placed cabinet's shapes at ``angle``: all after :meth:`set_cabinet`, then only
        those that the acted joint moves, and none while it stays (a plan's checks mostly share one).
        The placements at an angle that :meth:`world_placements` has not kept (one between two
        waypoints) are not kept either: no other check asks for it."""
        assert self._cabinet is not None, "set_cabinet() first"
        if angle == self._angle:
            return
        placements = self._placed.get(angle) or self._world_placements(self._cabinet, angle)
        for k in range(len(self._ids)) if self._angle is None else self.object.moving:
            self.geom.geometryObjects[self._ids[k]].placement = placements[k]
        self._angle = angle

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

    def first_collision(self, joints: Sequence[np.ndarray], angles: Sequence[float], resolution: float,
                        cut: Callable[[int], bool] | None = None) -> tuple[int, int | None]:
        """How many of the path's waypoints it keeps, and the first of those that :meth:`collides`,
        else :meth:`first_colliding_motion`'s answer for them (None: none collides).

        The path keeps them all, unless the first collision (in that order) is at a waypoint ``i``
        where ``cut(i)`` holds (where the path may end instead): then its first ``i``, and so the
        motions between them, those waypoints being clear, are what is checked. The pieces and the
        pairs left out are those of the whole path: a prefix's are a part of them.

        The pairs that cannot collide at any configuration these checks visit are left out of
        them (the verdicts stay the same; coal's work shrinks to the pairs that come near): a
        pair of the robot's shapes, or of one of them and a part of the object that the acted
        joint does not move, whose boxes stand apart (:func:`_apart`) at every waypoint and every
        piece of the motions between them."""
        q, a = np.asarray(joints, dtype=float), np.asarray(angles, dtype=float)
        pieces, placements = self._pieces(q, resolution)
        apart = self._pairs_apart(placements, float(a[0]))
        for k in apart:
            self.data.deactivateCollisionPair(k)
        try:
            end = len(q)
            hit = next((i for i in range(end) if self.collides(q[i], float(a[i]))), None)
            if hit is not None and cut is not None and cut(hit):
                end, hit = hit, None
            if hit is None:
                hit = self._first_colliding_motion(q[:end], a[:end], pieces[: end - 1])
                if hit is not None and end == len(q) and cut is not None and cut(hit):
                    end, hit = hit, None  # every waypoint and every motion before it clear
            return end, hit
        finally:
            for k in apart:
                self.data.activateCollisionPair(k)

    def _pairs_apart(self, placements: np.ndarray, angle: float) -> list[int]:
        """The collision pairs, of the robot's shapes and of them with the object's static part
        (placed as at ``angle``: at any), whose boxes stand apart at every one of the robot's joint
        placements ``placements`` (configurations, joints, 4, 4)."""
        index, first, second, reach, static, halves = self._candidates(angle)
        if not len(index):
            return []
        n = len(placements)
        by_joint = placements.transpose(1, 0, 2, 3)  # joint-major, as joint_placements makes them
        centers = np.empty((n, len(halves), 3))
        centers[:, len(self._shapes[0]):] = static[1]
        for joint, shapes, points in self._centers:  # per joint one (configurations x 3, 4) @ (4, shapes) product
            centers[:, shapes] = np.dot(by_joint[joint, :, :3].reshape(3 * n, 4), points).reshape(n, 3, -1).transpose(0, 2, 1)
        tried = self._near_the_sweep(centers, first, second, static)
        first, second = first[tried], second[tried]
        # The balls around the boxes first: most pairs stand far apart; the boxes' faces where they do not.
        offsets = centers[:, second] - centers[:, first]
        near = np.einsum("npi,npi->np", offsets, offsets) <= reach[tried]
        # Against a static box (a cabinet's body: a ball around it is far too big), the robot shape's ball and the box itself.
        robot = len(self._shapes[0])
        fixed = np.flatnonzero(second >= robot)
        if len(fixed):
            box = second[fixed] - robot
            local = np.einsum("npi,pij->npj", offsets[:, fixed], static[0][box])  # the ball's centre in the box's frame
            outside = np.maximum(np.abs(local) - halves[second[fixed]], 0.0)
            near[:, fixed] = np.einsum("npi,npi->np", outside, outside) <= self._radii[first[fixed]] ** 2
        rows, columns = np.nonzero(near)
        if len(rows):
            a, b = first[columns], second[columns]
            near[rows, columns] = ~_apart((self._rotations(placements, static[0], rows, a), halves[a]),
                                          (self._rotations(placements, static[0], rows, b), halves[b]), offsets[rows, columns], _GAP)
        apart = np.ones(len(index), dtype=bool)
        apart[tried] = ~near.any(axis=0)
        return [int(k) for k in index[apart]]

    def _near_the_sweep(self, centers: np.ndarray, first: np.ndarray, second: np.ndarray,
                        static: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        """The pairs (indices into ``first``, ``second``) worth trying at every configuration: all
        but those of a robot shape and a static box that the ball around the shape clears wherever
        its centre goes (``centers``: configurations, boxes, 3), the box's world-aligned bounds
        apart from those of the centre's sweep. The test at each configuration would part them too:
        this leaves it the pairs that come near (of a cabinet's many boxes, few)."""
        robot = len(self._shapes[0])
        fixed = np.flatnonzero(second >= robot)
        shape, box = first[fixed], second[fixed] - robot
        low, high = centers[:, :robot].min(axis=0)[shape], centers[:, :robot].max(axis=0)[shape]
        centre, extent = static[1][box], static[2][box]
        gap = np.maximum(np.maximum(low - (centre + extent), (centre - extent) - high), 0.0)
        clear = np.sum(gap * gap, axis=1) > self._radii[shape] ** 2
        keep = np.ones(len(first), dtype=bool)
        keep[fixed[clear]] = False
        return np.flatnonzero(keep)

    def _rotations(self, placements: np.ndarray, static: np.ndarray, rows: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        """The rotations in the world of ``boxes`` (robot shapes, then static ones) at
        configurations ``rows`` of ``placements``."""
        robot = len(self._shapes[0])
        out = np.empty((len(rows), 3, 3))
        mine = boxes < robot
        out[mine] = np.matmul(placements[rows[mine], self._shape_joints[boxes[mine]], :3, :3], self._shapes[0][boxes[mine]])
        out[~mine] = static[boxes[~mine] - robot]
        return out

    def _candidates(self, angle: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                                 tuple[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
        """What :meth:`_pairs_apart` tries, made once per placed cabinet: the pairs (their indices,
        and their two boxes' in the list of the robot's shapes then the object's static ones), the
        square of the distance of their boxes' centres beyond which the balls around them stand
        :data:`_GAP` apart, the static boxes' rotations, centres and world-aligned half-extents in
        the world, and every box's half-sizes."""
        assert self._cabinet is not None, "set_cabinet() first"
        if self._candidate_boxes is None:
            static = [k for k in range(len(self._ids)) if k not in self.object.moving]
            world = [self.world_placements(self._cabinet, angle)[k] for k in static]
            boxes_static = [bounding_box(self.object.geom.geometryObjects[k].geometry) for k in static]
            center, half = np.array([c for c, _ in boxes_static]).reshape(-1, 3), np.array([h for _, h in boxes_static])
            boxes = {**{gid: i for i, gid in enumerate(self._robot_ids)},
                     **{self._ids[k]: len(self._robot_ids) + i for i, k in enumerate(static)}}
            pairs = np.array([(n, boxes[p.first], boxes[p.second]) for n, p in enumerate(self.geom.collisionPairs)
                              if p.first in boxes and p.second in boxes], dtype=int).reshape(-1, 3)
            rotations = np.array([m.rotation for m in world]).reshape(-1, 3, 3)
            placed = (rotations, np.array([m.act(c) for m, c in zip(world, center)]).reshape(-1, 3),
                      np.einsum("sij,sj->si", np.abs(rotations), half.reshape(-1, 3)))
            halves = np.concatenate([self._shapes[2], half.reshape(-1, 3)])
            radii = np.sqrt(np.sum(halves * halves, axis=1))
            reach = (radii[pairs[:, 1]] + radii[pairs[:, 2]] + _GAP) ** 2  # squared: the balls' centres further apart part them
            self._candidate_boxes = (*pairs.T, reach, placed, halves)
        return self._candidate_boxes

    def first_colliding_motion(self, joints: Sequence[np.ndarray], angles: Sequence[float],
                               resolution: float) -> int | None:
        """The first ``i`` whose motion from waypoint ``i - 1`` to ``i`` collides between them, or
        None (the waypoints themselves are :meth:`collides`'s to check).

        A motion is the straight joint-space segment, the acted joint's value linear along it
        too. It is checked at evenly spaced configurations (:meth:`pieces`), so many that from
        one to the next no point of the robot's collision shapes moves more than ``resolution``
        metres. The object's moving parts are not in that bound: they move with the acted
        joint, by its change over the motion divided among the same pieces."""
        q, a = np.asarray(joints, dtype=float), np.asarray(angles, dtype=float)
        return self._first_colliding_motion(q, a, self.pieces(q, resolution))

    def _first_colliding_motion(self, q: np.ndarray, a: np.ndarray, counts: np.ndarray) -> int | None:
        for i, pieces in enumerate(counts, 1):
            if pieces > 1:
                s = np.arange(1, pieces) / pieces
                between = zip(q[i - 1] + s[:, None] * (q[i] - q[i - 1]), (a[i - 1] + s * (a[i] - a[i - 1])).tolist())
                if any(self.collides(qs, angle) for qs, angle in between):
                    return i
        return None

    def pieces(self, joints: np.ndarray, resolution: float) -> np.ndarray:
        return self._pieces(joints, resolution)[0]

    def _pieces(self, joints: np.ndarray, resolution: float) -> tuple[np.ndarray, np.ndarray]:
        """For each motion between consecutive rows of ``joints``, into how many
        even pieces to cut it (see :meth:`first_colliding_motion`): so many that in none does a
        point of the robot's collision shapes move more than ``resolution``.

        The robot's displacements are measured at the corners of the boxes that hold each link's
        shapes (:meth:`link_corners`): a link moves rigidly, so a point's displacement is affine
        in the point and its length convex, and over a box the longest is at a corner. Link
        origins alone would not bound it: the fingers reach 0.2 m past joint 7's origin, and a
        point far from a turning axis moves further than a point near it. The pieces are first
        counted from each motion's ends; then each piece is measured, and the count raised where
        one moves further than ``resolution`` (a point on an arc moves further in a piece than
        its share of the ends' displacement). Within a piece each point follows an arc whose
        chord is at most ``resolution``."""
        pieces = np.ones(len(joints) - 1, dtype=int)
        while True:
            motion = np.repeat(np.arange(len(pieces)), pieces)  # the motion of each piece
            t = (np.arange(len(motion)) - (np.cumsum(pieces) - pieces)[motion]) / pieces[motion]  # where each starts
            samples = np.vstack([joints[motion] + t[:, None] * (joints[motion + 1] - joints[motion]), joints[-1:]])
            placements = self.robot.joint_placements(samples)
            steps = _steps(self._corners(placements))
            longest = np.zeros(len(pieces))
            np.maximum.at(longest, motion, steps)
            over = longest > resolution
            if not over.any():
                return pieces, placements
            pieces[over] = np.ceil(pieces[over] * longest[over] / resolution).astype(int)

    def link_corners(self, joints: np.ndarray) -> np.ndarray:
        """The corners, (configurations, links, 3, 8), of the boxes that hold each moving link's
        collision shapes, in the world at each row of ``joints``."""
        return self._corners(self.robot.joint_placements(joints))

    def _corners(self, placements: np.ndarray) -> np.ndarray:
        """:meth:`link_corners` from the joints' placements, (configurations, joints, 4, 4)."""
        # Per link one (configurations x 3, 4) @ (4, 8) product: a stack of 3 x 4 ones costs four times as much.
        placements = placements.transpose(1, 0, 2, 3)[self._link_joints, :, :3]
        links, n = placements.shape[:2]
        return np.matmul(placements.reshape(links, 3 * n, 4), self._link_boxes).reshape(links, n, 3, 8).transpose(1, 0, 2, 3)


def _steps(corners: np.ndarray) -> np.ndarray:
    """The longest displacement of a corner from each configuration of ``corners``,
    (configurations, links, 3, 8), to the next."""
    steps = np.diff(corners, axis=0)
    return np.sqrt(np.max(np.sum(steps * steps, axis=2), axis=(1, 2)))
