"""The meta-policy: datasets, training, the learned selector, and clear errors for bad files."""

import json

import numpy as np
import pytest
import torch

from mpl.core.rng import stream
from mpl.jobs.collection import collect
from mpl.jobs.training import train
from mpl.method.dataset import SCHEMA_VERSION, WINDOW, Dataset, DatasetError
from mpl.method.ensemble import create_ensemble
from mpl.method.interfaces import Observation
from mpl.method.learning import AveragedRegressor, ModelError, ProgressRegressor, featurize, split_by_episode, train_regressor
from mpl.records.registry import load_regressor
from plugins.features import F1, F2
from plugins.selectors import LearnedSelector
from tests.conftest import compose_config, run_py


@pytest.fixture(scope="module")
def small_dataset(tmp_path_factory):
    cfg = compose_config("+experiment=collect", "eval.n_envs=16", "ensemble.size=4", "eval.workers=1", "collect.probe_every=0")
    dataset, records = collect(cfg)
    path = dataset.save(tmp_path_factory.mktemp("data") / "dataset.npz")
    return dataset, records, path


def test_collection_holds_one_triplet_per_segment(small_dataset):
    dataset, records, _ = small_dataset
    assert len(dataset) == sum(r.n_switches + 1 for r in records)
    assert dataset.n_episodes == 16 and dataset.metadata["split"] == "train"
    a = dataset.arrays
    assert a["window"].shape == (len(dataset), WINDOW, 15) and a["context"].shape == (len(dataset), 14)
    first = a["start"] == 0
    assert np.all(a["window"][first] == a["window"][first][:, :1])  # padded by repeating the first observation
    # The label is the door angle the segment closed: within [-pi/2, pi/2] and mostly positive.
    assert np.all(np.abs(a["progress"]) <= np.pi / 2 + 1e-6) and a["progress"].sum() > 0


@pytest.fixture(scope="module")
def probed_dataset(small_dataset):
    """The same 16 episodes, probed every 4 timesteps."""
    cfg = compose_config("+experiment=collect", "eval.n_envs=16", "ensemble.size=4", "eval.workers=1", "collect.probe_every=4")
    return collect(cfg)[0]


def test_probes_add_the_states_of_running_plans_and_leave_the_choices_alone(small_dataset, probed_dataset, components):
    dataset, probed = small_dataset[0], probed_dataset
    for name, array in dataset.arrays.items():  # probing only reads the state: the same episodes, the same choices
        assert np.array_equal(probed.arrays[name][probed.choices], array), name
    a, goal = probed.arrays, components.task.goal
    probes = np.flatnonzero(~probed.choices)
    assert len(probes) > len(dataset) and np.all(a["offset"][probes] % 4 == 0)
    choice_of = np.maximum.accumulate(np.where(probed.choices, np.arange(len(probed)), 0))  # each row's choice

    def distance(row: int) -> float:
        state = a["window"][row, -1]
        return goal.distance(Observation(state[:7], state[7:14], state[14:]))

    for i in probes:
        c = choice_of[i]
        assert a["episode"][i] == a["episode"][c] and a["start"][i] == a["start"][c] + a["offset"][i]
        assert a["length"][i] == a["length"][c] - a["offset"][i] > 0
        # what the plan covered from the probe on = what it covered from its choice, less what it had covered by then
        assert a["progress"][i] == pytest.approx(a["progress"][c] - (distance(c) - distance(i)), abs=1e-9)


def test_training_reads_probes_only_when_asked(small_dataset, probed_dataset, tmp_path):
    cfg = compose_config("+experiment=train", "train.dataset=unused", "train.epochs=4", "features=f2")
    plain, _ = train(cfg, small_dataset[0], F2(), tmp_path, run=None)
    ignored, _ = train(cfg, probed_dataset, F2(), tmp_path, run=None)
    assert ignored[0].model.digest() == plain[0].model.digest()  # train.probes=false: the paper's samples, bit for bit
    cfg.train.probes = True
    probed, _ = train(cfg, probed_dataset, F2(), tmp_path, run=None)
    assert probed[0].n_train > plain[0].n_train and probed[0].n_val == plain[0].n_val  # validated on choices only


def test_a_dataset_from_before_probes_reads_as_choices_only(small_dataset, tmp_path):
    dataset = small_dataset[0]
    old = tmp_path / "v4.npz"
    arrays = {k: v for k, v in dataset.arrays.items() if k != "offset"}
    np.savez(old, metadata=np.array(json.dumps({**dataset.metadata, "schema_version": 4})), **arrays)
    loaded = Dataset.load(old)
    assert loaded.digest() == dataset.digest() and loaded.choices.all()


