"""F3: the learned ``best`` on the depth image at each selection. Datasets that hold the images,
the model's CNN branch, the selector and its checks, and images rendered only when read. Tests
that render skip, with the reason, where MuJoCo finds no EGL device."""

import numpy as np
import pytest
import torch

from mpl.core.checks import ConfigError
from mpl.core.rng import stream
from mpl.jobs.collection import collect
from mpl.jobs.components import build_components
from mpl.method.dataset import IMAGE_DTYPE, SCHEMA_VERSION, WINDOW, Dataset, DatasetError, layout_metadata
from mpl.method.ensemble import create_ensemble
from mpl.method.execution import plan_context
from mpl.method.features import observation_window
from mpl.method.learning import ModelError, ProgressRegressor, check_compatible, featurize, read_regressor, train_regressor
from plugins.cabinet import CabinetDoorTask
from plugins.features import F2, F3
from plugins.selectors import LearnedSelector
from tests.conftest import compose_config, run_py
from tests.test_sensors import needs_egl

SHAPE = (24, 32)


def blob_samples(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Features that say nothing (all equal), and images whose only content, a near square at a
    random column, sets the label: what only an image branch can learn."""
    rng = np.random.default_rng(seed)
    x = np.ones((n, F3.dim))
    columns = rng.integers(0, SHAPE[1] - 4, size=n)
    images = np.full((n, *SHAPE), 2.0, dtype=np.float32)
    for image, col in zip(images, columns):
        image[8:14, col:col + 4] = 0.8
    return x, columns / (SHAPE[1] - 4), images


def test_the_image_branch_learns_what_only_the_image_shows():
    x, y, images = blob_samples(600)
    train = np.arange(len(y)) < 480
    torch.manual_seed(0)
    seeing = ProgressRegressor(F3.dim, feature_set="F3", history=6, image_shape=list(SHAPE))
    seen = train_regressor(x, y, train, seeing, seed=0, epochs=60, patience=60, images=images)
    torch.manual_seed(0)
    blind = train_regressor(x, y, train, ProgressRegressor(F2.dim, feature_set="F2", history=6), seed=0, epochs=60, patience=60)
    assert min(seen.val_loss) < 0.1 * seen.baseline_val_loss  # the image tells where the square is
    assert min(blind.val_loss) > 0.8 * blind.baseline_val_loss  # the features alone do not


def test_an_image_model_round_trips_and_encodes_one_image_for_all_plans(tmp_path):
    x, _, images = blob_samples(5)
    torch.manual_seed(1)
    model = ProgressRegressor(F3.dim, feature_set="F3", history=6, image_shape=list(SHAPE), channels=[4, 8], embedding=16)
    loaded = read_regressor(model.save(tmp_path / "f3.pt"), "f3.pt")
    assert loaded.digest() == model.digest() and loaded.image_shape == SHAPE and loaded.channels == (4, 8)
    x = np.random.default_rng(0).normal(size=x.shape)
    one = loaded.predict(x, images[:1])
    assert np.allclose(one, loaded.predict(x, np.repeat(images[:1], 5, axis=0)), atol=1e-6)
    assert not np.allclose(one, loaded.predict(x, images[1:2]))  # another image, other scores


def test_an_image_model_fits_only_image_features():
    with pytest.raises(ModelError, match=r"trained on F3 \(175 inputs, images\) but features=f2 gives 175:"):
        check_compatible(ProgressRegressor(175, feature_set="F3", image_shape=list(SHAPE)), F2())
    with pytest.raises(ModelError, match="features=f3 gives 175 and images"):
        check_compatible(ProgressRegressor(175, feature_set="F2"), F3())


def image_dataset(n: int = 4, image: tuple[int, int] | None = SHAPE) -> Dataset:
    layout = CabinetDoorTask.observation_layout
    arrays = {"window": np.zeros((n, WINDOW, layout.dim)), "context": np.zeros((n, layout.context_dim)),
              "progress": np.full(n, 0.1), **{k: np.arange(n) for k in ("plan", "episode", "env_seed", "start", "length")},
              "offset": np.zeros(n, dtype=np.int64)}
    arrays["window"][..., 3] = arrays["context"][:, [3, 10]] = 1.0  # unit quaternions
    if image:
        arrays["image"] = np.ones((n, *image), dtype=IMAGE_DTYPE)
    return Dataset(arrays, {"schema_version": SCHEMA_VERSION, "n_samples": n, "layout": layout_metadata(layout, image)})


def test_a_dataset_holds_its_images_and_checks_them(tmp_path):
    loaded = Dataset.load(image_dataset().save(tmp_path / "d.npz"), CabinetDoorTask.observation_layout)
    assert loaded.image_shape == SHAPE and loaded.arrays["image"].dtype == IMAGE_DTYPE
    assert featurize(loaded, F3())[2].shape == (4, *SHAPE)
    broken = image_dataset()
    del broken.arrays["image"]
    with pytest.raises(DatasetError, match=r"missing arrays \['image'\]"):
        broken.save(tmp_path / "broken.npz")
    wrong = image_dataset()
    wrong.arrays["image"] = np.ones((4, 24, 30), dtype=IMAGE_DTYPE)
    with pytest.raises(DatasetError, match=r"'image' is float16\(4, 24, 30\), expected \(4, 24, 32\)"):
        wrong.save(tmp_path / "wrong.npz")
    assert not (tmp_path / "broken.npz").exists() and not (tmp_path / "wrong.npz").exists()


def test_f3_on_a_dataset_without_images_says_how_to_get_them():
    with pytest.raises(ValueError, match="holds none: collect it with a camera \\(sensors=depth\\)"):
        featurize(image_dataset(image=None), F3())


def test_f3_without_a_camera_is_one_error_before_any_run(tmp_path):
    model = ProgressRegressor(F3.dim, feature_set="F3", history=6, image_shape=[96, 128]).save(tmp_path / "f3.pt")
    proc, out, _ = run_py(tmp_path, "method=learned_f3", f"models.f3={model}", "tracking.enabled=false")
    assert proc.returncode != 0 and not out.exists()
    assert "reads 96 x 128 depth images and no camera is configured: add sensors=depth (simulator=mujoco or pybullet)" in proc.stderr


@needs_egl
def test_a_camera_of_another_size_is_refused(tmp_path):
    model = ProgressRegressor(F3.dim, feature_set="F3", history=6, image_shape=[96, 128]).save(tmp_path / "f3.pt")
    cfg = compose_config("method=learned_f3", f"models.f3={model}", "simulator=mujoco", "sensors=depth", "sensors.width=64")
    with pytest.raises(ConfigError, match="the camera gives 96 x 64: set sensors.height=96 sensors.width=128"):
        build_components(cfg)


@pytest.fixture(scope="module")
def depth_collection(tmp_path_factory):
    cfg = compose_config("+experiment=collect", "simulator=mujoco", "sensors=depth", "sensors.width=32", "sensors.height=24",
                         "eval.n_envs=3", "ensemble.size=3", "eval.workers=1", "cache.plans=false", "cache.episodes=false")
    return cfg, collect(cfg)[0]


@needs_egl
def test_a_collection_keeps_the_image_seen_at_each_choice(depth_collection):
    cfg, dataset = depth_collection
    images = dataset.arrays["image"]
    assert dataset.image_shape == SHAPE and images.shape == (len(dataset), *SHAPE) and images.dtype == IMAGE_DTYPE
    assert np.all((images >= 0.05) & (images <= 3.0))
    sim = build_components(cfg).simulator
    first = np.flatnonzero(dataset.arrays["start"] == 0)[0]
    sim.reset(int(dataset.arrays["env_seed"][first]))
    assert np.array_equal(images[first], sim.observe().depth.astype(IMAGE_DTYPE))  # the world before the first choice
    starts = np.flatnonzero(dataset.arrays["start"] == 0)
    assert len(starts) == 3 and not np.array_equal(images[starts[1]], images[first])  # another cabinet pose


@needs_egl
def test_the_learned_f3_selector_scores_with_the_current_image(depth_collection, tmp_path):
    cfg, dataset = depth_collection
    features = F3()
    x, y, images = featurize(dataset, features)
    torch.manual_seed(0)
    model = ProgressRegressor(features.dim, feature_set="F3", history=6, image_shape=list(SHAPE))
    train_regressor(x, y, np.ones(len(y), bool), model, seed=0, epochs=3, images=images)
    path = model.save(tmp_path / "f3.pt")
    components = build_components(compose_config("simulator=mujoco", "sensors=depth", "sensors.width=32", "sensors.height=24"))
    selector = LearnedSelector(str(path), features)
    sim = components.simulator
    sim.reset(5)
    ensemble = create_ensemble(components.planner, sim.estimate(), components.task.goal, 4, (0, 5))
    history = [sim.observe()]
    scores = selector.best(history, ensemble, stream(0))
    window = observation_window(history, features.history)
    vectors = np.stack([features(window, plan_context(history[0], p)) for p in ensemble])
    assert np.allclose(scores, model.predict(vectors, features.image(history[0].depth[None])), atol=1e-5)
    blank = np.full((1, *SHAPE), 3.0, dtype=np.float32)
    assert not np.allclose(scores, model.predict(vectors, blank), atol=1e-4)  # the image is part of the score


@needs_egl
def test_an_image_is_rendered_when_read_and_only_of_the_state_it_observes():
    sim = build_components(compose_config("simulator=mujoco", "sensors=depth", "sensors.width=32", "sensors.height=24")).simulator
    sim.reset(0)
    early, late = sim.observe(), sim.observe()
    image = early.depth  # rendered now, so it stays this state's image
    sim.execute(sim.home + 0.3)
    assert early.depth is image
    with pytest.raises(RuntimeError, match="must be before the world's next execute"):
        late.depth  # noqa: B018 - reading it renders it
    sim.reset(0)
    assert np.array_equal(sim.observe().depth, image)


def test_a_model_file_from_before_the_image_branch_still_reads(tmp_path):
    torch.manual_seed(0)
    model = ProgressRegressor(29, feature_set="F1").eval()
    spec = {"format": 1, "input_dim": 29, "hidden": 64, "layers": 3, "feature_set": "F1", "history": 1}
    torch.save({"spec": spec, "state_dict": model.state_dict()}, tmp_path / "old.pt")
    old = read_regressor(tmp_path / "old.pt", "old.pt")
    assert old.image_shape is None and old.encoder is None
    x = np.random.default_rng(0).normal(size=(3, 29))
    assert np.array_equal(old.predict(x), model.predict(x))
    torch.save({"spec": {**spec, "format": 99}, "state_dict": model.state_dict()}, tmp_path / "new.pt")
    with pytest.raises(ModelError, match="has model format 99, this code reads 1 or 2"):
        read_regressor(tmp_path / "new.pt", "new.pt")


def test_the_image_experiment_runs_in_the_renderers_of_paper_simulators():
    """Its simulators (each one's steps and figure) are those of ``paper.simulators`` that render
    (read off the worlds' classes, not named by the pipeline); none is one error naming the key."""
    from mpl.jobs.images import figures, simulators

    assert simulators(compose_config("+experiment=images")) == ["mujoco", "pybullet"]
    one = compose_config("+experiment=images", "paper.simulators=[sapien,pybullet]")
    assert simulators(one) == ["pybullet"] and list(figures(one)) == ["meta_policy_pybullet"]
    with pytest.raises(ConfigError, match=r"paper.simulators: none of \['sapien'\] renders a depth camera.*'mujoco'"):
        simulators(compose_config("+experiment=images", "paper.simulators=[sapien]"))
