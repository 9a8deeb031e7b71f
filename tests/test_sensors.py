"""The depth camera (``sensors=depth``): its config, its refusal where nothing renders, MuJoCo's
depth images, and recordings of them. Tests that render skip, with the reason, where MuJoCo finds
no EGL device."""

import csv
import os
import subprocess

import numpy as np
import pytest
from hydra.utils import instantiate

from mpl.core.checks import ConfigError
from mpl.jobs.components import build_components
from mpl.jobs.store import episode_key, plan_key_base
from plugins.mujoco_world.world import rendering_error
from plugins.sensors import DepthCamera
from tests.conftest import compose_config, run_py
from tests.test_recording import QUIET, RERUN, entities

EGL_ERROR = rendering_error()
needs_egl = pytest.mark.skipif(EGL_ERROR is not None, reason=f"MuJoCo cannot render here: {EGL_ERROR}")

CAMERA = dict(width=32, height=24, position=[0.3, 0.6, 1.7], look_at=[0.45, -0.3, 0.45], up=[0, 0, 1], fov_y=60.0,
              near=0.05, far=3.0)


def project(camera: DepthCamera, point: np.ndarray) -> tuple[int, int, float]:
    """The pixel (row, column) where a world point appears, and its depth along the optical axis."""
    x, y, z = camera.rotation.T @ (np.asarray(point) - camera.position)
    f = camera.focal_length
    return int(camera.height / 2 - f * y / -z), int(camera.width / 2 + f * x / -z), float(-z)


def back_project(camera: DepthCamera, depth: np.ndarray) -> np.ndarray:
    """The world point each pixel sees ((height, width, 3)), from its depth along the optical axis."""
    rows, cols = np.indices(depth.shape) + 0.5
    f = camera.focal_length
    local = np.stack([(cols - camera.width / 2) / f * depth, -(rows - camera.height / 2) / f * depth, -depth], axis=-1)
    return local @ camera.rotation.T + camera.position


