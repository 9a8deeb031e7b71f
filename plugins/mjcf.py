"""MJCF objects as the common description (URDF), read and compiled by MuJoCo itself.

:func:`mjcf_to_urdf` reads an MJCF file with ``mujoco.MjSpec.from_file`` (its ``<include>``s,
default classes, ``meshdir`` and mesh scales resolved by MuJoCo), compiles it, and writes the
compiled model's kinematic tree as URDF, so that SAPIEN, PyBullet and the planner's
Pinocchio/coal model load what MuJoCo loads:

- every body is a link of its name; the world body is the root link ``worldbody`` (its own
  geoms are the object's static part); a body without joints hangs on its parent by a fixed joint;
- a hinge becomes a revolute joint (``continuous`` where unlimited), a slide a prismatic one,
  with the compiled axis, range (radians or metres), damping and friction loss; a joint's ``ref``
  (MuJoCo's zero) is folded into the joint's origin, so URDF and MuJoCo joint values are equal.
  A link's frame is its body's frame, moved onto the hinge's axis where the body's origin lies
  off it (URDF rotates a link about its own origin): by :func:`link_offset`;
- collision geoms (contype or conaffinity not 0) become ``<box>``, ``<sphere>``, ``<cylinder>``,
  ``<capsule>`` (radius, length of the cylinder part) or, for a mesh, the compiled mesh's convex
  hull as a binary STL file named by its content (MuJoCo collides a mesh as its convex hull);
  visual-only geoms are left out; inertials are MuJoCo's compiled ones.

Angles. MuJoCo reads angles in degrees unless ``<compiler angle="radian">``. Files written to
be merged into another model (robosuite's objects) state no unit and mean the world's radians.
``angle`` decides: ``radian`` or ``degree`` for every file, or ``auto``: the file's own
``<compiler angle>`` (the last that MuJoCo reads, its ``<include>``d files' too), else radians
if there are hinge ranges and every one lies within +-2 pi
(as degrees such a joint would move under 6.3 degrees), else degrees, MuJoCo's default
(:func:`angle_unit`).

Refused with one :class:`~mpl.core.checks.ConfigError` naming the file (and the element):
what MuJoCo rejects (with MuJoCo's message), a ``<mujocoinclude>`` piece (it needs a
``<mujoco>`` file that includes it), free and ball joints, bodies of several joints, and
geoms of other types (plane, ellipsoid, height field, SDF).
"""

from __future__ import annotations

import functools
import hashlib
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from mpl.core.atomic import atomic_path
from mpl.core.checks import ConfigError, choice
from plugins.held_joints import joint_motion
from plugins.held_joints import urdf_origin as _origin
from plugins.mujoco_gl import mujoco  # its OpenGL backend chosen first

#: task.object.angle values.
ANGLE_UNITS = ("auto", "radian", "degree")
#: The root link standing for MuJoCo's world body.
ROOT = "worldbody"
_JOINTS = {int(mujoco.mjtJoint.mjJNT_HINGE): "revolute", int(mujoco.mjtJoint.mjJNT_SLIDE): "prismatic"}
_G = mujoco.mjtGeom
_SHAPES = {int(_G.mjGEOM_BOX): "box", int(_G.mjGEOM_SPHERE): "sphere", int(_G.mjGEOM_CYLINDER): "cylinder",
           int(_G.mjGEOM_CAPSULE): "capsule", int(_G.mjGEOM_MESH): "mesh"}
#: A wrapper that makes Kitchen-style ``<mujocoinclude>`` pieces one loadable file.
WRAPPER_HINT = ('write a <mujoco> file that includes it, e.g. <mujoco><compiler angle="radian" meshdir="..."/>'
                '<include file="..._asset.xml"/><worldbody><body name="object"><include file="THIS FILE"/>'
                '</body></worldbody></mujoco>, and load that')


