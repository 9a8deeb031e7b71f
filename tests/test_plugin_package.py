"""An outside plugin package, installed with pip, adds its options to mpl by being installed:
``tests/plugin_example`` (a selector, and a skill with its own task and planner options) is found
through its SearchPathPlugin by ``run.py --help``, a run, a 2-worker sweep and a Ray sweep, with no
``hydra.searchpath`` typed. A ``hydra.searchpath`` typed by hand still works."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from tests.conftest import ROOT, run_command, run_py
from tests.test_ray import netns  # noqa: F401 - the fixture
from tests.test_run import episodes

PLUGIN = ROOT / "tests" / "plugin_example"
pytestmark = pytest.mark.xdist_group("plugin_package")  # one worker installs the package once


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """``tests/plugin_example`` pip-installed into a folder of its own (built from a copy, so that
    the build leaves nothing in the project); that folder alone goes on PYTHONPATH."""
    tmp = tmp_path_factory.mktemp("plugin_package")
    source, target = tmp / "source", tmp / "site"
    shutil.copytree(PLUGIN, source, ignore=shutil.ignore_patterns("__pycache__", "build", "*.egg-info"))
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "--target", str(target),
                    str(source)], check=True, capture_output=True, text=True, timeout=300)
    assert (target / "hydra_plugins" / "mpl_example_plugin" / "__init__.py").is_file()
    assert not (target / "hydra_plugins" / "__init__.py").exists()  # a namespace package, shared with other plugins
    return target


def env_with(path: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(path)}


def test_help_lists_the_installed_packages_options(installed):
    proc = subprocess.run([sys.executable, str(ROOT / "run.py"), "--help"], capture_output=True, text=True, timeout=120,
                          env=env_with(installed))
    assert proc.returncode == 0, proc.stderr
    assert "selector: first_plan, hindsight, mlp, oracle, random" in proc.stdout
    assert ("skill: door_close, door_open, door_open_grasp, door_open_modes, drawer_close, drawer_close_modes, drawer_open, "
            "short_drawer_close") in proc.stdout
    assert "short_drawer_push" in proc.stdout and "short_drawer" in proc.stdout.split("task:")[1]


def test_mpls_own_listings_see_the_installed_packages_options(installed):
    """What mpl lists of a group (the options named in its errors, the Gymnasium skills) reads Hydra's search path."""
    code = ("import json, gymnasium, mpl.gym; from mpl.jobs.components import _options; from mpl.gym.env import skills; "
            "print(json.dumps([_options('selector'), skills(), 'mpl/ShortDrawerClose-v0' in gymnasium.registry]))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT, env=env_with(installed))
    assert proc.returncode == 0, proc.stderr
    selectors, skills, registered = json.loads(proc.stdout.strip().splitlines()[-1])
    assert selectors["first_plan"] == "mpl_example_plugin.selectors.FirstPlan" and "random" in selectors
    assert "short_drawer_close" in skills and "door_close" in skills and registered


def test_a_run_uses_the_installed_selector(tmp_path, installed):
    proc, out, _ = run_py(tmp_path, "selector=first_plan", "eval.n_envs=1", "ensemble.size=3", "eval.workers=1",
                          env=env_with(installed))
    assert proc.returncode == 0, proc.stderr
    assert set(episodes(out)[0]["choices"].split()) == {"0"}
    assert "multi/progress/first_plan" in json.loads((out / "summary.json").read_text())["breakdown"]


def test_a_two_worker_sweep_runs_the_installed_skill(tmp_path, installed):
    """Task, planner and skill preset from the package: no change to mpl/ or the worlds."""
    proc, sweep, _ = run_py(tmp_path, "skill=short_drawer_close", "+experiment=ablation", "eval.n_envs=2", "eval.workers=2",
                            "eval.max_steps=60", "tracking.enabled=false", multirun=True, env=env_with(installed))
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = json.loads((sweep / "sweep_summary.json").read_text())["rows"]
    assert len(rows) == 4 and all(r["n_episodes"] == 2 for r in rows)
    job = (sweep / "0" / ".hydra" / "config.yaml").read_text()
    assert "plugins.drawer.DrawerCloseTask" in job and "initial_opening: 0.2" in job and "push_past: 0.012" in job
    assert all(r["mean_distance_to_goal"] <= 0.2 + 1e-6 for r in rows)


@pytest.mark.slow
def test_a_ray_sweep_uses_the_installed_selector(tmp_path, installed, netns):  # noqa: F811
    """The Ray launcher's jobs and their Ray episodes import the package in Ray's worker processes."""
    ray_tmp = Path(tempfile.mkdtemp(prefix="mplray-", dir="/tmp"))  # Ray's socket paths must stay short
    cmd, sweep, _ = run_command(
        tmp_path, "selector=first_plan", "ensemble.size=2,3", "eval.n_envs=2", "eval.workers=2", "tracking.enabled=false",
        "hydra/launcher=ray", "hydra.launcher.ray.init.address=local", f"+hydra.launcher.ray.init._temp_dir={ray_tmp}",
        "+hydra.launcher.ray.remote.num_cpus=0.5", "executor=ray", "executor.num_cpus=0.5", multirun=True,
    )
    try:
        proc = subprocess.run(["ip", "netns", "exec", netns, *cmd], capture_output=True, text=True, timeout=600,
                              cwd=tmp_path, env=env_with(installed))
    finally:
        shutil.rmtree(ray_tmp, ignore_errors=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    for job in ("0", "1"):
        assert all(set(row["choices"].split()) == {"0"} for row in episodes(sweep / job))
        assert json.loads((sweep / job / "summary.json").read_text())["n_episodes"] == 2


def test_a_search_path_typed_by_hand_still_finds_a_package_that_is_not_installed(tmp_path):
    """Only the package's module on PYTHONPATH (no SearchPathPlugin): found with ``hydra.searchpath``, not without."""
    shutil.copytree(PLUGIN / "mpl_example_plugin", tmp_path / "importable" / "mpl_example_plugin",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = env_with(tmp_path / "importable")
    missing, _, _ = run_py(tmp_path / "without", "selector=first_plan", "eval.n_envs=1", env=env)
    assert missing.returncode != 0 and "Could not find 'selector/first_plan'" in missing.stderr
    proc, out, _ = run_py(tmp_path / "with", "hydra.searchpath=[pkg://mpl_example_plugin.conf]", "selector=first_plan",
                          "eval.n_envs=1", "ensemble.size=2", "eval.workers=1", env=env)
    assert proc.returncode == 0, proc.stderr
    assert set(episodes(out)[0]["choices"].split()) == {"0"}
