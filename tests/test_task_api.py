"""The method takes what it knows of a task from the Task interface, and names no task itself."""

import ast
import io
import re
import tokenize

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from mpl.core.checks import ConfigError
from mpl.jobs.evaluation import failed_record
from mpl.jobs.schema import check_sweep_plot
from mpl.method.dataset import SCHEMA_VERSION, WINDOW, Dataset, DatasetError, layout_metadata
from mpl.method.execution import Episode, Segment
from mpl.method.interfaces import Goal, ObservationLayout, ProgressVariable, UncertaintyAxis
from mpl.records.recording import log_scalars
from plugins.cabinet import CabinetDoorTask
from tests.conftest import ROOT, compose_config


class DrawerTask:
    """A second task's layout: a 9-joint arm opening a drawer whose second object joint (m) is
    the progress variable; 7 + 9 + 2 = 18 numbers per observation."""

    observation_layout = ObservationLayout(ee_pose=7, joints=9, object_joints=2)
    progress = ProgressVariable("drawer opening", "m", bounds=(0.0, 0.3), index=1)
    goal = Goal(object_joints=np.array([0.0, 0.3]), tolerance=0.01)
    initial_distance = 0.3
    uncertainty_axes = {"handle_error": UncertaintyAxis("handle position error (+- m)", "h")}


def drawer_observations(n: int) -> np.ndarray:
    """``n`` observation vectors of the drawer task, the drawer opening from 0 to 0.3 m."""
    obs = np.zeros((n, 18))
    obs[:, 16] = 0.5  # the first object joint, which is not the progress variable
    obs[:, 17] = np.linspace(0.0, 0.3, n)
    return obs


def drawer_dataset(n: int = 4) -> Dataset:
    layout = DrawerTask.observation_layout
    arrays = {"window": np.zeros((n, WINDOW, layout.dim)), "context": np.zeros((n, layout.context_dim)),
              "progress": np.full(n, 0.1), **{k: np.arange(n) for k in ("plan", "episode", "env_seed", "start", "length")},
              "offset": np.zeros(n, dtype=np.int64)}
    return Dataset(arrays, {"schema_version": SCHEMA_VERSION, "n_samples": n, "layout": layout_metadata(layout)})


def test_a_dataset_takes_its_array_widths_from_the_task(tmp_path):
    path = drawer_dataset().save(tmp_path / "drawer.npz")
    loaded = Dataset.load(path, DrawerTask.observation_layout)
    assert loaded.arrays["window"].shape == (4, WINDOW, 18) and loaded.arrays["context"].shape == (4, 14)
    assert loaded.metadata["layout"] == {"observation": {"ee_pose": 7, "joints": 9, "object_joints": 2}, "context": 14, "image": None}
    cabinet = CabinetDoorTask.observation_layout
    with pytest.raises(DatasetError, match=r"collected with the observation layout .*'joints': 9.*the configured task's is .*'joints': 7"):
        Dataset.load(path, cabinet)
    # The cabinet's 15-number observations do not fit the drawer's layout: the file describes itself.
    wrong = Dataset({**drawer_dataset().arrays, "window": np.zeros((4, WINDOW, cabinet.dim))}, drawer_dataset().metadata)
    with pytest.raises(DatasetError, match=r"'window' is float64\(4, 6, 15\), expected \(4, 6, 18\)"):
        wrong.save(tmp_path / "wrong.npz")


def test_a_dataset_without_a_layout_is_refused(tmp_path):
    dataset = drawer_dataset()
    del dataset.metadata["layout"]
    with pytest.raises(DatasetError, match="metadata 'layout' is None"):
        dataset.save(tmp_path / "d.npz")


def test_recordings_plot_the_tasks_progress_variable(tmp_path):
    obs = drawer_observations(5)
    segment = Segment(plan=0, start=0, end=4, progress=0.3, score=0.25, context=np.zeros(14))
    rec = rr.RecordingStream("mpl-test", recording_id="drawer")
    rec.save(str(tmp_path / "drawer.rrd"))
    log_scalars(rec, rr, Episode(True, 4, 0.0, [segment], obs), DrawerTask(), 0.05, predicts=True)
    rec.disconnect()
    scalars = {}
    for chunk in RrdReader(tmp_path / "drawer.rrd").stream():
        batch = chunk.to_record_batch()
        if "Scalars:scalars" in batch.schema.names:
            scalars.setdefault(chunk.entity_path, []).extend(v[0] for v in batch.column("Scalars:scalars").to_pylist())
    assert set(scalars) == {"/scalars/drawer_opening", "/scalars/distance_to_goal", "/scalars/predicted_progress",
                            "/scalars/realised_progress"}
    assert np.allclose(scalars["/scalars/drawer_opening"], obs[:, 17])  # the object's second joint
    assert np.allclose(scalars["/scalars/distance_to_goal"], 0.5)  # the first joint's 0.5 from its target 0


def test_sweep_plots_are_the_tasks_axes():
    assert check_sweep_plot("handle_error", DrawerTask()) == "handle_error"
    with pytest.raises(ConfigError, match=r"sweep_plot: 'uncertainty' is not a sweep figure; expected one of \[methods, handle_error\]"):
        check_sweep_plot("uncertainty", DrawerTask())


def test_a_failed_episode_leaves_the_object_untouched():
    record = failed_record(compose_config("eval.max_steps=50"), DrawerTask(), 3, "InjectedFault: boom")
    assert (record.distance_to_goal, record.steps, record.success, record.error) == (0.3, 50, False, "InjectedFault: boom")


def test_layouts_split_vectors_into_observations():
    layout = DrawerTask.observation_layout
    obs = layout.split(drawer_observations(2)[1])
    assert (len(obs.ee_pose), len(obs.joints), len(obs.object_joints)) == (7, 9, 2) and obs.vector().shape == (18,)
    with pytest.raises(ValueError, match="holds 18 numbers"):
        layout.split(np.zeros(15))


#: Words of the one task this project ships, which mpl/'s code must not name.
TASK_WORDS = re.compile(r"(?<![a-z])(door|cabinet|angle)", re.IGNORECASE)


def _docstrings(tree: ast.Module) -> set[tuple[int, int]]:
    """Where the docstrings of a module, its classes and its functions start."""
    nodes = [n for n in ast.walk(tree) if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))]
    return {(n.body[0].lineno, n.body[0].col_offset) for n in nodes
            if n.body and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)
            and isinstance(n.body[0].value.value, str)}


def task_words(source: str) -> list[str]:
    """Identifiers and string literals (docstrings and comments aside) that name the task."""
    skip = _docstrings(ast.parse(source))
    return [f"{tok.start[0]}: {tok.string}" for tok in tokenize.generate_tokens(io.StringIO(source).readline)
            if tok.type in (tokenize.NAME, tokenize.STRING) and tok.start not in skip and TASK_WORDS.search(tok.string)]


def test_the_word_check_sees_code_but_not_docs():
    source = '"""A door."""\n\n\ndef f(triangles):  # the door\n    """Open the cabinet."""\n    door_angle = "scalars/door"\n'
    assert task_words(source) == ["6: door_angle", '6: "scalars/door"']


def test_the_method_names_no_task():
    files = sorted((ROOT / "mpl").rglob("*.py"))
    assert len(files) > 20 and {"interfaces.py", "recording.py"} <= {f.name for f in files}
    assert {f.name: words for f in files if (words := task_words(f.read_text()))} == {}
