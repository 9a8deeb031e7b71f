"""The pipelines end to end at tiny sizes: the reproduction (the README's main job) and transfer.

Both share one folder, so the transfer pipeline reuses the SAPIEN collection and F2 training
that the reproduction made, as it would after ``+experiment=paper``."""

import re

import pytest

from tests.conftest import run_py

TINY = ["paper.collect_envs=8", 'paper.overrides=["eval.n_envs=2","train.epochs=5"]']


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    return tmp_path_factory.mktemp("pipelines")


def test_paper_pipeline_writes_its_report_and_reuses_finished_steps(shared):
    proc, _, _ = run_py(shared, "+experiment=paper", f"paper.root={shared / 'paper'}", *TINY)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = (shared / "paper" / "report.md").read_text()
    for heading in ("## 1. Plan ensembles and the progress rule", "## 2. Learning a meta-policy"):
        assert heading in report
    assert "multi/progress/random" in report and "LearnedF2" in report and "RandNoProgress" in report
    assert len(re.findall(r"\*\*(holds|does not hold)\*\*", report)) >= 5
    assert (shared / "paper" / "ablation.png").stat().st_size > 1000
    again, _, _ = run_py(shared, "+experiment=paper", f"paper.root={shared / 'paper'}", *TINY)
    assert again.returncode == 0, again.stderr[-3000:]
    assert again.stdout.count("reusing") == 5


def test_transfer_pipeline_evaluates_every_model_in_every_simulator(shared):
    proc, _, _ = run_py(shared, "+experiment=transfer", f"paper.root={shared / 'paper'}", *TINY)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.count("reusing") == 2  # the paper's SAPIEN collection and F2 training
    report = (shared / "paper" / "transfer_report.md").read_text()
    for policy in ("RandProgress", "LearnedF2-sapien", "LearnedF2-mujoco"):
        assert re.search(rf"\| {policy} \| [0-9.]+ ± [0-9.]+ / [0-9.]+ / [0-9.]+ \| [0-9.]+ ± ", report)
    assert report.count("gap ") == 2
