"""The pipelines end to end at tiny sizes: the reproduction (the README's main job), transfer and
data efficiency.

Both share one folder, so the transfer pipeline reuses the SAPIEN collection and F2 training
that the reproduction made, as it would after ``+experiment=paper``."""

import csv
import json
import os
import re
import subprocess
from itertools import product

import numpy as np
import pytest

from mpl.jobs.steps import DONE, STEP_LOG, Step, run_steps
from mpl.method.dataset import Dataset
from tests.conftest import ROOT, run_py
from tests.test_sensors import needs_egl

TINY = ["paper.collect_envs=8", 'paper.overrides=["eval.n_envs=2","train.epochs=5"]', "paper.cores=2", "eval.workers=2"]
#: The paper's meta-policy sweep at two of its five uncertainties (12 jobs, not 30): ±10 cm, which
#: its claims single out, and one other, for the claims averaged over uncertainties.
PAPER = [*TINY, '+paper.step_overrides.meta_policy=["task.uncertainty=0.05,0.10"]']


pytestmark = pytest.mark.slow

#: The transfer pipeline reuses the reproduction's steps: both run in one pytest worker, in this order.
SHARED_FOLDER = pytest.mark.xdist_group("pipelines-shared-folder")


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    return tmp_path_factory.mktemp("pipelines")


@SHARED_FOLDER
def test_paper_pipeline_writes_its_report_and_reuses_finished_steps(shared):
    proc, _, _ = run_py(shared, "+experiment=paper", f"paper.root={shared / 'paper'}", *PAPER)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = (shared / "paper" / "cabinet_door" / "report.md").read_text()
    for heading in ("## 1. Plan ensembles and the progress rule", "## 2. Learning a meta-policy"):
        assert heading in report
    assert "multi/progress/random" in report and "LearnedF2" in report and "RandNoProgress" in report
    claims = re.findall(r"^- .*: \*\*(holds|does not hold|a tie)\*\*\.$", report, re.M)
    assert len(claims) == 10  # 3 of the ablation, 7 of the meta-policy sweep
    assert re.search(r"fixed [0-9.]+ -> [0-9.]+, [+-][0-9.]+ \[[+-][0-9.]+, [+-][0-9.]+\] \((holds|does not hold|a tie)\)", report)
    assert (shared / "paper" / "cabinet_door" / "ablation.png").stat().st_size > 1000
    # in 2 cores: the ablation and the collection (2 workers each) one after another, the two
    # trainings (1 core each) side by side, each with its output in its folder's step.log, whose
    # last lines were printed when it ended
    folders = {f.name.rsplit("-", 1)[0]: f for f in (shared / "paper" / "cabinet_door").iterdir() if f.is_dir()}
    assert not (folders["collect"] / STEP_LOG).exists() and not (folders["ablation"] / STEP_LOG).exists()
    assert "trained best-F1" in (folders["train_f1"] / STEP_LOG).read_text() and "[train_f1] done after" in proc.stdout
    # paper.step_overrides.meta_policy reached that step alone: 6 methods (4 and the two that read the truth) x its 2
    # uncertainties; the hindsight ceiling's rows say how often some plan alone succeeds
    meta = [json.loads(f.read_text()) for f in folders["meta_policy"].glob("*/summary.json")]
    assert sorted({m["uncertainty"] for m in meta}) == [0.05, 0.1] and len(meta) == 12
    assert {m["method"] for m in meta if "any_plan_succeeds" in m} == {"Hindsight (ceiling)"}
    assert "task.uncertainty=0.05,0.10" not in json.loads((folders["ablation"] / DONE).read_text())["cmd"]
    again, _, _ = run_py(shared, "+experiment=paper", f"paper.root={shared / 'paper'}", *PAPER)
    assert again.returncode == 0, again.stderr[-3000:]
    assert again.stdout.count("reusing") == 5
    # Comparing where the sweep ran nothing is one error, and the report stays as it was.
    written = (shared / "paper" / "cabinet_door" / "report.md").stat().st_mtime_ns
    elsewhere, _, _ = run_py(shared, "+experiment=paper", f"paper.root={shared / 'paper'}", *PAPER, "paper.compare_at=0.02")
    assert elsewhere.returncode == 2 and "Traceback" not in elsewhere.stderr
    assert "mpl: bad configuration: paper.compare_at=0.02 is no task.uncertainty the sweep it compares ran: 0.05, 0.1" \
        in elsewhere.stderr
    assert (shared / "paper" / "cabinet_door" / "report.md").stat().st_mtime_ns == written