@dataclass(frozen=True)
class MjcfFile:
    """An MJCF file and the angle unit it is read in (``degree``: MuJoCo's ``compiler.degree``),
    for a simulator that loads it natively (MuJoCo) instead of its URDF conversion; ``held``: the
    joints held rigid and their values (:mod:`plugins.held_joints`)."""

    path: Path
    degree: bool
    held: tuple[tuple[str, float], ...] = ()

    def spec(self, joint: str, friction: float, damping: float) -> mujoco.MjSpec:
        """The file as MuJoCo reads it, ``joint`` with the environment's ``friction`` (as friction
        loss) and ``damping``, the held joints rigid (:func:`hold_spec`); its keyframes and
        actuators dropped (they would number the robot's; the object is moved by contact only).
        A copy of the spec read and prepared once for the files as they are (:func:`_prepared`):
        a world reads it at every reset, and reading and holding took a third of a reset."""
        spec = _prepared(self.path, self.degree, self.held, _scan(self.path)[0]).copy()
        acted = spec.joint(joint)
        acted.damping[0] = damping
        acted.frictionloss = friction
        return spec


@functools.lru_cache(maxsize=8)
def _prepared(path: Path, degree: bool, held: tuple[tuple[str, float], ...], stamp: tuple) -> mujoco.MjSpec:
    """The file read, its bodies named, keyframes and actuators dropped, the held joints rigid;
    kept by the files' paths, times and sizes (``stamp``: an edited file is read again)."""
    spec = mujoco.MjSpec.from_file(str(path))
    spec.compiler.degree = degree
    name_unnamed(spec)
    for element in (*spec.keys, *spec.actuators):
        spec.delete(element)
    hold_spec(spec, dict(held))
    return spec


def hold_spec(spec: mujoco.MjSpec, held: dict[str, float]) -> None:
    """Each joint of ``held`` deleted from ``spec``, its body's pose moved by the joint's motion at
    the value (about or along the compiled joint's axis, through its position, from its ``ref``),
    so the body stands rigid where the joint at that value put it."""
    if not held:
        return
    model = spec.copy().compile()
    for name, value in held.items():
        joint, compiled = spec.joint(name), model.joint(name)
        kind = "prismatic" if int(compiled.type[0]) == int(mujoco.mjtJoint.mjJNT_SLIDE) else "revolute"
        pivot = np.eye(4)
        pivot[:3, 3] = compiled.pos
        motion = joint_motion(kind, compiled.axis, value - float(compiled.qpos0[0]))
        body = joint.parent
        quat = body.quat if body.alt.type == mujoco.mjtOrientation.mjORIENTATION_QUAT else (
            spec.resolve_orientation(spec.compiler.degree, spec.compiler.eulerseq, body.alt))
        pose = _rigid(quat, body.pos) @ pivot @ motion @ np.linalg.inv(pivot)
        body.pos, body.quat = pose[:3, 3], Rotation.from_matrix(pose[:3, :3]).as_quat(scalar_first=True)
        body.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
        spec.delete(joint)


def name_unnamed(spec: mujoco.MjSpec) -> None:
    """Name the spec's unnamed bodies and joints as the conversion names them (:func:`body_name`,
    :func:`joint_name`): the spec's bodies are in the compiled model's order."""
    for index, body in enumerate(spec.bodies[1:], start=1):
        body.name = body.name or f"body{index}"
    for joint in spec.joints:
        joint.name = joint.name or f"{joint.parent.name}_joint"


#: Per kind of asset element, the ``<compiler>`` folder attribute its ``file`` is relative to.
_ASSET_DIRS = {"mesh": "meshdir", "skin": "meshdir", "hfield": "meshdir", "texture": "texturedir"}


def mjcf_assets(path: Path) -> tuple[str, ...]:
    """The files an MJCF file makes MuJoCo read: itself, the files it ``<include>``s (relative to
    its folder, as MuJoCo resolves them) and every asset ``file`` (a mesh, a texture ...), relative
    to the ``<compiler>``'s ``meshdir`` / ``texturedir`` (or ``assetdir``); those that are there.
    The answer is kept while every path it read or looked for is as it was (:func:`_scan`)."""
    return _scan(path)[1]