def test_dataset_round_trips_with_its_schema(small_dataset, tmp_path):
    dataset, _, path = small_dataset
    loaded = Dataset.load(path)
    assert loaded.metadata == dataset.metadata and loaded.digest() == dataset.digest()
    for name, array in dataset.arrays.items():
        assert np.array_equal(loaded.arrays[name], array) and loaded.arrays[name].dtype == array.dtype
    assert "task:" in loaded.metadata["config"] and loaded.metadata["schema_version"] == SCHEMA_VERSION == 5


@pytest.mark.parametrize("damage,message", [
    ("truncate", "not a readable .npz"),
    ("nan", "non-finite"),
    ("schema", "schema version"),
    ("missing", "not found"),
])
def test_bad_datasets_fail_clearly(small_dataset, tmp_path, damage, message):
    dataset, _, path = small_dataset
    bad = tmp_path / "bad.npz"
    if damage == "truncate":
        bad.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    elif damage == "nan":
        arrays = {k: v.copy() for k, v in dataset.arrays.items()}
        arrays["progress"][0] = np.nan
        np.savez(bad, metadata=np.array(json.dumps(dataset.metadata)), **arrays)
    elif damage == "schema":
        np.savez(bad, metadata=np.array(json.dumps({**dataset.metadata, "schema_version": 99})), **dataset.arrays)
    else:
        bad = tmp_path / "nothing.npz"
    with pytest.raises(DatasetError, match=message):
        Dataset.load(bad)


def test_save_is_atomic_and_rejects_bad_arrays(small_dataset, tmp_path):
    dataset, _, _ = small_dataset
    target = tmp_path / "d.npz"
    broken = Dataset({**dataset.arrays, "context": dataset.arrays["context"][:, :3]}, dataset.metadata)
    with pytest.raises(DatasetError, match="context"):
        broken.save(target)
    assert list(tmp_path.iterdir()) == []


def test_training_lowers_validation_loss(small_dataset):
    dataset, _, _ = small_dataset
    for features in (F1(), F2()):
        x, y, _ = featurize(dataset, features)
        assert x.shape == (len(dataset), features.dim)
        train_mask, val_mask = split_by_episode(dataset.arrays["episode"], 0.25, seed=0)
        assert not set(dataset.arrays["episode"][train_mask]) & set(dataset.arrays["episode"][val_mask])
        torch.manual_seed(0)
        model = ProgressRegressor(features.dim, feature_set=type(features).__name__, history=features.history)
        result = train_regressor(x, y, train_mask, model, seed=0, epochs=60, patience=60)
        assert min(result.val_loss) < result.val_loss[0]
        assert min(result.val_loss) < result.baseline_val_loss


def test_network_is_three_layers_with_batch_norm():
    model = ProgressRegressor(29)
    linear = [m for m in model.net if isinstance(m, torch.nn.Linear)]
    norms = [m for m in model.net if isinstance(m, torch.nn.BatchNorm1d)]
    assert [(m.in_features, m.out_features) for m in linear] == [(29, 64), (64, 64), (64, 1)]
    assert len(norms) == 2


def test_learned_selector_picks_the_argmax(small_dataset, components, tmp_path):
    dataset, _, _ = small_dataset
    features = F2()
    x, y, _ = featurize(dataset, features)
    model = ProgressRegressor(features.dim, feature_set="F2", history=features.history)
    train_regressor(x, y, np.ones(len(y), bool), model, seed=0, epochs=5)
    path = model.save(tmp_path / "model.pt")
    selector = LearnedSelector(str(path), features)
    sim = components.simulator
    sim.reset(3)
    ensemble = create_ensemble(components.planner, sim.estimate(), components.task.goal, 5, (0, 3))
    history = [sim.observe()]
    scores = selector.best(history, ensemble, stream(0))
    from mpl.method.execution import plan_context
    from mpl.method.features import observation_window
    window = observation_window(history, features.history)
    expected = [load_regressor(str(path)).predict(features(window, plan_context(history[0], p)))[0] for p in ensemble]
    assert np.allclose(scores, expected, atol=1e-5)
    from mpl.method.execution import run_episode
    from plugins.switching import ProgressRule
    episode = run_episode(sim, ensemble, selector, ProgressRule(), components.task.goal, 5, stream(0))
    assert episode.segments[0].plan == int(np.argmax(scores))
    assert episode.segments[0].score == pytest.approx(float(np.max(scores)), abs=1e-5)