def test_a_step_that_fails_beside_another_raises_once_the_other_has_finished(tmp_path):
    ok = Step("ok", ["eval.n_envs=1", "ensemble.size=1", "tracking.enabled=false", f"cache.dir={tmp_path / 'cache'}"])
    bad = Step("bad", ["eval.n_envs=0"])  # out of range: refused before any work
    with pytest.raises(subprocess.CalledProcessError):
        run_steps([bad, ok], tmp_path, "version", cores=2, workers=1)
    (ok_folder,), (bad_folder,) = tmp_path.glob("ok-*"), tmp_path.glob("bad-*")
    assert (ok_folder / DONE).is_file()  # kept: a rerun reuses it
    assert not (bad_folder / DONE).exists() and "eval.n_envs" in (bad_folder / STEP_LOG).read_text()


@SHARED_FOLDER
def test_transfer_pipeline_evaluates_every_model_in_every_simulator(shared):
    proc, _, _ = run_py(shared, "+experiment=transfer", f"paper.root={shared / 'paper'}", *TINY)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.count("reusing") == 2  # the paper's SAPIEN collection and F2 training
    report = (shared / "paper" / "cabinet_door" / "transfer_report.md").read_text()
    for policy in ("RandProgress", "LearnedF2-sapien", "LearnedF2-mujoco", "LearnedF2-pybullet"):
        cell = r"[0-9.]+ ± [0-9.]+ / [0-9.]+ / [0-9.]+"
        assert re.search(rf"\| {policy} \| {cell} \| {cell} \| {cell} \|", report)
        assert re.search(rf"\| {policy} \| [0-9.]+ \| [0-9.]+ \| [0-9.]+ \|$", report, re.M)  # the 3 x 3 matrix's row
    assert report.count("gap ") == 6


def test_the_paper_pipeline_runs_every_step_on_the_chosen_skill(tmp_path):
    """``skill=drawer_close``: every step's command carries the drawer's task and planner, and the
    report (in the skill's own folder) says so, in the drawer's unit."""
    root = tmp_path / "paper"
    proc, _, _ = run_py(tmp_path, "+experiment=paper", "skill=drawer_close", f"paper.root={root}", *PAPER)
    assert proc.returncode == 0, proc.stderr[-3000:]
    steps = [json.loads(done.read_text())["cmd"] for done in (root / "drawer_close").glob("*/DONE")]
    assert len(steps) == 5 and all("task=drawer_close" in cmd and "planner=drawer_push" in cmd for cmd in steps)
    report = (root / "drawer_close" / "report.md").read_text()
    assert "Skill: Close a cabinet's drawer by pushing it shut" in report and "Distance to goal (m)" in report
    assert not (root / "cabinet_door").exists()


@needs_egl
def test_the_image_pipeline_trains_f3_and_sweeps_it_in_each_renderer(tmp_path):
    """``+experiment=images`` at a tiny size and one uncertainty: in MuJoCo and PyBullet a
    collection with the camera, F1, F2 and F3 trained on it, and LearnedF3 beside the others."""
    root = tmp_path / "paper"
    tiny = ["paper.collect_envs=6", 'paper.overrides=["eval.n_envs=2","train.epochs=3","task.uncertainty=0.1"]']
    camera = ["sensors.position=[0.3,0.7,1.6]", "sensors.look_at=[0.5,-0.3,0.4]"]
    framing = "paper.camera=[" + ",".join(f'"{c}"' for c in camera) + "]"
    proc, _, _ = run_py(tmp_path, "+experiment=images", f"paper.root={root}", framing, *tiny)
    assert proc.returncode == 0, proc.stderr[-3000:]
    commands = {done.parent.name.rsplit("-", 1)[0]: json.loads(done.read_text())["cmd"] for done in root.glob("*/*/DONE")}
    assert sorted(commands) == sorted([f"{step}_{sim}" for sim in ("mujoco", "pybullet") for step in
                                       ("collect", "train_f1", "train_f2", "train_f3", "meta_policy")])
    assert all("sensors=depth" in commands[f"collect_{sim}"] for sim in ("mujoco", "pybullet"))
    # The camera's own overrides reach the steps with a camera and no other (a training has none to set).
    assert all((set(camera) <= set(cmd)) == step.startswith(("collect", "meta_policy")) for step, cmd in commands.items())
    report = (root / "cabinet_door" / "images_report.md").read_text()
    assert "## mujoco" in report and "## pybullet" in report and report.count("| F3 | 175 + image |") == 2
    assert len(re.findall(r"^\| LearnedF3 \| [0-9.]+ ± [0-9.]+ \|$", report, re.M)) == 2
    verdict = r"\*\*(holds|does not hold|a tie)\*\*\.$"
    assert len(re.findall(r"^- LearnedF3 beats LearnedF2 at ±10 cm: [0-9.]+ -> [0-9.]+, .*: " + verdict, report, re.M)) == 2
    assert len(re.findall(r"^- LearnedF3 reaches the goal 0.99 at ±10 cm: .*: " + verdict, report, re.M)) == 2
    assert report.count("How the failed episodes ended at ±10 cm (of each method's 2):") == 2  # per simulator