def _scan(path: Path) -> tuple[tuple[tuple[str, tuple[int, int] | None], ...], tuple[str, ...]]:
    """The state (time and size, None: not there) of every path that finding the MJCF file's
    assets read or looked for, and the assets (:func:`mjcf_assets`): found again only where one
    of those states changed. A world asks at every reset (the states stamp its prepared spec),
    and reading the files again took most of a millisecond."""
    key = path.absolute()
    scan = _SCANS.get(key)
    if scan is None or any(_state(name) != state for name, state in scan[0]):
        scan = _SCANS[key] = _scan_assets(path)
    return scan


#: :func:`_scan`'s answers by file.
_SCANS: dict[Path, tuple[tuple[tuple[str, tuple[int, int] | None], ...], tuple[str, ...]]] = {}


def _state(name: str) -> tuple[int, int] | None:
    """A path's modification time and size, None where there is no file."""
    try:
        st = os.stat(name)
    except OSError:
        return None
    return st.st_mtime_ns, st.st_size


def _scan_assets(path: Path) -> tuple[tuple[tuple[str, tuple[int, int] | None], ...], tuple[str, ...]]:
    folder, looked, elements = path.parent, set[Path](), list[ET.Element]()
    for element in _elements(path, looked):
        elements.append(element)
    compiler = {k: v for e in elements if e.tag == "compiler" for k, v in e.attrib.items()}
    for element in elements:
        if element.tag in _ASSET_DIRS and "file" in element.attrib:
            base = compiler.get(_ASSET_DIRS[element.tag], compiler.get("assetdir", ""))
            looked.add((folder / base / element.attrib["file"]).resolve())
    states = tuple((name, _state(name)) for name in sorted(str(p) for p in looked))
    return states, tuple(name for name, state in states if state is not None)


def _elements(path: Path, looked: set[Path], folder: Path | None = None) -> Iterator[ET.Element]:
    """The elements of an MJCF file in the order MuJoCo reads them: each ``<include>``d file's
    (relative to the first file's ``folder``) where the include stands, each file once (``looked``
    collects the paths tried, there or not); a file that is not there or not XML yields nothing
    (MuJoCo's own loader names it)."""
    folder = path.parent if folder is None else folder
    current = path.resolve()
    if current in looked:
        return
    looked.add(current)
    if not current.is_file():
        return
    try:
        root = ET.parse(current).getroot()
    except ET.ParseError:
        return
    for element in root.iter():
        yield element
        if element.tag == "include" and "file" in element.attrib:
            yield from _elements(folder / element.attrib["file"], looked, folder)


def root_element(path: Path, key: str) -> str:
    """The root element's tag of an XML file; one ConfigError if it is not readable XML."""
    try:
        return ET.parse(path).getroot().tag
    except (ET.ParseError, OSError) as exc:
        raise ConfigError(f"{key}: {str(path)!r} is not a readable URDF or MJCF file ({exc})") from None


def angle_unit(path: Path, spec: mujoco.MjSpec, angle: str) -> str:
    """``radian`` or ``degree``, as ``angle`` says (see the module docstring for ``auto``)."""
    if choice("task.object.angle", angle, ANGLE_UNITS) != "auto":
        return angle
    stated = [c.attrib["angle"] for c in _elements(path, set()) if c.tag == "compiler" and c.get("angle")]
    if stated:
        return stated[-1]
    ranges = [np.asarray(j.range) for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE and np.any(j.range)]
    return "radian" if ranges and all(np.all(np.abs(r) <= 2 * np.pi) for r in ranges) else "degree"


def compile_mjcf(path: Path, angle: str = "auto") -> mujoco.MjModel:
    """The file compiled by MuJoCo in the unit ``angle`` decides; one ConfigError naming the
    file (with MuJoCo's message) if MuJoCo rejects it."""
    return _compiled(path, angle)[0]


def _compiled(path: Path, angle: str) -> tuple[mujoco.MjModel, MjcfFile]:
    source = f"task.object.file {str(path)!r}"
    if root_element(path, "task.object.file") == "mujocoinclude":
        raise ConfigError(f"{source} is a <mujocoinclude> piece, not a model: {WRAPPER_HINT}")
    try:
        spec = mujoco.MjSpec.from_file(str(path))
        spec.compiler.degree = angle_unit(path, spec, angle) == "degree"
        name_unnamed(spec)
        return spec.compile(), MjcfFile(path.resolve(), bool(spec.compiler.degree))
    except ValueError as exc:
        raise ConfigError(f"{source}: MuJoCo rejects it: {str(exc).strip()}") from None


