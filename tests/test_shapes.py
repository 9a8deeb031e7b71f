"""Every collision shape real objects use (box, cylinder, sphere, capsule, STL and OBJ meshes,
convex or not) loads alike in every simulator and in the planner's collision model: the loaded
shape's world-space bounding box is the file's, within 1 mm. Non-convex meshes become cached
convex pieces; broken meshes get one clear error."""

import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import coal
import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from mpl.core.checks import ConfigError
from plugins import shapes
from plugins.articulated import rot_z
from plugins.cabinet import CabinetDoorTask
from tests.conftest import SIMULATORS, compose_config, follow_true_pose_plan

FIXTURES = Path(__file__).parent / "fixtures"
FIXTURE = FIXTURES / "shapes_cabinet.urdf"
NAME = "shaped_cabinet"
TOLERANCE = 1e-3  # m
#: The fixture's collision elements: (link, index among the link's <collision>s, what it is).
ELEMENTS = [("carcass", 0, "box"), ("carcass", 1, "obj wedge"), ("leaf", 0, "box"), ("leaf", 1, "cylinder"),
            ("leaf", 2, "capsule"), ("leaf", 3, "sphere"), ("leaf", 4, "non-convex stl")]


def _rigid(rotation: np.ndarray, translation) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rotation, translation
    return out


def _quat_pose(pose: np.ndarray) -> np.ndarray:
    """A (position, quaternion w-x-y-z) pose as a 4 x 4 transform."""
    w, x, y, z = pose[3:]
    return _rigid(Rotation.from_quat([x, y, z, w]).as_matrix(), pose[:3])


def _bbox(points: np.ndarray) -> np.ndarray:
    return np.stack([points.min(axis=0), points.max(axis=0)])