def test_model_that_does_not_fit_the_features_is_rejected(tmp_path):
    path = ProgressRegressor(29, feature_set="F1").save(tmp_path / "f1.pt")
    with pytest.raises(ModelError, match="trained on F1"):
        LearnedSelector(str(path), F2())
    with pytest.raises(ModelError, match="no model file"):
        LearnedSelector(str(tmp_path / "missing.pt"), F1())
    (tmp_path / "junk.pt").write_bytes(b"not a model")
    with pytest.raises(ModelError, match="not an mpl model file"):
        LearnedSelector(str(tmp_path / "junk.pt"), F1())


class CodeOnLoad:
    """Unpickling it runs code: it writes ``marker``."""

    def __init__(self, marker) -> None:
        self.marker = str(marker)

    def __reduce__(self):
        return exec, (f"open({self.marker!r}, 'w').write('code ran')",)


def test_a_model_that_runs_code_when_unpickled_is_refused_from_a_file_and_from_the_registry(tmp_path):
    import mlflow.pytorch

    from mpl.records.tracking import client_for, experiment_id

    marker, folder = tmp_path / "code_ran", tmp_path / "evil"
    # What a registry may hold: an MLflow pytorch model (a pickle) beside a model.pt, each running code when unpickled.
    mlflow.pytorch.save_model(ProgressRegressor(29, feature_set="F1"), folder, serialization_format="pickle",
                              pip_requirements=["torch"])
    torch.save(CodeOnLoad(marker), folder / "data" / "model.pth")
    torch.save(CodeOnLoad(marker), folder / "model.pt")
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    client = client_for(uri)
    run_id = client.create_run(experiment_id(client, "evil")).info.run_id
    client.log_artifacts(run_id, str(folder), "model")
    client.create_registered_model("mpl-best-f1")
    client.create_model_version("mpl-best-f1", f"{client.get_run(run_id).info.artifact_uri}/model", run_id=run_id)
    for source in (str(folder / "model.pt"), "models:/mpl-best-f1/latest", "models:/mpl-best-f1/1", f"runs:/{run_id}/model"):
        with pytest.raises(ModelError, match=f"selector.model: {source} is not an mpl model file .*UnpicklingError"):
            LearnedSelector(source, F1(), tracking_uri=uri)
        assert not marker.exists()
    with pytest.raises(ModelError, match="no model named 'mpl-best-f2' is registered"):
        LearnedSelector("models:/mpl-best-f2/latest", F2(), tracking_uri=uri)


def _has_runs(db):
    if not db.exists():
        return False
    from mlflow import MlflowClient
    client = MlflowClient(f"sqlite:///{db}")
    return any(client.search_runs([e.experiment_id]) for e in client.search_experiments())


def test_missing_model_fails_clearly_and_writes_nothing(tmp_path):
    proc, out, db = run_py(tmp_path, "method=learned_f1", "models.f1=/no/such/model.pt", "eval.n_envs=1")
    assert proc.returncode != 0 and "no model file at /no/such/model.pt" in proc.stderr
    assert not (out / "summary.json").exists() and not _has_runs(db)


def test_corrupt_dataset_fails_clearly_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"PK\x03\x04 truncated")
    proc, out, db = run_py(tmp_path, "+experiment=train", f"train.dataset={bad}")
    assert proc.returncode != 0 and "not a readable .npz" in proc.stderr
    assert not (out / "summary.json").exists() and not (out / "model.pt").exists() and not _has_runs(db)


def test_train_job_logs_registers_and_the_selector_loads_the_registered_model(small_dataset, tmp_path):
    _, _, path = small_dataset
    proc, out, db = run_py(tmp_path, "+experiment=train", "features=f2", f"train.dataset={path}", "train.epochs=20")
    assert proc.returncode == 0, proc.stderr
    assert "pickle" not in (proc.stdout + proc.stderr).lower()  # not an MLflow pickle, and no warning says so
    summary = json.loads((out / "summary.json").read_text())
    assert summary["features"] == "F2" and summary["input_dim"] == 175 and summary["registered_model"] == "mpl-best-f2"
    from mlflow import MlflowClient
    client = MlflowClient(f"sqlite:///{db}")
    (run,) = client.search_runs([client.get_experiment_by_name("train").experiment_id])
    assert run.info.status == "FINISHED"
    assert len(client.get_metric_history(run.info.run_id, "val_loss")) == summary["epochs"]
    assert run.inputs.dataset_inputs and run.inputs.dataset_inputs[0].dataset.source.endswith("dataset.npz")
    assert [a.path for a in client.list_artifacts(run.info.run_id, "model")] == ["model/model.pt"]
    trained = load_regressor(str(out / "model.pt"))
    for uri in ("models:/mpl-best-f2/latest", f"runs:/{run.info.run_id}/model"):
        selector = LearnedSelector(uri, F2(), tracking_uri=f"sqlite:///{db}")
        assert selector.model.input_dim == 175
        assert all(torch.equal(a, b) for a, b in zip(selector.model.state_dict().values(), trained.state_dict().values()))