def body_name(model: mujoco.MjModel, body: int) -> str:
    """The body's name (every body is named by :func:`compile_mjcf`), ``worldbody`` for the world."""
    return ROOT if body == 0 else model.body(body).name


def joint_name(model: mujoco.MjModel, joint: int) -> str:
    return model.joint(joint).name


def movable_joints(model: mujoco.MjModel) -> list[str]:
    """The names of the model's hinges and slides."""
    return [joint_name(model, j) for j in range(model.njnt) if int(model.jnt_type[j]) in _JOINTS]


def _rigid(quat, pos) -> np.ndarray:
    out = np.eye(4)
    w, x, y, z = quat
    out[:3, :3] = Rotation.from_quat([x, y, z, w]).as_matrix()
    out[:3, 3] = pos
    return out


def link_offset(model: mujoco.MjModel, body: int) -> np.ndarray:
    """Where the body's link frame lies in its MuJoCo body frame (a translation, 4 x 4): the
    foot of the perpendicular from the body's origin to its hinge's axis (zero for slides,
    fixed bodies and hinges through the origin)."""
    out = np.eye(4)
    joints = [j for j in range(model.njnt) if model.jnt_bodyid[j] == body]
    if joints and int(model.jnt_type[joints[0]]) == int(mujoco.mjtJoint.mjJNT_HINGE):
        p, a = model.jnt_pos[joints[0]], model.jnt_axis[joints[0]]
        out[:3, 3] = p - np.dot(p, a) * a
    return out


