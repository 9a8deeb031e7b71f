"""An object's joints other than the acted one: held rigid at a value, or passive.

``task.object.hold`` ({joint name: value}, radians or metres) and ``task.object.passive`` (a list
of joint names) decide, for every movable joint of a user's object but the acted one:

- a **passive** joint keeps its own dynamics (its URDF damping and friction, MuJoCo's too for an
  MJCF file read natively) and starts at its *rest value*, :func:`rest_value`;
- every other one is **held**: at its ``hold`` value, else at its rest value. A held joint is
  made rigid at that value in the one description every consumer loads (:func:`hold_urdf`: the
  URDF joint becomes ``fixed`` with its value folded into its origin), so SAPIEN, PyBullet, MuJoCo
  and the planner's Pinocchio/coal model hold it exactly, with no controller to drift; an MJCF
  file read natively by MuJoCo is changed alike (:meth:`plugins.mjcf.MjcfFile.spec`).

The rest value is 0 clipped into the joint's limits: the joint's zero where the limits hold it,
else the limit nearest it (for objects whose every joint is 0 when closed, its closed limit).
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from mpl.core.checks import ConfigError, number

#: URDF joint types that move (a continuous joint is an unlimited revolute one).
MOVABLE = ("revolute", "continuous", "prismatic")


def joint_limits(joint: ET.Element) -> tuple[float, float]:
    """A URDF joint's limits, +-inf where it has none (continuous, or no ``<limit>``)."""
    limit = joint.find("limit")
    if joint.get("type") == "continuous" or limit is None:
        return -math.inf, math.inf
    return float(limit.get("lower", 0.0)), float(limit.get("upper", 0.0))


def rest_value(lower: float, upper: float) -> float:
    """0 clipped into [lower, upper] (see the module docstring)."""
    return float(min(max(0.0, lower), upper))


def movable_joints(root: ET.Element) -> dict[str, ET.Element]:
    """The URDF's movable joints by name."""
    return {j.get("name", ""): j for j in root.findall("joint") if j.get("type") in MOVABLE}


def held_values(spec: Mapping, root: ET.Element, acted: str, source: str) -> dict[str, float]:
    """``task.object.hold`` and ``task.object.passive`` checked against the URDF ``root``: the value
    of every held joint (every movable joint but ``acted`` and the passive ones); one ConfigError
    naming the key for an unknown joint, the acted one, a value outside the joint's limits or not
    a finite number, or a joint both held and passive."""
    hold, passive = spec.get("hold") or {}, spec.get("passive") or []
    if not isinstance(hold, Mapping):
        raise ConfigError(f"task.object.hold must map joint names to values (radians or metres), got {hold!r}")
    if isinstance(passive, str) or not isinstance(passive, Sequence):
        raise ConfigError(f"task.object.passive must be a list of joint names, got {passive!r}")
    movable = movable_joints(root)
    others = sorted(set(movable) - {acted})
    for key, names in (("hold", list(hold)), ("passive", list(passive))):
        for name in names:
            if name == acted:
                raise ConfigError(f"task.object.{key}: {name!r} is the acted joint (task.object.joint), which the "
                                  f"robot drives; the others in {source}: {others}")
            if name not in movable:
                raise ConfigError(f"task.object.{key}: no movable joint {name!r} in {source}; its other movable "
                                  f"joints: {others}")
    both = sorted(set(hold) & set(passive))
    if both:
        raise ConfigError(f"task.object.hold and task.object.passive both name {both}; a joint is held or passive")
    values = {}
    for name in others:
        if name in passive:
            continue
        lower, upper = joint_limits(movable[name])
        given = hold.get(name)
        values[name] = rest_value(lower, upper) if given is None else number(
            f"task.object.hold.{name}", given, None if math.isinf(lower) else lower, None if math.isinf(upper) else upper)
    return values


def joint_motion(kind: str, axis: np.ndarray, value: float) -> np.ndarray:
    """The 4 x 4 motion of a joint of URDF type ``kind`` about (along) the unit ``axis`` at ``value``."""
    motion = np.eye(4)
    if kind == "prismatic":
        motion[:3, 3] = value * axis
    else:
        motion[:3, :3] = Rotation.from_rotvec(value * axis).as_matrix()
    return motion


def _origin_matrix(joint: ET.Element) -> np.ndarray:
    origin = joint.find("origin")
    xyz, rpy = ("0 0 0", "0 0 0") if origin is None else (origin.get("xyz", "0 0 0"), origin.get("rpy", "0 0 0"))
    out = np.eye(4)
    out[:3, :3] = Rotation.from_euler("xyz", [float(v) for v in rpy.split()]).as_matrix()  # URDF rpy: fixed axes
    out[:3, 3] = [float(v) for v in xyz.split()]
    return out


def _axis(joint: ET.Element) -> np.ndarray:
    axis = joint.find("axis")
    vector = np.array([float(v) for v in ("1 0 0" if axis is None else axis.get("xyz", "1 0 0")).split()])
    return vector / np.linalg.norm(vector)


def hold_urdf(root: ET.Element, held: Mapping[str, float]) -> ET.Element:
    """A copy of the URDF ``root`` with each joint of ``held`` fixed at its value: its type
    ``fixed``, its origin its old origin moved by the joint's motion at the value; the rest as it was."""
    root = ET.fromstring(ET.tostring(root))
    for joint in root.findall("joint"):
        name = joint.get("name", "")
        if name not in held:
            continue
        pose = _origin_matrix(joint) @ joint_motion(joint.get("type", ""), _axis(joint), held[name])
        for child in list(joint):
            if child.tag not in ("parent", "child"):
                joint.remove(child)
        joint.insert(0, ET.fromstring(urdf_origin(pose)))
        joint.set("type", "fixed")
    return root


def urdf_origin(transform: np.ndarray) -> str:
    """A 4 x 4 rigid transform as a URDF ``<origin>`` element (floats that round-trip)."""
    with warnings.catch_warnings():  # at a gimbal lock scipy sets yaw to 0: still the same rotation
        warnings.simplefilter("ignore", UserWarning)
        rpy = Rotation.from_matrix(transform[:3, :3]).as_euler("xyz")  # URDF rpy: fixed axes x, y, z
    return f'<origin xyz="{_vec(transform[:3, 3])}" rpy="{_vec(rpy)}"/>'


def _vec(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def rest_positions(root: ET.Element, acted: str) -> dict[str, float]:
    """Where the URDF ``root``'s movable joints but ``acted`` (its passive ones, the held ones being
    fixed) start: their rest values."""
    return {name: rest_value(*joint_limits(joint)) for name, joint in movable_joints(root).items()
            if name != acted}