def test_training_is_deterministic(small_dataset, tmp_path):
    from mpl.jobs.training import train

    dataset, _, _ = small_dataset
    cfg = compose_config("+experiment=train", "train.epochs=15", "tracking.enabled=false")
    runs = []
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        (result,), _ = train(cfg, dataset, F2(), tmp_path / name, None)
        runs.append((result.val_loss, result.model.state_dict()))
    assert runs[0][0] == runs[1][0]
    assert all(np.array_equal(runs[0][1][k], runs[1][1][k]) for k in runs[0][1])


def test_members_are_trained_from_consecutive_seeds_and_averaged(small_dataset, tmp_path):
    """``train.members=3``: member k is exactly the model ``train.members=1 seed=k`` trains (its own
    split and initial weights); the saved file reads back as their average, and scores as it."""
    from mpl.jobs.training import train

    dataset, _, _ = small_dataset
    alone = []
    for seed in (0, 1, 2):
        (tmp_path / f"s{seed}").mkdir()
        cfg = compose_config("+experiment=train", "train.epochs=8", "tracking.enabled=false", f"seed={seed}")
        alone.append(train(cfg, dataset, F2(), tmp_path / f"s{seed}", None)[0][0].model)
    (tmp_path / "avg").mkdir()
    cfg = compose_config("+experiment=train", "train.epochs=8", "tracking.enabled=false", "train.members=3")
    results, path = train(cfg, dataset, F2(), tmp_path / "avg", None)
    assert len(results) == 3 and len({r.n_val for r in results} | {tuple(r.val_loss) for r in results}) > 1
    model = load_regressor(str(path))
    assert isinstance(model, AveragedRegressor) and model.spec()["members"] == 3 and model.input_dim == F2.dim
    assert [m.digest() for m in model.members] == [m.digest() for m in alone]
    x, _, _ = featurize(dataset, F2())
    expected = np.mean([m.predict(x[:7]) for m in alone], axis=0)
    assert np.allclose(model.predict(x[:7]), expected, atol=1e-6)
    assert not np.allclose(model.predict(x[:7]), alone[0].predict(x[:7]))


def test_an_average_needs_members_of_one_spec():
    with pytest.raises(ValueError, match="two or more members of one spec"):
        AveragedRegressor([ProgressRegressor(29), ProgressRegressor(175)])
    with pytest.raises(ValueError, match="two or more members"):
        AveragedRegressor([ProgressRegressor(29)])


def test_an_averaged_models_validation_mse_is_its_members_mean_in_the_summary_and_in_mlflow(small_dataset, tmp_path):
    _, _, path = small_dataset
    proc, out, db = run_py(tmp_path, "+experiment=train", "features=f2", f"train.dataset={path}", "train.epochs=4",
                           "train.members=2", "train.register=false")
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["members"] == 2 and summary["best_val_loss"] == pytest.approx(np.mean(summary["member_val_losses"]))
    from mlflow import MlflowClient
    client = MlflowClient(f"sqlite:///{db}")
    (run,) = client.search_runs([client.get_experiment_by_name("train").experiment_id])
    assert run.data.metrics["best_val_loss"] == pytest.approx(summary["best_val_loss"])
    assert len(client.get_metric_history(run.info.run_id, "val_loss_1")) > 0


def test_numpys_forward_pass_gives_torchs_predictions():
    """The selector's numpy forward pass (batch norm folded in, float64) against torch's, on a
    model whose batch norm has statistics of its own; none for a model that reads images."""
    torch.manual_seed(0)
    members = [ProgressRegressor(29, feature_set="F2") for _ in range(2)]
    for model in members:
        model.train()
        for _ in range(3):
            model(torch.randn(256, 29) * 3 + 1)
        with torch.no_grad():
            model.mean[:], model.std[:] = torch.randn(29), torch.rand(29) + 0.5
        model.eval()
    x = np.random.default_rng(0).normal(size=(10, 29)) * 2
    for model in (members[0], AveragedRegressor(members)):
        assert np.allclose(model.numpy_predict()(x), model.predict(x), rtol=1e-5, atol=1e-6)
    assert ProgressRegressor(29, image_shape=[24, 32]).numpy_predict() is None
