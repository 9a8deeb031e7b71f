"""A cached result is keyed by everything that decides it: outside code, the files it reads, its
config; and a key never gets a second value (a different result under it fails loudly)."""

import csv
import os
import pickle
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mpl.jobs import keys
from mpl.jobs.store import EpisodeStore, KeyConflict, PlanCache
from mpl.method.interfaces import Path as PlanPath
from tests.conftest import ROOT, run_py, stored_episodes

FIXTURE = ROOT / "tests" / "fixtures" / "cabinet.urdf"
#: Small runs; episode 0 is recorded, so it is run again each time and must reproduce its entry.
FAST = ("eval.n_envs=2", "eval.max_steps=40", "ensemble.size=2", "tracking.enabled=false", "eval.workers=1",
        "record.episodes=[0]")


def results(out: Path) -> list[tuple]:
    with (out / "episodes.csv").open() as f:
        return [(r["success"], r["steps"], r["distance_to_goal"], r["choices"], r["error"]) for r in csv.DictReader(f)]


def run(folder: Path, cache: Path, *overrides: str, env: dict | None = None) -> list[tuple]:
    """``run.py`` with ``FAST`` on ``cache``; its episodes' results."""
    if folder.exists():
        shutil.rmtree(folder)
    proc, out, _ = run_py(folder, *FAST, f"cache.dir={cache}", *overrides, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return results(out)


def assert_keyed_by(tmp_path: Path, edit, restore, *overrides: str, env: dict | None = None, changes: bool = True):
    """Run on a cache; ``edit()``: the same command on that cache equals a run on a fresh cache
    (and differs from the first where the edit ``changes`` the result); ``restore()``: the first
    numbers come back, from the cache, which kept them."""
    cache = tmp_path / "cache"
    first = run(tmp_path / "a", cache, *overrides, env=env)
    assert all(r[-1] == "" for r in first)
    kept = stored_episodes(cache)
    edit()
    edited = run(tmp_path / "b", cache, *overrides, env=env)
    assert edited == run(tmp_path / "c", tmp_path / "fresh", *overrides, env=env)
    assert stored_episodes(cache) == 2 * kept  # the edited run's episodes were misses, stored apart
    if changes:
        assert edited != first
    restore()
    assert run(tmp_path / "d", cache, *overrides, env=env) == first
    assert stored_episodes(cache) == 2 * kept  # served from the entries of the first run


OUTSIDE_TASK = '''
import numpy as np

from mpl.method.interfaces import Goal
from plugins.cabinet import CabinetDoorTask

from outside_skill.rules import TOLERANCE


class LenientDoor(CabinetDoorTask):
    """The cabinet door, its success test the package's own (``rules.TOLERANCE``)."""

    @property
    def goal(self) -> Goal:
        return Goal(object_joints=np.zeros(1), tolerance=TOLERANCE)
'''


@pytest.mark.slow
def test_a_change_of_an_outside_plugins_code_is_not_served_the_old_result(tmp_path):
    """The task lives in a package outside the project, found on the search path; its success test
    sits in another module of that package (an import of the plugin's own), which is edited."""
    package = tmp_path / "pkgs" / "outside_skill"
    (package / "conf" / "task").mkdir(parents=True)
    for init in (package / "__init__.py", package / "conf" / "__init__.py"):
        init.write_text("")
    (package / "tasks.py").write_text(OUTSIDE_TASK)
    (package / "conf" / "task" / "lenient_door.yaml").write_text(
        "defaults:\n  - cabinet_door\n  - _self_\n_target_: outside_skill.tasks.LenientDoor\n")
    rules = package / "rules.py"
    strict, lenient = "TOLERANCE = 0.05\n", "TOLERANCE = 1.6  # rad: beyond the open door, every episode succeeds at once\n"
    rules.write_text(strict)
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "pkgs"), "PYTHONDONTWRITEBYTECODE": "1"}
    assert_keyed_by(tmp_path, lambda: rules.write_text(lenient), lambda: rules.write_text(strict),
                    "hydra.searchpath=[pkg://outside_skill.conf]", "task=lenient_door", env=env)


def _heavier_leaf(path: Path) -> None:
    path.write_text(path.read_text().replace('<box size="0.025 0.32 0.46"/>', '<box size="0.12 0.32 0.46"/>'))


@pytest.mark.slow
def test_an_object_file_edited_in_place_is_not_served_the_old_result(tmp_path):
    urdf = tmp_path / "object.urdf"
    shutil.copy(FIXTURE, urdf)
    assert_keyed_by(tmp_path, lambda: _heavier_leaf(urdf), lambda: shutil.copy(FIXTURE, urdf),
                    f"task.object.urdf={urdf}", "task.object.joint=hinge")


@pytest.mark.slow
def test_a_mesh_the_object_file_names_is_part_of_the_key(tmp_path):
    """A visual mesh: no simulator reads it here, so the numbers stay; the key changes with its bytes."""
    urdf, mesh = tmp_path / "object.urdf", tmp_path / "meshes" / "leaf.stl"
    mesh.parent.mkdir()
    urdf.write_text(FIXTURE.read_text().replace(
        '<link name="leaf">', '<link name="leaf">\n    <visual><geometry><mesh filename="meshes/leaf.stl"/></geometry></visual>'))
    original = b"solid leaf\nendsolid leaf\n"
    mesh.write_bytes(original)
    assert keys.file_digest(mesh) in {keys.file_digest(p) for p in _assets(urdf)}
    assert_keyed_by(tmp_path, lambda: mesh.write_bytes(original.replace(b"leaf", b"door")), lambda: mesh.write_bytes(original),
                    f"task.object.urdf={urdf}", "task.object.joint=hinge", changes=False)


