"""``+experiment=objects``: the method on each object in each simulator, against its skill's generated object."""

import re

import pytest

from tests.conftest import run_py
from tests.test_pipelines import TINY


@pytest.mark.slow
def test_objects_pipeline_tables_each_object_beside_its_skills_generated_object(tmp_path):
    root = tmp_path / "paper"
    proc, _, _ = run_py(tmp_path, "+experiment=objects", f"paper.root={root}", "paper.objects=[robosuite_door]",
                        "paper.simulators=[mujoco]", *TINY)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = (root / "cabinet_door" / "objects_report.md").read_text()
    assert "## mujoco" in report and "## sapien" not in report
    cells = {row[0]: row for row in (line.strip("| ").split(" | ") for line in report.splitlines())
             if row[0] in ("generated_door_close", "robosuite_door")}
    assert set(cells) == {"generated_door_close", "robosuite_door"}
    for row in cells.values():  # skill, true pose, 4 arms, LearnedF2, its difference, the episode time and its ratio
        assert row[1] == "door_close" and len(row) == 11
        assert all(0 <= float(v) <= 1 for v in row[2:8])
        assert re.fullmatch(r"[+-][0-9.]+ \[[+-][0-9.]+, [+-][0-9.]+\]: (holds|does not hold|a tie)", row[8])
    assert float(cells["robosuite_door"][9]) > 0 and cells["generated_door_close"][10] == "x1.00"  # its own skill's reference
    assert (root / "cabinet_door" / "objects.png").stat().st_size > 1000
    folders = {f.name.rsplit("-", 1)[0] for f in (root / "cabinet_door").iterdir() if f.is_dir()}
    assert folders == {f"{step}_{row}_mujoco" for step in ("single", "ablation", "collect", "train", "learned")
                       for row in ("generated_door_close", "robosuite_door")}


@pytest.mark.parametrize("override,message", [
    ("paper.objects=[robosuite_door,nope]", "paper.objects: no object= option nope; the options: kitchen_left_door, "),
    ("paper.simulators=[mujoco,gazebo]", "paper.simulators: no simulator= option gazebo; the options: mujoco, pybullet, sapien"),
    ("paper.simulators=[]", "paper.simulators must name at least one simulator= option, got []"),
    ("paper.simulators=[mujoco,mujoco]", "paper.simulators: each simulator= option once, got ['mujoco', 'mujoco']"),
])
def test_an_unknown_object_or_simulator_is_refused_before_any_step(tmp_path, override, message):
    _refused(tmp_path, "objects", override, message)


@pytest.mark.parametrize("override,message", [
    ("paper.simulators=[mujoco]", "paper.simulators: 2 or more simulator= options, got ['mujoco']; the options: "),
    ("paper.simulators=[mujoco,gazebo]", "paper.simulators: no simulator= option gazebo; the options: mujoco, pybullet, sapien"),
])
def test_the_transfer_pipeline_takes_its_simulators_from_the_config(tmp_path, override, message):
    _refused(tmp_path, "transfer", override, message)


def _refused(tmp_path, experiment, override, message):
    root = tmp_path / "paper"
    proc, out, _ = run_py(tmp_path, f"+experiment={experiment}", f"paper.root={root}", override)
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr and not root.exists()