def _apply(transform: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ transform[:3, :3].T + transform[:3, 3]


def _link_poses(task) -> dict[str, np.ndarray]:
    """The fixture's link poses in the world, by hand: the root at the task's pose (uncertainty 0:
    the truth), the leaf on its hinge (origin (0, -0.16, 0.30), axis -z) at the initial angle."""
    pose = task.estimate.pose
    root = _rigid(rot_z(pose.yaw), pose.position)
    angle = float(task.initial_object_joints[0])
    return {"carcass": root, "leaf": root @ _rigid(rot_z(-angle), [0.0, -0.16, 0.30])}


def _files_box(element: ET.Element, link_pose: np.ndarray) -> np.ndarray:
    """The world bounding box of one ``<collision>`` as the file states it."""
    origin = element.find("origin")
    rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
    xyz = [float(v) for v in origin.get("xyz").split()]
    world = link_pose @ _rigid(Rotation.from_euler("xyz", rpy).as_matrix(), xyz)  # URDF rpy: fixed axes x, y, z
    shape = element.find("geometry")[0]
    if shape.tag == "box":
        half = np.array([float(v) for v in shape.get("size").split()]) / 2
        corners = np.array(np.meshgrid(*[[-h, h] for h in half])).reshape(3, -1).T
        return _bbox(_apply(world, corners))
    if shape.tag == "mesh":
        mesh = trimesh.load(FIXTURE.parent / shape.get("filename"), force="mesh")
        return _bbox(_apply(world, np.asarray(mesh.vertices)))
    radius = float(shape.get("radius"))
    axis = np.abs(world[:3, 2])
    half_length = float(shape.get("length", 0.0)) / 2
    round_part = radius * np.sqrt(np.clip(1 - axis**2, 0, None)) if shape.tag == "cylinder" else radius
    half = half_length * axis + round_part
    return np.stack([world[:3, 3] - half, world[:3, 3] + half])


def _files_boxes(task) -> dict[tuple[str, int], np.ndarray]:
    poses = _link_poses(task)
    return {(link.get("name"), i): _files_box(c, poses[link.get("name")])
            for link in ET.parse(FIXTURE).getroot().findall("link") for i, c in enumerate(link.findall("collision"))}


def _simulated_boxes(sim) -> dict[str, list[np.ndarray]]:
    """Every object shape the simulator loaded, as world bounding boxes by link (read from the
    engine by the world's ``shapes()`` and ``body_poses()``)."""
    poses = sim.body_poses()
    out: dict[str, list[np.ndarray]] = {}
    for s in sim.shapes():
        if not s.body.startswith(f"{NAME}/"):
            continue
        if s.half_size is not None:
            points = np.array(np.meshgrid(*[[-h, h] for h in s.half_size])).reshape(3, -1).T
        else:
            points = s.vertices
        world = _quat_pose(poses[s.body]) @ _quat_pose(s.local_pose)
        out.setdefault(s.body.split("/", 1)[1], []).append(_bbox(_apply(world, points)))
    return out


def _coal_boxes(components) -> dict[str, list[np.ndarray]]:
    """The planner's collision objects of the object, as coal's own world AABBs by link."""
    collision, task = components.planner.collision, components.task
    placements = collision.world_placements(task.estimate, float(task.initial_object_joints[0]))
    out: dict[str, list[np.ndarray]] = {}
    for g, m in zip(collision.object.geom.geometryObjects, placements):
        obj = coal.CollisionObject(g.geometry, coal.Transform3s(m.rotation, m.translation))
        obj.computeAABB()
        box = obj.getAABB()
        link = collision.object.model.frames[g.parentFrame].name
        out.setdefault(link, []).append(np.stack([np.asarray(box.min_), np.asarray(box.max_)]))
    return out


@pytest.fixture(scope="module")
def built():
    """Per simulator, built once: the components, and its world reset to environment 4."""
    from mpl.jobs.components import build_components

    worlds = {}

    def get(simulator: str):
        if simulator not in worlds:
            c = build_components(compose_config(f"simulator={simulator}", f"task.object.urdf={FIXTURE}",
                                                "task.object.joint=hinge", "task.uncertainty=0"))
            c.simulator.reset(4)
            worlds[simulator] = c
        return worlds[simulator]

    return get


@pytest.fixture(scope="module")
def loaded(built):
    """Per consumer (a simulator, or ``coal``: the planner's model), found once at the start of
    environment 4: the loaded object shapes' world boxes by link, the file's boxes by element,
    and how many shapes the prepared URDF has."""
    found = {}

    def get(consumer: str):
        if consumer not in found:
            c = built("sapien" if consumer == "coal" else consumer)
            prepared = ET.fromstring(c.simulator.env.object.text())
            boxes = _coal_boxes(c) if consumer == "coal" else _simulated_boxes(c.simulator)
            found[consumer] = boxes, _files_boxes(c.task), len(prepared.findall("link/collision"))
        return found[consumer]

    return get


@pytest.mark.parametrize("link,index,kind", ELEMENTS, ids=[e[2] for e in ELEMENTS])
@pytest.mark.parametrize("consumer", [*SIMULATORS, "coal"])
def test_a_loaded_shapes_bounding_box_is_the_files(loaded, consumer, link, index, kind):
    boxes, files, count = loaded(consumer)
    assert sum(len(b) for b in boxes.values()) == count  # every prepared shape loaded, no other
    expected = files[(link, index)]
    # The loaded shapes of this element: those inside its box (the fixture's shapes are apart).
    inside = [b for b in boxes[link] if np.all(b[0] >= expected[0] - TOLERANCE) and np.all(b[1] <= expected[1] + TOLERANCE)]
    assert inside, f"no loaded shape of {link} lies in {expected.tolist()}"
    union = np.stack([np.min([b[0] for b in inside], axis=0), np.max([b[1] for b in inside], axis=0)])
    assert np.abs(union - expected).max() < TOLERANCE, (union.tolist(), expected.tolist())
    if kind == "non-convex stl":
        assert len(inside) > 1  # decomposed into convex pieces
    else:
        assert len(inside) == 1


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_plan_for_the_true_pose_closes_a_door_carrying_every_shape(built, loaded, simulator):
    loaded(simulator)  # the shapes at the start, before this test moves the door
    c = built(simulator)
    sim, planner, task = c.simulator, c.planner, c.task
    sim.reset(4)
    assert follow_true_pose_plan(sim, planner, task) < task.success_threshold


def test_the_fixtures_u_handle_is_decomposed_into_convex_pieces_of_its_volume():
    mesh = trimesh.load(FIXTURES / "meshes" / "u_handle.stl")
    assert mesh.is_watertight and mesh.volume < 0.6 * mesh.convex_hull.volume  # not convex
    pieces = shapes.convex_pieces(FIXTURES / "meshes" / "u_handle.stl", np.ones(3), "test", "u")
    meshes = [trimesh.load(p) for p in pieces]
    assert len(meshes) > 1
    assert all(np.isclose(m.volume, m.convex_hull.volume) for m in meshes)
    assert sum(m.volume for m in meshes) == pytest.approx(mesh.volume, rel=0.05)


def test_convex_pieces_are_cached_by_content_and_an_untrusted_entry_is_a_miss(tmp_path, monkeypatch):
    import coacd

    calls = []
    run = coacd.run_coacd
    monkeypatch.setattr(coacd, "run_coacd", lambda *a, **k: calls.append(1) or run(*a, **k))
    monkeypatch.setattr(shapes, "mesh_cache_dir", lambda: tmp_path / "cache")
    root = ET.parse(FIXTURE).getroot()

    def mesh_files() -> list[str]:
        prepared = shapes.prepare_collisions(root, FIXTURE.parent, "test")
        return [m.get("filename") for m in prepared.findall("link/collision/geometry/mesh")]

    first = mesh_files()
    assert len(calls) == 1 and len(first) > 2  # the U handle decomposed, the convex wedge not
    assert mesh_files() == first and len(calls) == 1  # a second run reads the pieces
    Path(first[-1]).write_bytes(b"broken")
    assert mesh_files() == first and len(calls) == 2  # a piece that is not what was written: recomputed
    changed = tmp_path / "u_handle.stl"
    bigger = trimesh.load(FIXTURES / "meshes" / "u_handle.stl")
    bigger.apply_scale(1.1)
    bigger.export(changed)
    shapes.convex_pieces(changed, np.ones(3), "test", "u")
    assert len(calls) == 3  # other content, another entry


def test_a_package_uri_resolves_against_a_folder_of_that_name(tmp_path):
    package = tmp_path / "my_cabinet"
    shutil.copytree(FIXTURES / "meshes", package / "meshes")
    (package / "urdf").mkdir()
    text = FIXTURE.read_text().replace('filename="meshes/', 'filename="package://my_cabinet/meshes/')
    prepared = shapes.prepare_collisions(ET.fromstring(text), package / "urdf", "test")
    assert len(prepared.findall("link/collision/geometry/mesh")) > 2
    with pytest.raises(ConfigError, match="link 'carcass' <collision> #1: mesh 'package://other/meshes/wedge.obj': "
                                          "package 'other' not found"):
        shapes.prepare_collisions(ET.fromstring(text.replace("my_cabinet", "other")), package / "urdf", "test")


def _task(urdf: Path) -> CabinetDoorTask:
    return CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05,
                           object={"urdf": str(urdf), "joint": "hinge"})