def _assets(urdf: Path) -> tuple[str, ...]:
    from plugins.cabinet import CabinetDoorTask

    return CabinetDoorTask({"depth": 0.4, "width": 0.35, "height": 0.8, "door_bottom": 0.3, "door_height": 0.5,
                            "door_thickness": 0.02}, (0.6, -0.4, 0.0), np.pi, 0.1, (0.02, 0.1), (0.2, 1.0), 0.05,
                           object={"urdf": str(urdf), "joint": "hinge"}).assets


def test_two_values_under_one_key_fail_loudly_naming_both(tmp_path):
    store = EpisodeStore(tmp_path, "k" * 20, lambda index, value: True, provenance=lambda: {"code": "abc", "config": "c1"})
    store.put_episode(0, {"steps": 40, "success": False})
    store.put_episode(0, {"steps": 40, "success": False})  # the same value again: kept, no error
    other = EpisodeStore(tmp_path, "k" * 20, lambda index, value: True, provenance=lambda: {"code": "def", "config": "c2"})
    with pytest.raises(KeyConflict) as err:
        other.put_episode(0, {"steps": 12, "success": True})
    message = str(err.value)
    assert f"cache key {'k' * 20}-0" in message and "code abc, config c1" in message and "code def, config c2" in message
    assert "pid" in message and "time" in message
    assert store.get_episode(0) == {"steps": 40, "success": False}  # never overwritten


class Plan:
    """A plan policy (what the plan cache holds); ``reference`` stands for what running it computes."""

    def __init__(self, joints: np.ndarray) -> None:
        self.path = PlanPath(joints, np.zeros((len(joints), 1)), np.zeros((len(joints), 7)))
        self.reference = None

    def locate(self, obs) -> int:
        return 0

    def enter(self, obs) -> None:
        self.reference = self.path.joints * 2

    def act(self, obs) -> np.ndarray:
        return self.path.joints[0]

    @property
    def phase(self) -> float:
        return 0.0


def test_a_plan_saved_again_after_it_ran_is_no_second_value(tmp_path):
    plans = PlanCache(tmp_path, "base", packages=(Plan.__module__.split(".")[0],))
    plan = Plan(np.zeros((3, 7)))
    plans.put("p" * 20, plan)
    plan.enter(None)  # it ran: it now carries its reference
    plans.put("p" * 20, plan)
    assert plans.get("p" * 20).reference is not None
    with pytest.raises(KeyConflict, match="already holds another result"):
        plans.put("p" * 20, Plan(np.ones((3, 7))))


@pytest.mark.slow
def test_a_recorded_episode_that_does_not_reproduce_its_entry_stops_the_job(tmp_path):
    """A recorded episode is run again and compared with its entry; here the entry was replaced by
    another result under the same key (as a key missing something would let happen)."""
    cache = tmp_path / "cache"
    run(tmp_path / "a", cache)
    (entry,) = [p for p in (cache / "episodes").rglob("*.pkl") if p.stem.endswith("-0")]
    with entry.open("rb") as f:
        meta, (record, episode) = pickle.load(f), pickle.load(f)
    record.steps += 1
    meta = {"identity": "0" * 20, "provenance": {"code": "other"}}
    with entry.open("wb") as f:
        pickle.dump(meta, f)
        pickle.dump((record, episode), f)
    proc, _, _ = run_py(tmp_path / "b", *FAST, f"cache.dir={cache}")
    assert proc.returncode != 0
    assert f"KeyConflict: cache key {entry.stem}" in proc.stderr and "code other" in proc.stderr, proc.stderr[-3000:]
    with entry.open("rb") as f:
        assert pickle.load(f) == meta  # kept


def test_a_step_key_holds_the_files_its_overrides_name_and_outside_code(tmp_path):
    model = tmp_path / "model.pt"
    model.write_bytes(b"weights 1")
    args = ["+experiment=train", f"train.dataset={model}"]
    before = keys.step_key("train", args, False, "p")
    model.write_bytes(b"weights 22")
    assert keys.step_key("train", args, False, "p") != before
    # A config folder on the search path naming an outside module: the pipeline's key follows the module.
    (tmp_path / "conf" / "task").mkdir(parents=True)
    (tmp_path / "conf" / "task" / "mine.yaml").write_text("_target_: outside_mod.Task\n")
    module = tmp_path / "outside_mod.py"
    script = f"from mpl.jobs import keys; print(keys.pipeline_key([{str(tmp_path / 'conf')!r}]))"
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}

    def pipeline() -> str:
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, cwd=ROOT, check=True)
        return done.stdout.strip()

    module.write_text("class Task: pass\n")
    first = pipeline()
    module.write_text("class Task:\n    threshold = 1\n")
    assert pipeline() != first
    module.write_text("class Task: pass\n")
    assert pipeline() == first
