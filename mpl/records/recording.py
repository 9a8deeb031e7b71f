"""Rerun recordings of episodes: one ``.rrd`` file per recorded episode.

What a recording holds, on the timelines ``step`` (timesteps) and ``sim_time`` (seconds):

- ``world/<body>``: every simulated body (robot links, the object's parts) with its collision
  geometry (``mesh`` and ``boxes`` children, in the body's frame), posed at every timestep;
- ``world/plans``: each plan of the ensemble as its end-effector line strip (labelled
  ``plan <i>``), and ``world/hypotheses``: the object each plan was planned for, as
  transparent ghost boxes (labelled likewise);
- ``world/chosen``: the chosen plan's line strip, highlighted, replaced at every switch, and
  ``world/switches``: where the end effector was at each switch; ``events``: a text log of them;
- ``world/camera`` (where the simulator has a camera, ``sensors=...``): the camera's pose and
  pinhole, and ``world/camera/depth``: its depth image (metres) at every timestep, which the
  viewer shows as an image and as points in 3D;
- ``scalars/<progress>`` (the task's progress variable, e.g. ``scalars/door_angle``),
  ``scalars/distance_to_goal``, and for a learned selector
  ``scalars/predicted_progress`` (at each choice) against ``scalars/realised_progress`` (when
  the plan lost control).

Body poses are captured during the episode (:class:`EpisodeRecorder` is the loop's observer)
and written in columns at the end, which keeps the overhead small.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mpl.core.atomic import atomic_path
from mpl.core.geometry import matrix_from_quat
from mpl.method.execution import Episode
from mpl.method.interfaces import Camera, Observation, PlanPolicy, Shape, Simulator, Task

PLAN_COLOR = (150, 150, 160, 255)
CHOSEN_COLOR = (255, 140, 0, 255)
GHOST_COLOR = (80, 160, 255, 60)


BODY_COLOR = (170, 120, 80, 255)
ROBOT_COLOR = (220, 220, 225, 255)


def _xyzw(quat_wxyz: np.ndarray) -> np.ndarray:
    return np.asarray(quat_wxyz)[..., [1, 2, 3, 0]]


def _by_body(shapes: Sequence[Shape]) -> dict[str, list[Shape]]:
    out: dict[str, list[Shape]] = {}
    for shape in shapes:
        out.setdefault(shape.body, []).append(shape)
    return out


_GEOMETRY_CACHE: dict[tuple[str, int], list] = {}


def _geometry(rr, body: str, shapes: Sequence[Shape]) -> list:
    """(name, archetype) pairs for a body's shapes, built once per distinct geometry: the robot's
    meshes are the same in every episode, and building rerun archetypes is not free."""
    key = (body, hash(tuple(np.asarray(sh.vertices if sh.half_size is None else sh.half_size).tobytes()
                            + np.asarray(sh.local_pose).tobytes() for sh in shapes)))
    if key not in _GEOMETRY_CACHE:
        out = []
        boxes = [sh for sh in shapes if sh.half_size is not None]
        meshes = [sh for sh in shapes if sh.half_size is None]
        if boxes:
            out.append(("boxes", rr.Boxes3D(
                centers=[sh.local_pose[:3] for sh in boxes], quaternions=[_xyzw(sh.local_pose[3:]) for sh in boxes],
                half_sizes=[sh.half_size for sh in boxes], colors=BODY_COLOR, fill_mode="solid")))
        if meshes:
            vertices, triangles = _merge(meshes)
            out.append(("mesh", rr.Mesh3D(vertex_positions=vertices, triangle_indices=triangles,
                                          albedo_factor=ROBOT_COLOR)))
        _GEOMETRY_CACHE[key] = out
    return _GEOMETRY_CACHE[key]


def _merge(meshes: Sequence[Shape]) -> tuple[np.ndarray, np.ndarray]:
    """One triangle mesh in the body's frame from several posed ones (one log call per body)."""
    vertices, triangles, offset = [], [], 0
    for mesh in meshes:
        vertices.append(mesh.vertices @ matrix_from_quat(mesh.local_pose[3:]).T + mesh.local_pose[:3])
        triangles.append(np.asarray(mesh.triangles) + offset)
        offset += len(vertices[-1])
    return np.concatenate(vertices), np.concatenate(triangles)


