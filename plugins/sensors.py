"""Camera sensors (config group ``sensors``, off by default): ``sensors=depth`` adds a depth image to
every observation (:attr:`mpl.method.interfaces.Observation.depth`).

A :class:`DepthCamera` is fixed in the world frame: it stands at ``position`` and looks at
``look_at``, ``up`` turning it about its line of sight; ``fov_y`` is its vertical field of view
(degrees) and ``width`` x ``height`` its resolution. Its images hold, per pixel, the depth along
the optical axis in metres (float32, shape (height, width)), clipped to [``near``, ``far``]: what
lies beyond ``far`` (or nothing at all) reads ``far``.

Its frame follows OpenGL's convention, which both MuJoCo's and PyBullet's renderers use: x to the
right of the image, y up, the camera looking along -z. A simulator that renders (``renders = True``
on its world, see :class:`plugins.world_base.ArticulatedObjectWorld`) gets the camera as its
``camera`` argument and renders it with its own engine.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from mpl.core.checks import ConfigError, integer, number, vector
from mpl.method.interfaces import Camera

#: Image sides (pixels) a camera may have.
MAX_SIDE = 4096


class DepthCamera:
    """``sensors=depth``: a fixed pinhole depth camera; see the module docstring (and
    ``conf/sensors/depth.yaml`` for the keys)."""

    def __init__(self, width: int, height: int, position: list[float], look_at: list[float], up: list[float],
                 fov_y: float, near: float, far: float) -> None:
        self.width = integer("sensors.width", width, 1, MAX_SIDE)
        self.height = integer("sensors.height", height, 1, MAX_SIDE)
        self.position = np.array(vector("sensors.position", position, 3))
        self.look_at = np.array(vector("sensors.look_at", look_at, 3))
        self.up = np.array(vector("sensors.up", up, 3))
        self.fov_y = number("sensors.fov_y", fov_y, 0, 180, "()")
        self.near = number("sensors.near", near, 0, ends="(]")
        self.far = number("sensors.far", far, self.near, ends="(]")
        self.rotation = _look_rotation(self.position, self.look_at, self.up)

    @property
    def focal_length(self) -> float:
        """The focal length in pixels (square pixels: the same on both axes)."""
        return self.height / 2 / math.tan(math.radians(self.fov_y) / 2)

    @property
    def aspect(self) -> float:
        return self.width / self.height

    def clip(self, depth: np.ndarray) -> np.ndarray:
        """A rendered depth image in metres as observations hold it: float32, within [near, far]."""
        depth = np.asarray(depth, dtype=np.float32)
        if depth.shape != (self.height, self.width):
            raise ValueError(f"a depth image of this camera is {(self.height, self.width)}, got {depth.shape}")
        return np.clip(depth, self.near, self.far)

    def linearize(self, buffer: np.ndarray) -> np.ndarray:
        """Metres from an OpenGL depth buffer (values in [0, 1], non-linear, with this camera's
        near and far planes), as PyBullet's ``getCameraImage`` returns it."""
        buffer = np.asarray(buffer, dtype=np.float64)
        return self.near * self.far / (self.far - (self.far - self.near) * buffer)


def _look_rotation(position: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """The camera-to-world rotation (columns: the camera's x right, y up, z back) of a camera at
    ``position`` looking at ``target`` with ``up`` towards the image's top."""
    forward = target - position
    if np.linalg.norm(forward) < 1e-9:
        raise ConfigError(f"sensors.look_at must differ from sensors.position, got {target.tolist()} for both")
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-6 * max(float(np.linalg.norm(up)), 1e-12):
        raise ConfigError(f"sensors.up must not be parallel to the line of sight (look_at - position), got {up.tolist()}")
    right = right / np.linalg.norm(right)
    return np.column_stack([right, np.cross(right, forward), -forward])


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Camera)
    _cameras: list[type[Camera]] = [DepthCamera]