def _flat_stl(folder: Path) -> str:
    trimesh.Trimesh([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0]], [[0, 1, 2], [1, 3, 2]]).export(folder / "flat.stl")
    return "flat.stl"


def _text_stl(folder: Path) -> str:
    (folder / "text.stl").write_text("no mesh here")
    return "text.stl"


@pytest.mark.parametrize("make,message", [
    (lambda folder: "gone.stl", r"link 'leaf' <collision> #4: mesh file '.*gone.stl' does not exist"),
    (_flat_stl, r"link 'leaf' <collision> #4: mesh file '.*flat.stl' has no volume"),
    (_text_stl, r"link 'leaf' <collision> #4: mesh file '.*text.stl' (is not a readable mesh|holds no triangles)"),
], ids=["missing", "no volume", "unreadable"])
def test_a_broken_mesh_gets_one_error_naming_the_file_and_the_element(tmp_path, make, message):
    shutil.copytree(FIXTURES / "meshes", tmp_path / "meshes")
    path = tmp_path / "object.urdf"
    path.write_text(FIXTURE.read_text().replace("meshes/u_handle.stl", f"meshes/{make(tmp_path / 'meshes')}"))
    with pytest.raises(ConfigError, match=message):
        _task(path)


def test_an_unknown_shape_or_a_bad_scale_is_refused(tmp_path):
    shutil.copytree(FIXTURES / "meshes", tmp_path / "meshes")
    path = tmp_path / "object.urdf"
    path.write_text(FIXTURE.read_text().replace('<sphere radius="0.02"/>', '<cone radius="0.02"/>'))
    with pytest.raises(ConfigError, match=r"link 'leaf' <collision> #3 has collision geometry \['cone'\]; expected one of "
                                          r"\['box', 'cylinder', 'sphere', 'capsule', 'mesh'\]"):
        _task(path)
    path.write_text(FIXTURE.read_text().replace('scale="1 1 1"', 'scale="1 0"'))
    with pytest.raises(ConfigError, match=r"link 'leaf' <collision> #4: <mesh scale> must be three positive numbers"):
        _task(path)