def test_the_data_efficiency_pipeline_trains_on_each_size_and_tabulates_its_success(tmp_path):
    """Sizes 3 and 4 of a 4-episode collection, the average of 2 networks (one network: the baselines
    pipeline's test), on the choices and on the probes too: each model is trained on its first
    episodes' samples only (validated on their choices), kept out of the registry, evaluated, and
    in the report; a second run reuses every step."""
    args = ("+experiment=data_efficiency", f"paper.root={tmp_path / 'paper'}", "paper.collect_envs=4", "paper.episodes=[3,4]",
            "paper.members=[2]", "paper.probes=[false,true]", 'paper.overrides=["eval.n_envs=4","train.epochs=5"]')
    proc, _, db = run_py(tmp_path, *args)
    assert proc.returncode == 0, proc.stderr[-3000:]
    root = tmp_path / "paper" / "cabinet_door"
    report = (root / "data_efficiency_report.md").read_text()
    (data,) = root.glob("collect-*/dataset.npz")
    dataset = Dataset.load(data)
    episodes = dataset.arrays["episode"]
    trained = {}
    for (n, members, probes), method in zip(product((3, 4), (2,), (False, True)), ["LearnedF2 x2", "LearnedF2 x2 +probes"] * 2):
        size = f"{n}ep" + (f"_x{members}" if members > 1 else "") + ("_probes" if probes else "")
        (train,) = root.glob(f"train_f2_{size}-*")
        summary = trained[n, members, probes] = json.loads((train / "summary.json").read_text())
        choices = int(np.isin(episodes[dataset.choices], range(n)).sum())
        assert summary["n_episodes"] == n and summary["members"] == members == len(summary["member_val_losses"])
        if probes:  # the same split, validated on the same choices; trained on the probes too
            plain = trained[n, members, False]
            assert summary["n_val"] == plain["n_val"] and summary["n_train"] > plain["n_train"] and summary["probes"]
        else:
            assert summary["n_train"] + summary["n_val"] == choices and not summary["probes"]
        (evaluation,) = root.glob(f"eval_f2_{size}-*")
        assert f"models.f2={train / 'model.pt'}" in json.loads((evaluation / "DONE").read_text())["cmd"]
        samples = summary["n_train"] + summary["n_val"]
        assert re.search(rf"^\| {re.escape(method)} \| {n} \| {samples} \(\d+ / \d+\) \| [0-9.]+ \([0-9.]+\) \| [0-9.]+ ± [0-9.]+ \|",
                         report, re.M), (method, n)
    assert "| RandProgress (no learning) | 0 | - | - |" in report
    assert re.search(r"with 250 training episodes or fewer: \*\*(met|not met)\*\*", report)
    claim = (r"^- LearnedF2 x2 \+probes beats LearnedF2 x2 with [34] episodes: [0-9.]+ -> [0-9.]+, "
             r".*\*\*(holds|does not hold|a tie)\*\*\.$")
    assert len(re.findall(claim, report, re.M)) == 2
    assert (root / "data_efficiency.png").stat().st_size > 1000
    from mlflow import MlflowClient
    assert MlflowClient(f"sqlite:///{db}").search_registered_models() == []  # the subsets' models are not mpl-best-f2
    written = (root / "data_efficiency_report.md").stat().st_mtime_ns
    # again, with overrides for a step it does not have: every step reused, then one error, no report
    again, _, _ = run_py(tmp_path, *args, '+paper.step_overrides.eval_f2_5ep=["eval.n_envs=1"]')
    assert again.returncode == 2 and "Traceback" not in again.stderr
    assert "mpl: bad configuration: paper.step_overrides names no step of this pipeline: eval_f2_5ep (its steps: collect," in again.stderr
    assert again.stdout.count("reusing") == 10  # the collection, RandProgress, 4 trainings and their 4 evaluations
    assert (root / "data_efficiency_report.md").stat().st_mtime_ns == written