class EpisodeRecorder:
    """Observer for :func:`mpl.method.execution.run_episode` that keeps every body's pose."""

    def __init__(self, sim: Simulator) -> None:
        self.sim = sim
        self.shapes: list[Shape] = sim.shapes()
        self.poses: list[dict[str, np.ndarray]] = []
        self.depths: list[np.ndarray] = []

    def __call__(self, t: int, obs: Observation) -> None:
        self.poses.append(self.sim.body_poses())
        if obs.depth is not None:
            self.depths.append(obs.depth)

    def write(
        self,
        path: Path,
        episode: Episode,
        ensemble: Sequence[PlanPolicy],
        task: Task,
        control_dt: float,
        title: str,
        predicts_progress: bool = False,
    ) -> Path:
        import rerun as rr

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            rec = rr.RecordingStream("mpl", recording_id=f"{title}")
            rec.save(str(tmp))
            rec.send_recording_name(title)
            rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
            self._log_bodies(rec, rr, control_dt)
            if self.depths and self.sim.camera is not None:
                self._log_camera(rec, rr, self.sim.camera, control_dt)
            self._log_plans(rec, rr, episode, ensemble, task.progress.unit, control_dt)
            log_scalars(rec, rr, episode, task, control_dt, predicts_progress)
            rec.disconnect()  # flushes everything to the file
        return path

    def _log_bodies(self, rec, rr, control_dt: float) -> None:
        for body, shapes in _by_body(self.shapes).items():
            for name, archetype in _geometry(rr, body, shapes):
                rec.log(f"world/{body}/{name}", archetype, static=True)
        times = _times(rr, len(self.poses), control_dt)
        for body in self.poses[0]:
            poses = np.array([p[body] for p in self.poses])
            if np.all(poses == poses[0]):  # a body that never moved (a fixed base) is static
                rec.log(f"world/{body}", rr.Transform3D(translation=poses[0, :3], quaternion=_xyzw(poses[0, 3:])),
                        static=True)
                continue
            rec.send_columns(f"world/{body}", indexes=times,
                             columns=rr.Transform3D.columns(translation=poses[:, :3], quaternion=_xyzw(poses[:, 3:])))

    def _log_camera(self, rec, rr, camera: Camera, control_dt: float) -> None:
        rec.log("world/camera", rr.Transform3D(translation=camera.position, mat3x3=camera.rotation), static=True)
        rec.log("world/camera", rr.Pinhole(fov_y=math.radians(camera.fov_y), aspect_ratio=camera.width / camera.height,
                                           resolution=[camera.width, camera.height], camera_xyz=rr.ViewCoordinates.RUB),
                static=True)
        for step, depth in enumerate(self.depths):
            _at(rec, step, control_dt)
            rec.log("world/camera/depth", rr.DepthImage(depth, meter=1.0, depth_range=(camera.near, camera.far)))

    def _log_plans(self, rec, rr, episode: Episode, ensemble: Sequence[PlanPolicy], unit: str, control_dt: float) -> None:
        labels = [f"plan {i}" for i in range(len(ensemble))]
        rec.log("world/plans", rr.LineStrips3D([p.path.ee_poses[:, :3] for p in ensemble], radii=0.002,
                                               colors=PLAN_COLOR, labels=labels), static=True)
        ghosts = [(f"plan {i}", g) for i, p in enumerate(ensemble) for g in p.path.info.get("ghost", [])]
        if ghosts:
            rec.log("world/hypotheses", rr.Boxes3D(
                centers=[g["center"] for _, g in ghosts], half_sizes=[g["half_size"] for _, g in ghosts],
                quaternions=[_xyzw(g["quaternion"]) for _, g in ghosts], colors=GHOST_COLOR,
                labels=[label for label, _ in ghosts], show_labels=False, fill_mode="solid"), static=True)
        for segment in episode.segments:
            _at(rec, segment.start, control_dt)
            ee = episode.observations[segment.start, :3]
            rec.log("world/chosen", rr.LineStrips3D([ensemble[segment.plan].path.ee_poses[:, :3]], radii=0.006,
                                                    colors=CHOSEN_COLOR, labels=f"plan {segment.plan}"))
            rec.log("world/switches", rr.Points3D([ee], radii=0.015, colors=CHOSEN_COLOR))
            rec.log("events", rr.TextLog(f"step {segment.start}: plan {segment.plan} chosen "
                                         f"(score {segment.score:.3f}); it covered {segment.progress:.3f} {unit} "
                                         f"in {segment.end - segment.start} steps"))


def _at(rec, step: int, control_dt: float) -> None:
    rec.set_time("step", sequence=step)
    rec.set_time("sim_time", duration=step * control_dt)


def _times(rr, n: int, control_dt: float) -> list:
    steps = np.arange(n)
    return [rr.TimeColumn("step", sequence=steps), rr.TimeColumn("sim_time", duration=steps * control_dt)]


def log_scalars(rec, rr, episode: Episode, task: Task, control_dt: float, predicts: bool) -> None:
    """The task's progress variable and the distance to goal at every timestep, and a learned
    selector's predicted progress against the progress realised."""
    obs = episode.observations
    times = _times(rr, len(obs), control_dt)
    layout = task.observation_layout
    distance = np.array([task.goal.distance(layout.split(o)) for o in obs])
    rec.send_columns(f"scalars/{task.progress.key}", indexes=times,
                     columns=rr.Scalars.columns(scalars=task.progress.values(obs, layout)))
    rec.send_columns("scalars/distance_to_goal", indexes=times, columns=rr.Scalars.columns(scalars=distance))
    if predicts:
        for segment in episode.segments:
            _at(rec, segment.start, control_dt)
            rec.log("scalars/predicted_progress", rr.Scalars(segment.score))
            _at(rec, segment.end, control_dt)
            rec.log("scalars/realised_progress", rr.Scalars(segment.progress))
