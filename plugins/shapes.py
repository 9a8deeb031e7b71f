"""Collision shapes of a URDF object, made loadable alike by every simulator and the planner.

Accepted in ``<collision><geometry>``: ``<box>``, ``<cylinder>``, ``<sphere>``, ``<capsule radius
length>`` (the common URDF extension: ``length`` is the cylinder part, along the shape's z, as
PyBullet, SAPIEN and MuJoCo read it) and ``<mesh filename [scale]>`` (STL, OBJ or any format
trimesh reads; a relative path is resolved against the URDF's folder, ``package://NAME/...``
against a folder ``NAME`` found beside or above the URDF or on ``ROS_PACKAGE_PATH``).

Every simulator collides a mesh as its convex hull. So :func:`prepare_collisions` replaces each
mesh by convex pieces, binary STL files (PyBullet reads no ASCII STL) of the mesh's convex hull
where the mesh is convex (its volume within :data:`CONVEX_TOLERANCE` of its hull's), else of
CoACD's convex decomposition. The pieces are cached by the mesh file's content (with its scale,
the decomposition's parameters and the libraries' versions, :func:`_key`): a second run reads
them, it does not decompose again. A mesh that is missing, unreadable or has no volume gets
one :class:`~mpl.core.checks.ConfigError` naming the file and the element.

For recordings, :func:`tessellate` turns a cylinder, sphere or capsule into a triangle mesh
whose bounding box is the shape's.
"""

from __future__ import annotations

import hashlib
import json
import os
import xml.etree.ElementTree as ET
from importlib.metadata import version
from pathlib import Path

import numpy as np

from mpl.core.atomic import atomic_path
from mpl.core.checks import ConfigError

#: Collision geometry every consumer loads (meshes after :func:`prepare_collisions`).
SHAPES = ("box", "cylinder", "sphere", "capsule", "mesh")
#: A mesh whose volume is within this fraction of its convex hull's is taken as its hull.
CONVEX_TOLERANCE = 0.01
#: Below this volume (m^3) a mesh's hull is flat: not a solid.
MIN_VOLUME = 1e-9
#: CoACD's settings (its defaults, a fixed seed): part of the cache key.
COACD = {"threshold": 0.05, "preprocess_mode": "auto", "resolution": 2000, "seed": 0}
#: Bumped when the way pieces are made changes (then older cache entries are misses).
_FORMAT = 1


def mesh_cache_dir() -> Path:
    """Where convex pieces are kept (beside the generated URDFs of :mod:`plugins.articulated`)."""
    from plugins.articulated import cache_dir

    return cache_dir() / "meshes"


def _element(link: str, index: int) -> str:
    return f"link {link!r} <collision> #{index}"


def resolve_mesh(filename: str, folder: Path, source: str, where: str) -> Path:
    """The file a URDF ``<mesh filename>`` names; one ConfigError if there is none."""
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://"):].partition("/")
        roots = [a / package for a in (folder, *folder.parents)] + [a for a in folder.parents if a.name == package]
        roots += [Path(p) / package for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        found = next((r / rest for r in roots if (r / rest).is_file()), None)
        if found is None:
            raise ConfigError(f"{source}: {where}: mesh {filename!r}: package {package!r} not found beside or above "
                              f"{str(folder)!r} nor on ROS_PACKAGE_PATH")
        return found
    path = Path(filename).expanduser()
    path = path if path.is_absolute() else folder / path
    if not path.is_file():
        raise ConfigError(f"{source}: {where}: mesh file {str(path)!r} does not exist")
    return path


def _scale(mesh: ET.Element, source: str, where: str) -> np.ndarray:
    try:
        scale = np.array([float(v) for v in mesh.get("scale", "1 1 1").split()])
    except ValueError:
        scale = np.array([])
    if scale.shape != (3,) or not np.all(scale > 0):
        raise ConfigError(f"{source}: {where}: <mesh scale> must be three positive numbers, got {mesh.get('scale')!r}")
    return scale


def _key(path: Path, scale: np.ndarray) -> str:
    """Everything that decides a mesh's pieces: its bytes, its scale, how they are made."""
    recipe = {"scale": scale.tolist(), "coacd": COACD, "tolerance": CONVEX_TOLERANCE, "format": _FORMAT,
              "versions": [version("coacd"), version("trimesh")]}
    digest = hashlib.sha256(path.read_bytes())
    digest.update(json.dumps(recipe, sort_keys=True).encode())
    return digest.hexdigest()[:24]


def _cached(index: Path) -> list[Path] | None:
    """The pieces an index lists, if each is there with its recorded content (else a miss)."""
    try:
        entries = json.loads(index.read_text())
        pieces = [(index.parent / e["file"], e["sha256"]) for e in entries]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    ok = all(p.is_file() and hashlib.sha256(p.read_bytes()).hexdigest() == h for p, h in pieces)
    return [p for p, _ in pieces] if ok and pieces else None


def convex_pieces(path: Path, scale: np.ndarray, source: str, where: str) -> list[Path]:
    """The mesh file's convex pieces as binary STL files, from the cache or made now (see the module docstring)."""
    folder = mesh_cache_dir()
    key = _key(path, scale)
    index = folder / f"{key}.json"
    pieces = _cached(index)
    if pieces is not None:
        return pieces
    folder.mkdir(parents=True, exist_ok=True)
    entries = []
    for i, piece in enumerate(_decompose(path, scale, source, where)):
        target = folder / f"{key}_{i}.stl"
        data = piece.export(file_type="stl")  # binary STL
        with atomic_path(target) as tmp:
            tmp.write_bytes(data)
        entries.append({"file": target.name, "sha256": hashlib.sha256(data).hexdigest()})
    with atomic_path(index) as tmp:  # written last: an index names only whole pieces
        tmp.write_text(json.dumps(entries))
    return [folder / e["file"] for e in entries]


def _decompose(path: Path, scale: np.ndarray, source: str, where: str) -> list:
    """The mesh's convex hull if it is convex, else CoACD's pieces (each a convex hull)."""
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # noqa: BLE001 - any reader failure is the file's fault
        raise ConfigError(f"{source}: {where}: mesh file {str(path)!r} is not a readable mesh ({exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ConfigError(f"{source}: {where}: mesh file {str(path)!r} holds no triangles")
    mesh.apply_scale(scale)
    try:
        with np.errstate(invalid="ignore", divide="ignore"):  # a flat hull's centre of mass: 0 / 0
            hull = mesh.convex_hull
            volume = float(hull.volume)
    except Exception:  # noqa: BLE001 - qhull fails on flat or degenerate point sets
        volume = 0.0
    if volume < MIN_VOLUME:
        raise ConfigError(f"{source}: {where}: mesh file {str(path)!r} has no volume (its convex hull holds "
                          f"{volume:.3g} m^3): a collision shape must be a solid")
    if mesh.is_watertight and abs(mesh.volume) >= (1 - CONVEX_TOLERANCE) * volume:
        return [hull]
    import coacd

    coacd.set_log_level("error")
    parts = coacd.run_coacd(coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)), **COACD)
    return [trimesh.Trimesh(v, f).convex_hull for v, f in parts]