def test_the_yaml_composes_into_a_camera_looking_at_its_target():
    cfg = compose_config("sensors=depth")
    camera = instantiate(cfg.sensors, _convert_="all")
    assert isinstance(camera, DepthCamera) and (camera.width, camera.height) == (cfg.sensors.width, cfg.sensors.height)
    assert np.allclose(camera.rotation.T @ camera.rotation, np.eye(3)) and np.isclose(np.linalg.det(camera.rotation), 1)
    row, col, depth = project(camera, camera.look_at)
    assert (row, col) == (camera.height // 2, camera.width // 2)
    assert np.isclose(depth, np.linalg.norm(camera.look_at - camera.position))
    assert camera.rotation[2, 1] > 0  # the image's top is up
    assert compose_config().get("sensors") is None  # off by default


@pytest.mark.parametrize("key,value,message", [
    ("width", 0, "sensors.width must be an integer in [1, 4096], got 0"),
    ("fov_y", 180, "sensors.fov_y must be a finite number in (0, 180), got 180"),
    ("near", 0, "sensors.near must be a finite number > 0, got 0"),
    ("far", 0.01, "sensors.far must be a finite number > 0.05, got 0.01"),
    ("position", [0, 1], "sensors.position must be a list of 3 finite numbers, got [0, 1]"),
    ("look_at", [0.3, 0.6, 1.7], "sensors.look_at must differ from sensors.position"),
    ("up", [0.15, -0.9, -1.25], "sensors.up must not be parallel to the line of sight"),
])
def test_a_bad_camera_value_is_one_error_naming_its_key(key, value, message):
    with pytest.raises(ConfigError) as err:
        DepthCamera(**{**CAMERA, key: value})
    assert message in str(err.value)


def test_a_bad_camera_value_stops_run_py(tmp_path):
    proc, out, db = run_py(tmp_path, "simulator=mujoco", "sensors=depth", "sensors.fov_y=0")
    assert proc.returncode == 2
    assert "mpl: bad configuration: sensors.fov_y must be a finite number in (0, 180), got 0" in proc.stderr
    assert not out.exists() and not db.exists() and not (tmp_path / "cache").exists()


def test_a_simulator_that_cannot_render_is_refused_a_camera(tmp_path):
    proc, out, db = run_py(tmp_path, "simulator=sapien", "sensors=depth")
    assert proc.returncode == 2, proc.stderr
    (line,) = proc.stderr.strip().splitlines()
    assert line.startswith("mpl: bad configuration: simulator=sapien cannot render (no rendering device")
    assert "sensors=depth needs simulator=mujoco or pybullet" in line
    assert not out.exists() and not db.exists() and not (tmp_path / "cache").exists()


def test_without_an_egl_device_the_camera_is_refused_saying_so(tmp_path):
    env = {**os.environ, "__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}  # libglvnd finds no driver
    proc, out, _ = run_py(tmp_path, "simulator=mujoco", "sensors=depth", env=env)
    assert proc.returncode == 2
    assert "mpl: bad configuration: sensors: simulator=mujoco cannot render here: no EGL device" in proc.stderr
    assert not out.exists()


def test_episode_keys_hold_the_sensor_and_plan_keys_do_not():
    off, on = compose_config("simulator=mujoco"), compose_config("simulator=mujoco", "sensors=depth")
    wide = compose_config("simulator=mujoco", "sensors=depth", "sensors.width=64")
    assert len({episode_key(off, "", ()), episode_key(on, "", ()), episode_key(wide, "", ())}) == 3
    assert plan_key_base(off, ()) == plan_key_base(on, ()) == plan_key_base(wide, ())


@pytest.fixture(scope="module")
def depth_world():
    return build_components(compose_config("simulator=mujoco", "sensors=depth", "sensors.width=64", "sensors.height=48"))


def door_box(sim) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The door's box as MuJoCo places it: world centre, rotation (box to world) and half sizes."""
    model, data = sim.model, sim.data
    (geom,) = [g for g in range(model.ngeom) if model.body(model.geom_bodyid[g]).name == "cabinet/door"]
    return data.geom_xpos[geom].copy(), data.geom_xmat[geom].reshape(3, 3).copy(), model.geom_size[geom].copy()


def off_box(points: np.ndarray, box: tuple) -> np.ndarray:
    """How far each point lies outside the box (0 inside)."""
    centre, rotation, half = box
    local = (points - centre) @ rotation
    return np.linalg.norm(np.maximum(np.abs(local) - half, 0), axis=-1)


@needs_egl
@pytest.mark.parametrize("seed", [0, 7])
def test_mujoco_depth_sees_the_door_where_it_truly_is(depth_world, seed):
    sim, camera = depth_world.simulator, depth_world.simulator.camera
    sim.reset(seed)
    depth = sim.observe().depth
    assert depth.shape == (48, 64) and depth.dtype == np.float32 and np.all(np.isfinite(depth))
    assert camera.near <= depth.min() and depth.max() == camera.far  # the background reads far
    box = door_box(sim)
    row, col, distance = project(camera, box[0])
    # The door is 2 cm thick: its near face, seen at a slant, is a few centimetres nearer than its centre.
    assert distance - 0.04 < depth[row, col] < distance
    # What the pixels see lies where the door truly is: the one at its centre and many more.
    off = off_box(back_project(camera, depth), box)
    assert off[row, col] < 0.005 and np.mean(off < 0.005) > 0.02


@needs_egl
def test_the_image_follows_the_world(depth_world):
    sim = depth_world.simulator
    images = []
    for seed in (0, 7):
        sim.reset(seed)
        images.append(sim.observe().depth)
    assert np.mean(images[0] != images[1]) > 0.01  # another true cabinet pose, another image
    sim.reset(0)
    assert np.array_equal(sim.observe().depth, images[0])


@needs_egl
def test_the_camera_changes_no_number(depth_world):
    plain = build_components(compose_config("simulator=mujoco")).simulator
    traces = []
    for sim in (plain, depth_world.simulator):
        sim.reset(3)
        obs = [sim.observe()]
        for step in range(10):
            sim.execute(sim.home + 0.02 * step)
            obs.append(sim.observe())
        traces.append(np.array([o.vector() for o in obs]))
    assert plain.observe().depth is None and depth_world.simulator.observe().depth is not None
    assert np.array_equal(traces[0], traces[1])


@needs_egl
def test_a_recording_holds_the_depth_image_at_every_timestep(tmp_path):
    proc, out, _ = run_py(tmp_path, "simulator=mujoco", "sensors=depth", "eval.n_envs=1", "ensemble.size=2",
                          "eval.workers=1", "tracking.enabled=false")
    assert proc.returncode == 0, proc.stderr
    with (out / "episodes.csv").open() as f:
        (episode,) = csv.DictReader(f)
    path = out / "recordings" / "episode_0000.rrd"
    rows, chunks = entities(path)
    assert rows["/world/camera/depth"] == int(episode["steps"]) + 1
    camera = [str(c.to_record_batch().schema) for c in chunks if c.entity_path == "/world/camera"]
    assert any("Pinhole" in s for s in camera) and any("Transform3D" in s for s in camera)
    assert "DepthImage:meter" in str(next(c for c in chunks if c.entity_path == "/world/camera/depth").to_record_batch().schema)
    verify = subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True, timeout=120, env=QUIET)
    assert verify.returncode == 0, verify.stderr + verify.stdout


def test_the_cameras_view_projection_and_linearize_put_a_box_where_it_is_in_tiny_renderer():
    """What the PyBullet world's ``_render_depth`` does, on a bare box: the camera's view and
    projection, and ``linearize`` of TinyRenderer's depth buffer, put the box where it is."""
    p = pytest.importorskip("pybullet")
    camera = DepthCamera(**{**CAMERA, "width": 128, "height": 96})
    client = p.connect(p.DIRECT)
    try:
        half = [0.2, 0.2, 0.2]
        p.createMultiBody(0, p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client),
                          p.createVisualShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client),
                          basePosition=camera.look_at.tolist(), physicsClientId=client)
        view = p.computeViewMatrix(camera.position.tolist(), camera.look_at.tolist(), camera.up.tolist())
        projection = p.computeProjectionMatrixFOV(camera.fov_y, camera.aspect, camera.near, camera.far)
        _, _, _, buffer, _ = p.getCameraImage(camera.width, camera.height, view, projection,
                                              renderer=p.ER_TINY_RENDERER, physicsClientId=client)
    finally:
        p.disconnect(client)
    depth = camera.clip(camera.linearize(np.reshape(buffer, (camera.height, camera.width))))
    off = off_box(back_project(camera, depth), (camera.look_at, np.eye(3), np.array(half)))
    seen = depth < camera.far - 1e-3  # empty space reads far (up to rounding)
    assert seen[camera.height // 2, camera.width // 2] and 0.02 < np.mean(seen) < 0.9
    # What the pixels see lies on the box's surface: within a centimetre, as TinyRenderer's pixels
    # sit half a pixel off OpenGL's centres (a few mm here), more on the silhouette's edge.
    assert np.median(off[seen]) < 0.005 and np.mean(off[seen] < 0.01) > 0.9


@needs_egl
def test_pybullets_tiny_renderer_sees_what_mujoco_sees():
    """The same environment through both renderers: PyBullet draws the collision boxes and meshes
    (the worlds load no visuals), so both see the same pixels at the same depths, to within the
    half pixel by which TinyRenderer's pixel centres sit off OpenGL's."""
    images = {}
    for name in ("pybullet", "mujoco"):
        sim = build_components(compose_config(f"simulator={name}", "sensors=depth")).simulator
        sim.reset(0)
        images[name] = sim.observe().depth
        far = sim.camera.far
    seen = {name: image < far - 1e-3 for name, image in images.items()}
    both = seen["pybullet"] & seen["mujoco"]
    assert both.mean() > 0.1 and both.sum() > 0.95 * max(seen["pybullet"].sum(), seen["mujoco"].sum())
    gap = np.abs(images["pybullet"] - images["mujoco"])[both]
    assert np.median(gap) < 0.02 and np.mean(gap < 0.02) > 0.8