def test_the_baselines_pipeline_puts_every_method_in_one_table(tmp_path):
    """``+experiment=baselines`` at a tiny size: the paper's collection and trainings, the ensemble
    methods (the hindsight ceiling and the nearest hypothesis with them), SAC, PPO and BC on the same test environments
    at ±0 and at ``paper.compare_at`` (±5 cm here)."""
    root = tmp_path / "paper"
    rl = '+paper.step_overrides.rl=["rl.timesteps=128","+rl.hyperparameters.ppo.n_steps=64","+rl.hyperparameters.ppo.batch_size=32"]'
    bc = '+paper.step_overrides.bc=["bc.episodes=6","bc.epochs=3"]'
    sizes = ["paper.collect_envs=4", "paper.episodes=[3,4]", "paper.members=[1]", "paper.probes=[false]",
             'paper.overrides=["eval.n_envs=4","train.epochs=3"]']
    proc, _, _ = run_py(tmp_path, "+experiment=baselines", f"paper.root={root}", "paper.compare_at=0.05", *sizes, rl, bc)
    assert proc.returncode == 0, proc.stderr[-3000:]
    commands = {done.parent.name.rsplit("-", 1)[0]: json.loads(done.read_text())["cmd"] for done in root.glob("*/*/DONE")}
    assert sorted(commands) == ["bc", "collect", "eval_f2_3ep", "eval_f2_4ep", "eval_rand_progress", "methods", "rl",
                                "train_f1", "train_f2", "train_f2_3ep", "train_f2_4ep"]
    assert "rl.timesteps=128" in commands["rl"] and "rl.timesteps=128" not in commands["bc"]
    assert all("task.uncertainty=0.0,0.05" in commands[sweep] for sweep in ("methods", "rl", "bc"))
    (collection,) = (root / "cabinet_door").glob("collect-*")
    with (collection / "episodes.csv").open() as f:
        budget = sum(int(row["steps"]) for row in csv.DictReader(f))  # the skill's own experience
    assert commands["rl"].index(f"rl.timesteps={budget}") < commands["rl"].index("rl.timesteps=128")  # which wins
    report = (root / "cabinet_door" / "baselines_report.md").read_text()
    for method in ("Hindsight \\(ceiling\\)", "Nearest hypothesis", "LearnedF2", "LearnedF1", "RandProgress", "rl/sac", "rl/ppo", "BC"):
        assert re.search(rf"^\| {method} \| [0-9.]+ ± [0-9.]+ / [0-9.]+ \| [0-9.]+ ± [0-9.]+ / [0-9.]+ \|$", report, re.M), method
    assert len(re.findall(r"^- LearnedF2 beats .* at ±5 cm: .*\*\*(holds|does not hold|a tie)\*\*\.$", report, re.M)) == 7
    assert "How the failed episodes ended at ±5 cm (of each method's 4):" in report
    endings = report.split("How the failed episodes ended")[1].split("\n\n")[1]
    assert "| LearnedF2 | " in endings and "| rl/ppo |" not in endings  # the plans' episodes: RL's have no ending
    assert "## Data efficiency" in report and re.search(r"^\| LearnedF2 \| 3 \| \d+ \(\d+ / \d+\) \|", report, re.M)
    assert (root / "cabinet_door" / "data_efficiency.png").stat().st_size > 1000


def test_a_method_from_an_outside_package_is_named_by_its_label_in_the_meta_policy_report(tmp_path):
    """``paper.methods=[first_plan]`` (a selector and method of tests/plugin_example, found through
    the search path): the meta-policy sweep runs it, and the report's tables and claims name it by
    its label, FirstPlan, against the configured ``paper.against``."""
    root = tmp_path / "paper"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "tests" / "plugin_example")}
    proc, _, _ = run_py(tmp_path, "+experiment=paper", "hydra.searchpath=[pkg://mpl_example_plugin.conf]", f"paper.root={root}",
                        "paper.methods=[first_plan]", "paper.against=[rand_progress]", "paper.collect_envs=2",
                        'paper.overrides=["eval.n_envs=2","train.epochs=2"]', "eval.workers=1",
                        '+paper.step_overrides.meta_policy=["task.uncertainty=0.05,0.10"]', env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = (root / "cabinet_door" / "report.md").read_text()
    assert len(re.findall(r"^\| FirstPlan \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \|$", report, re.M)) == 3  # success, steps, distance
    verdict = r"\*\*(holds|does not hold|a tie)\*\*\.$"
    assert re.search(r"^- FirstPlan beats RandProgress \(success\): at ±10 cm [0-9.]+ -> [0-9.]+, .* " + verdict, report, re.M)
    assert "about 40% higher success than the non-learning baseline\" (FirstPlan against RandProgress at ±10 cm" in report
    assert "- Best method at ±10 cm: FirstPlan (" in report or "- Best method at ±10 cm: RandProgress (" in report
    assert "LearnedF" not in report and "RandNoProgress" not in report


def test_a_method_the_pipeline_cannot_find_is_one_error_before_any_step(tmp_path):
    proc, _, _ = run_py(tmp_path, "+experiment=paper", f"paper.root={tmp_path / 'paper'}", "paper.methods=[first_plan]")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "mpl: bad configuration: paper.methods: In 'config': Could not find 'method/first_plan' Available options in 'method': " \
           "hindsight learned_f1 learned_f2" in proc.stderr and not (tmp_path / "paper" / "cabinet_door").exists()