def prepare_collisions(root: ET.Element, folder: Path, source: str) -> ET.Element:
    """A copy of the URDF ``root`` that every consumer loads alike: its collision shapes checked
    (one of :data:`SHAPES`) and each ``<mesh>`` collision replaced by one ``<collision>`` per
    convex piece (same origin, an absolute path, no scale); one ConfigError otherwise."""
    root = ET.fromstring(ET.tostring(root))
    for link in root.findall("link"):
        name = link.get("name", "")
        for i, collision in enumerate(list(link.findall("collision"))):
            where = _element(name, i)
            geometry = collision.find("geometry")
            found = [] if geometry is None else list(geometry)
            if len(found) != 1 or found[0].tag not in SHAPES:
                raise ConfigError(f"{source}: {where} has collision geometry {[s.tag for s in found]}; "
                                  f"expected one of {list(SHAPES)}")
            if found[0].tag == "mesh":
                _replace_mesh(link, collision, found[0], folder, source, where)
    return root


def _replace_mesh(link: ET.Element, collision: ET.Element, mesh: ET.Element, folder: Path, source: str, where: str) -> None:
    path = resolve_mesh(mesh.get("filename", ""), folder, source, where)
    pieces = convex_pieces(path, _scale(mesh, source, where), source, where)
    position = list(link).index(collision)
    link.remove(collision)
    for k, piece in enumerate(pieces):
        copy = ET.fromstring(ET.tostring(collision))
        if collision.get("name"):
            copy.set("name", f"{collision.get('name')}_{k}")
        shape = copy.find("geometry/mesh")
        assert shape is not None  # the copy of a <collision> whose geometry is a <mesh>
        shape.attrib.clear()
        shape.set("filename", str(piece))
        link.insert(position + k, copy)


def capsules(root: ET.Element) -> list[tuple[str, np.ndarray, float, float]]:
    """Every ``<capsule>`` collision: (link, 4 x 4 origin in the link frame, radius, length)."""
    out = []
    for link in root.findall("link"):
        for collision in link.findall("collision"):
            capsule = collision.find("geometry/capsule")
            if capsule is not None:
                out.append((link.attrib["name"], origin_matrix(collision.find("origin")),
                            float(capsule.attrib["radius"]), float(capsule.attrib["length"])))
    return out


def origin_matrix(origin: ET.Element | None) -> np.ndarray:
    """A URDF ``<origin xyz rpy>`` as a 4 x 4 transform (rpy: fixed-axis roll, pitch, yaw)."""
    out = np.eye(4)
    if origin is None:
        return out
    roll, pitch, yaw = (float(v) for v in origin.get("rpy", "0 0 0").split())
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    out[:3, :3] = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                            [-sp, cp * sr, cp * cr]])
    out[:3, 3] = [float(v) for v in origin.get("xyz", "0 0 0").split()]
    return out


def without_capsules(text: str) -> str:
    """The URDF text without its ``<capsule>`` collisions (Pinocchio's parser drops every
    collision of a link that has one; :func:`capsules` lists them to be added apart)."""
    root = ET.fromstring(text)
    for link in root.findall("link"):
        for collision in link.findall("collision"):
            if collision.find("geometry/capsule") is not None:
                link.remove(collision)
    return ET.tostring(root, encoding="unicode")


def tessellate(kind: str, radius: float, half_length: float = 0.0, axis: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """A ``cylinder``, ``capsule`` (``half_length`` of its cylinder part) or ``sphere`` as
    (vertices, triangles) about its centre, along ``axis``; its bounding box is the shape's
    (the circles are sampled at multiples of 90 degrees among others)."""
    import trimesh

    if kind == "cylinder":
        mesh = trimesh.creation.cylinder(radius=radius, height=2 * half_length, sections=32)
    elif kind in ("capsule", "sphere"):
        mesh = trimesh.creation.capsule(height=2 * half_length if kind == "capsule" else 0.0, radius=radius, count=[16, 16])
    else:
        raise ValueError(f"no tessellation of a {kind!r}")
    vertices = np.asarray(mesh.vertices, dtype=float)
    vertices = np.roll(vertices, axis - 2, axis=1)  # a cyclic permutation of the axes: a rotation
    return vertices, np.asarray(mesh.faces)
