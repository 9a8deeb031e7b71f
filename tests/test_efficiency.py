"""Training on the first N episodes of a collection (``train.episodes``) and the checks of the
data-efficiency pipeline's sizes (``paper.episodes``); the pipeline itself runs in test_pipelines.py."""

import json

import numpy as np
import pytest

from mpl.core.checks import ConfigError
from mpl.jobs.schema import validate
from mpl.method.dataset import SCHEMA_VERSION, WINDOW, Dataset, layout_metadata
from plugins.cabinet import CabinetDoorTask
from tests.conftest import compose_config, run_py

#: The episode each sample came from: unordered, repeated, with gaps (failed episodes leave none).
EPISODES = [3, 0, 0, 1, 5, 2, 2, 2, 1, 7, 7, 3]


def cabinet_dataset(episodes: list[int]) -> Dataset:
    """One sample per entry of ``episodes`` in the cabinet task's layout; ``progress`` numbers the
    samples, so a subset shows which ones it kept."""
    layout, n = CabinetDoorTask.observation_layout, len(episodes)
    rng = np.random.default_rng(0)
    arrays = {"window": rng.normal(size=(n, WINDOW, layout.dim)), "context": rng.normal(size=(n, layout.context_dim)),
              "progress": np.arange(n, dtype=float), "episode": np.array(episodes),
              **{k: np.zeros(n, dtype=np.int64) for k in ("plan", "env_seed", "start", "length", "offset")}}
    return Dataset(arrays, {"schema_version": SCHEMA_VERSION, "n_samples": n, "layout": layout_metadata(layout)})


def test_first_episodes_keeps_every_sample_of_the_lowest_episode_indices_and_nothing_else(tmp_path):
    dataset = cabinet_dataset(EPISODES)
    for n, kept in ((2, {0, 1}), (3, {0, 1, 2}), (4, {0, 1, 2, 3}), (6, set(EPISODES))):
        subset = dataset.first_episodes(n)
        mask = np.isin(EPISODES, sorted(kept))
        assert subset.arrays["progress"].tolist() == np.flatnonzero(mask).tolist()  # whole episodes, in the file's order
        assert all(np.array_equal(subset.arrays[k], dataset.arrays[k][mask]) for k in dataset.arrays)
        assert subset.n_episodes == n and subset.metadata["n_samples"] == len(subset) == mask.sum()
    assert len(Dataset.load(dataset.first_episodes(3).save(tmp_path / "d.npz"))) == 7  # a subset is a valid dataset
    with pytest.raises(ValueError, match="the first 7 episodes of a dataset that holds 6"):
        dataset.first_episodes(7)


def test_train_episodes_trains_on_the_first_episodes_only(tmp_path):
    path = cabinet_dataset(EPISODES).save(tmp_path / "dataset.npz")
    proc, out, _ = run_py(tmp_path, "+experiment=train", "features=f1", f"train.dataset={path}", "train.episodes=3",
                          "train.epochs=3", "train.register=false", "train.val_fraction=0.4")
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_episodes"] == 3 and summary["n_train"] + summary["n_val"] == 7  # episodes 0, 1, 2: 2 + 2 + 3 of the 12 samples
    assert summary["val_fraction"] == 0.4
    assert "trained best-F1 on" in proc.stdout


def test_the_report_states_the_share_of_episodes_the_trainings_held_out(tmp_path):
    """The trainings' own ``train.val_fraction`` (from their summaries), not the default's 20%."""
    from mpl.jobs.efficiency import training_lines
    from mpl.jobs.steps import Method

    learned, baseline = Method("learned_f2", "LearnedF2", "f2"), Method("rand_progress", "RandProgress", "f1")
    summaries = {"collect": {"n_episodes": 8, "n_choices": 20, "n_samples": 30, "probe_every": 5},
                 "eval_rand_progress": {"n_episodes": 4, "uncertainty": 0.1},
                 "train_f2_3ep": {"val_fraction": 0.4, "n_episodes": 3, "members": 1, "probes": False},
                 "eval_f2_3ep": {"success_rate": 0.5}}
    folders = {}
    for name, summary in summaries.items():
        (folders.setdefault(name, tmp_path / name)).mkdir()
        (folders[name] / "summary.json").write_text(json.dumps(summary))
    (folders["collect"] / ".hydra").mkdir()
    (folders["collect"] / ".hydra" / "config.yaml").write_text("task:\n  uncertainty: 0.05\n")
    text = " ".join(training_lines(folders, learned, baseline, CabinetDoorTask.uncertainty_axes["uncertainty"]))
    assert "40% of each subset's episodes are held out" in text and "20%" not in text
    assert "8 train-split episodes at ±5 cm" in text and "runs as LearnedF2 on the same 4 test environments at ±10 cm" in text


