"""Sweeps on Ray: the Hydra Ray launcher with episodes as Ray tasks, on a local cluster that
lives in a network namespace of its own (only loopback up), so no traffic leaves the machine.
Where namespaces cannot be made (not root, no iproute2), the test skips and says why."""

import json
import os
import shutil
import subprocess
import tempfile
import uuid
from pathlib import Path

import pytest

from tests.conftest import run_command, run_py

METRICS = ("n_episodes", "success_rate", "mean_steps", "mean_distance_to_goal", "std_distance_to_goal")


def _namespace_problem() -> str | None:
    if shutil.which("ip") is None:
        return "the `ip` tool (iproute2) is not installed"
    if os.geteuid() != 0:
        return "making a network namespace needs root"
    return None


@pytest.fixture
def netns():
    problem = _namespace_problem()
    if problem:
        pytest.skip(f"no network namespace for a loopback-only Ray cluster: {problem}")
    name = f"mpl-{uuid.uuid4().hex[:8]}"
    made = subprocess.run(["ip", "netns", "add", name], capture_output=True, text=True)
    if made.returncode != 0:
        pytest.skip(f"cannot make a network namespace here: {made.stderr.strip()}")
    try:
        subprocess.run(["ip", "netns", "exec", name, "ip", "link", "set", "lo", "up"], check=True)
        yield name
    finally:
        subprocess.run(["ip", "netns", "del", name], check=False)


def summaries(sweep):
    return {job: {k: json.loads((sweep / job / "summary.json").read_text())[k] for k in METRICS} for job in ("0", "1")}


def test_ray_launcher_and_ray_episodes_match_the_local_run(tmp_path, netns):
    sweep = ("ensemble.size=1,2", "eval.n_envs=3", "tracking.enabled=false", "eval.workers=2")
    ray_tmp = Path(tempfile.mkdtemp(prefix="mplray-", dir="/tmp"))  # Ray's socket paths must stay short
    cmd, ray_out, _ = run_command(
        tmp_path / "on_ray", *sweep, "hydra/launcher=ray", "hydra.launcher.ray.init.address=local",
        f"+hydra.launcher.ray.init._temp_dir={ray_tmp}", "+hydra.launcher.ray.remote.num_cpus=0.5",
        "executor=ray", "executor.num_cpus=0.5", multirun=True,
    )
    on_ray = subprocess.run(["ip", "netns", "exec", netns, *cmd], capture_output=True, text=True, timeout=600)
    assert on_ray.returncode == 0, on_ray.stderr[-3000:]
    local, local_out, _ = run_py(tmp_path / "local", *sweep, multirun=True)
    assert local.returncode == 0, local.stderr
    assert summaries(ray_out) == summaries(local_out)
    leftover = subprocess.run(["pgrep", "-f", str(ray_tmp)], capture_output=True, text=True).stdout.split()
    shutil.rmtree(ray_tmp, ignore_errors=True)
    assert leftover == [], "Ray processes outlived the sweep"