def _vec(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _mesh_file(model: mujoco.MjModel, mesh: int, folder: Path) -> Path:
    """The compiled mesh's convex hull (in its geom's frame) as a binary STL named by its content."""
    import trimesh

    start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
    hull = trimesh.Trimesh(model.mesh_vert[start : start + count].astype(float)).convex_hull
    data = hull.export(file_type="stl")
    path = folder / f"{hashlib.sha256(data).hexdigest()[:20]}.stl"
    if not path.exists():
        folder.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            tmp.write_bytes(data)
    return path


def _geometry(model: mujoco.MjModel, geom: int, folder: Path, source: str) -> str:
    kind, size = _SHAPES.get(int(model.geom_type[geom])), model.geom_size[geom]
    if kind == "box":
        return f'<box size="{_vec(2 * size)}"/>'
    if kind == "sphere":
        return f'<sphere radius="{float(size[0])!r}"/>'
    if kind in ("cylinder", "capsule"):
        return f'<{kind} radius="{float(size[0])!r}" length="{2 * float(size[1])!r}"/>'
    if kind == "mesh":
        return f'<mesh filename="{_mesh_file(model, model.geom_dataid[geom], folder)}"/>'
    name = model.geom(geom).name or f"#{geom}"
    raise ConfigError(f"{source}: geom {name!r} of body {body_name(model, model.geom_bodyid[geom])!r} is a "
                      f"{mujoco.mjtGeom(model.geom_type[geom]).name}; collision geoms must be one of "
                      f"{sorted(set(_SHAPES.values()))}")


def _link(model: mujoco.MjModel, body: int, folder: Path, source: str) -> str:
    """The body as a URDF link in its link frame (:func:`link_offset`)."""
    to_link = np.linalg.inv(link_offset(model, body))
    parts = []
    if model.body_mass[body] > 0:
        i = model.body_inertia[body]
        parts.append(f"<inertial>{_origin(to_link @ _rigid(model.body_iquat[body], model.body_ipos[body]))}"
                     f'<mass value="{float(model.body_mass[body])!r}"/><inertia ixx="{float(i[0])!r}" '
                     f'iyy="{float(i[1])!r}" izz="{float(i[2])!r}" ixy="0" ixz="0" iyz="0"/></inertial>')
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == body and (model.geom_contype[g] or model.geom_conaffinity[g]):
            pose = to_link @ _rigid(model.geom_quat[g], model.geom_pos[g])
            parts.append(f"<collision>{_origin(pose)}<geometry>{_geometry(model, g, folder, source)}</geometry></collision>")
    return f'  <link name="{body_name(model, body)}">' + "".join(parts) + "</link>\n"


def _joint(model: mujoco.MjModel, body: int, source: str) -> str:
    """The URDF joint that carries ``body`` from its parent's link frame into its own."""
    parent = model.body_parentid[body]
    joints = [j for j in range(model.njnt) if model.jnt_bodyid[j] == body]
    name = body_name(model, body)
    if len(joints) > 1:
        raise ConfigError(f"{source}: body {name!r} has {len(joints)} joints "
                          f"{[joint_name(model, j) for j in joints]}; a converted body may have one")
    frame = np.linalg.inv(link_offset(model, parent)) @ _rigid(model.body_quat[body], model.body_pos[body])
    head = f'<parent link="{body_name(model, parent)}"/><child link="{name}"/>'
    if not joints:
        return f'  <joint name="{name}_fixed" type="fixed">{head}{_origin(frame @ link_offset(model, body))}</joint>\n'
    j = joints[0]
    kind = _JOINTS.get(int(model.jnt_type[j]))
    if kind is None:
        raise ConfigError(f"{source}: joint {joint_name(model, j)!r} of body {name!r} is a "
                          f"{mujoco.mjtJoint(model.jnt_type[j]).name}; an object's joints must be hinges or slides "
                          f"(its root stands fixed at the task's pose)")
    axis, ref = model.jnt_axis[j], float(model.qpos0[model.jnt_qposadr[j]])
    zero = joint_motion(kind, axis, -ref)  # MuJoCo's joint value 0 is `ref` before the body's own pose
    limit, dof = "", model.jnt_dofadr[j]
    if model.jnt_limited[j]:
        low, high = model.jnt_range[j]
        limit = f'<limit lower="{float(low)!r}" upper="{float(high)!r}" effort="0" velocity="0"/>'
    elif kind == "revolute":
        kind = "continuous"
    return (f'  <joint name="{joint_name(model, j)}" type="{kind}">{head}{_origin(frame @ link_offset(model, body) @ zero)}'
            f'<axis xyz="{_vec(axis)}"/>{limit}<dynamics damping="{float(model.dof_damping[dof])!r}" '
            f'friction="{float(model.dof_frictionloss[dof])!r}"/></joint>\n')


def model_to_urdf(model: mujoco.MjModel, name: str, folder: Path, source: str) -> str:
    """The compiled ``model`` as URDF text (see the module docstring); meshes written to ``folder``."""
    if not movable_joints(model):
        raise ConfigError(f"{source}: no movable joint (hinge or slide); an articulated object needs one to act on")
    body = "".join(_link(model, b, folder, source) for b in range(model.nbody))
    joints = "".join(_joint(model, b, source) for b in range(1, model.nbody))
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}{joints}</robot>\n'


def mjcf_to_urdf(path: Path, angle: str = "auto", joint: str | None = None) -> tuple[str, MjcfFile]:
    """The MJCF file as URDF text (see the module docstring), and the file as MuJoCo loads it
    natively; ``joint``, if given, must be one of its hinges or slides (one ConfigError listing
    them otherwise)."""
    from plugins.articulated import cache_dir

    source = f"task.object.file {str(path)!r}"
    model, native = _compiled(path, angle)
    movable = movable_joints(model)
    if joint is not None and movable and joint not in movable:
        raise ConfigError(f"task.object.joint: no movable joint {joint!r} in {source}; its movable joints: {movable}")
    return model_to_urdf(model, _model_name(path), cache_dir() / "mjcf_meshes", source), native


def _model_name(path: Path) -> str:
    """The ``<mujoco model>`` name made an identifier (the file's stem where there is none)."""
    model = ET.parse(path).getroot().get("model", "") or path.stem
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in model)