@pytest.mark.parametrize("episodes,message", [
    ("1", "train.episodes must be an integer >= 2 or null, got 1"),
    ("7", "train.episodes: 7, but {path} holds 6 episodes; expected 2 to 6, or null for all"),
])
def test_a_bad_train_episodes_is_one_clear_error_and_writes_nothing(tmp_path, episodes, message):
    path = cabinet_dataset(EPISODES).save(tmp_path / "dataset.npz")
    proc, out, db = run_py(tmp_path, "+experiment=train", f"train.dataset={path}", f"train.episodes={episodes}")
    assert proc.returncode == 2 and message.format(path=path) in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr and not out.exists() and not db.exists()


@pytest.mark.parametrize("override,message", [
    ("paper.episodes=[100,50]", "paper.episodes must be an increasing list of training-set sizes from 2 to "
                                "paper.collect_envs (1000) episodes, or null; got [100, 50]"),
    ("paper.episodes=[50,50]", "got [50, 50]"),
    ("paper.episodes=[]", "got []"),
    ("paper.episodes=[1,10]", "got [1, 10]"),
    ("paper.episodes=[50,2000]", "got [50, 2000]"),
    ("paper.episodes=null", "paper.episodes: the data-efficiency pipeline needs its training-set sizes"),
    ("paper.members=[5,1]", "paper.members must be an increasing list of train.members values (1 or more); got [5, 1]"),
    ("paper.members=[0,5]", "got [0, 5]"),
    ("paper.members=[]", "got []"),
    ("paper.probes=[true,false]", "paper.probes must be [false], [true] or [false, true] (train.probes values); got [True, False]"),
    ("paper.probes=[]", "got []"),
    ("paper.cores=0", "paper.cores must be an integer >= 1 or null, got 0"),
])
def test_bad_pipeline_sizes_are_refused(override, message):
    cfg = compose_config("+experiment=data_efficiency", override)
    with pytest.raises(ConfigError) as err:
        validate(cfg)
    assert message in str(err.value)


def test_the_pipeline_sizes_are_the_issues_and_other_pipelines_need_none():
    assert list(compose_config("+experiment=data_efficiency").paper.episodes) == [50, 100, 250, 500, 1000]
    assert list(compose_config("+experiment=data_efficiency").paper.members) == [1, 5]
    assert list(compose_config("+experiment=data_efficiency").paper.probes) == [False, True]
    paper = compose_config("+experiment=paper", "paper.collect_envs=8")  # a quick pass of the paper, no sizes checked
    assert paper.paper.episodes is None
    validate(paper)


def test_two_trainings_logging_one_dataset_at_once_both_link_it(tmp_path):
    """The race of two trainings side by side: between one's check that the dataset is absent from
    the store and its adding it, the other adds it. Forced with the store's real engine: the
    first INSERT into ``datasets`` waits until the other run has logged the same dataset."""
    from sqlalchemy import event

    from mpl.jobs.training import log_dataset
    from mpl.records.tracking import JobRun, client_for, experiment_id

    client = client_for(f"sqlite:///{tmp_path / 'm.db'}")
    exp = experiment_id(client, "train")
    first, second = (JobRun(client, client.create_run(exp).info.run_id) for _ in range(2))
    dataset, path = cabinet_dataset(EPISODES), tmp_path / "dataset.npz"
    engine = client._tracking_client.store.engine
    raced = []

    def other_run_first(conn, cursor, statement, *args):
        if statement.startswith("INSERT INTO datasets") and not raced:
            raced.append(True)
            log_dataset(second, dataset, path)

    event.listen(engine, "before_cursor_execute", other_run_first)
    log_dataset(first, dataset, path)
    event.remove(engine, "before_cursor_execute", other_run_first)
    assert raced
    linked = [client.get_run(run.run_id).inputs.dataset_inputs for run in (first, second)]
    assert [len(inputs) for inputs in linked] == [1, 1]
    assert linked[0][0].dataset.digest == linked[1][0].dataset.digest == dataset.digest()
