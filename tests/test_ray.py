"""Sweeps on Ray: the Hydra Ray launcher with episodes as Ray tasks, on a local cluster that
lives in a network namespace of its own (only loopback up), so no traffic leaves the machine.
Where namespaces cannot be made (not root, no iproute2), the test skips and says why."""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import uuid
from contextlib import contextmanager
from pathlib import Path

import psutil
import pytest
from mlflow import MlflowClient

from mpl.jobs.reaper import reap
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


def summaries(sweep, key=METRICS):
    return {job: {k: json.loads((sweep / job / "summary.json").read_text())[k] for k in key} for job in ("0", "1")}


@pytest.mark.slow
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


@pytest.mark.slow
def test_a_sweeps_jobs_share_one_ray_instance_and_it_ends_with_them(tmp_path, netns):
    """``-m ... executor=ray``: Hydra runs the jobs one after another in one process, and all use
    the Ray instance (and the actors) the first one started, which ends with the process. Starting
    Ray for each job cost each job seconds."""
    sweep = ("ensemble.size=1,2,3", "eval.n_envs=3", "tracking.enabled=false", "eval.workers=2")
    ray_tmp = Path(tempfile.mkdtemp(prefix="mplray-", dir="/tmp"))  # Ray's socket paths must stay short
    cmd, ray_out, _ = run_command(tmp_path / "on_ray", *sweep, "executor=ray", "executor.num_cpus=0.5",
                                  f"executor.temp_dir={ray_tmp}", multirun=True)
    on_ray = subprocess.run(["ip", "netns", "exec", netns, *cmd], capture_output=True, text=True, timeout=600)
    assert on_ray.returncode == 0, on_ray.stderr[-3000:]
    leftover = subprocess.run(["pgrep", "-f", str(ray_tmp)], capture_output=True, text=True).stdout.split()
    shutil.rmtree(ray_tmp, ignore_errors=True)
    assert on_ray.stderr.count("Started a local Ray instance") == 1, on_ray.stderr[-3000:]
    assert leftover == [], "Ray processes outlived the sweep"
    local, local_out, _ = run_py(tmp_path / "local", *sweep, multirun=True)
    assert local.returncode == 0, local.stderr
    assert summaries(ray_out) == summaries(local_out)


@pytest.mark.slow
def test_a_later_job_with_smaller_actors_does_not_wait_for_an_earlier_jobs_idle_ones(tmp_path, netns):
    """The first job's two actors take every CPU of the local instance; the second job's actors are
    of another size. The idle ones must go, or the second job's second actor never gets a CPU."""
    cpus = os.cpu_count()
    sweep = (f"executor.num_cpus={cpus / 2},{cpus / 4}", "eval.n_envs=4", "tracking.enabled=false", "eval.workers=2",
             "cache.episodes=false")  # the second job runs its episodes, not the first job's from the cache
    ray_tmp = Path(tempfile.mkdtemp(prefix="mplray-", dir="/tmp"))  # Ray's socket paths must stay short
    cmd, ray_out, _ = run_command(tmp_path / "on_ray", *sweep, "executor=ray", f"executor.temp_dir={ray_tmp}", multirun=True)
    try:
        on_ray = subprocess.run(["ip", "netns", "exec", netns, *cmd], capture_output=True, text=True, timeout=120)
    finally:
        reap(str(ray_tmp), spare=set())
        shutil.rmtree(ray_tmp, ignore_errors=True)
    assert on_ray.returncode == 0, on_ray.stderr[-3000:]
    assert [json.loads((ray_out / job / "summary.json").read_text())["n_episodes"] for job in ("0", "1")] == [4, 4]


RAY = str(Path(sys.executable).with_name("ray"))
HEAD_PORT = 6379  # the namespace's own loopback: no other cluster can hold it


def start_node(netns: str, log: Path, *args: str, env: dict | None = None) -> subprocess.Popen:
    """``ray start --block`` inside ``netns``; returns once the node is up (its processes are children of it)."""
    with log.open("w") as out:
        node = subprocess.Popen(["ip", "netns", "exec", netns, RAY, "start", "--block", "--disable-usage-stats", *args],
                                stdout=out, stderr=subprocess.STDOUT, env=env)
    deadline = time.time() + 90
    while "Ray runtime started" not in log.read_text():
        assert node.poll() is None and time.time() < deadline, log.read_text()[-2000:]
        time.sleep(0.5)
    return node


def kill_tree(node: subprocess.Popen) -> int:
    """SIGKILL ``node`` and every process under it, as a machine that vanishes would; returns how many."""
    tree = [psutil.Process(node.pid), *psutil.Process(node.pid).children(recursive=True)]
    for proc in tree:
        try:
            proc.send_signal(signal.SIGKILL)
        except psutil.NoSuchProcess:
            pass
    node.wait()
    return len(tree)


#: The head declares a node dead after 3 missed health checks 1 s apart (default 5 at 3 s), so that
#: fewer replacement actors land on the dead node before the head knows it is gone.
HEALTH_CHECKS = {"RAY_health_check_period_ms": "1000", "RAY_health_check_failure_threshold": "3"}


@contextmanager
def two_node_cluster(netns: str, logs: Path):
    """A head (one CPU, and resource ``head`` for the sweep's jobs) and a worker node (two CPUs), each
    under a short temp folder of its own; stopped in the end whatever happened."""
    root = Path(tempfile.mkdtemp(prefix="mplc-", dir="/tmp"))  # Ray's socket paths must stay short
    nodes = []
    try:
        nodes.append(start_node(netns, logs / "head.log", "--head", f"--port={HEAD_PORT}", "--num-cpus=1",
                                '--resources={"head": 2}', "--include-dashboard=false", f"--temp-dir={root / 'h'}",
                                env={**os.environ, **HEALTH_CHECKS}))
        nodes.append(start_node(netns, logs / "worker.log", f"--address=127.0.0.1:{HEAD_PORT}", "--num-cpus=2",
                                f"--temp-dir={root / 'w'}"))
        yield nodes
    finally:
        for node in nodes:
            if node.poll() is None:
                kill_tree(node)
        reap(str(root), spare=set())  # the agents that outlive their raylet
        shutil.rmtree(root, ignore_errors=True)


def stored_episodes(cache: Path) -> int:
    return len(list((cache / "episodes").rglob("*.pkl"))) if cache.exists() else 0


@pytest.mark.slow
def test_a_sweep_on_a_two_node_cluster_survives_losing_a_node(tmp_path, netns):
    """The sweep's jobs run on the head; their episode actors spread over both nodes. The worker node
    is killed midway: its actors' episodes run again on the head, and the sweep ends as if nothing happened."""
    sweep = ("ensemble.size=1,2", "eval.n_envs=12", "eval.workers=2", "name=cluster")
    with two_node_cluster(netns, tmp_path) as (_, worker):
        cmd, ray_out, db = run_command(
            tmp_path / "on_ray", *sweep, "hydra/launcher=ray", f"hydra.launcher.ray.init.address=127.0.0.1:{HEAD_PORT}",
            "+hydra.launcher.ray.init.object_store_memory=null", "+hydra.launcher.ray.remote.num_cpus=0",
            "+hydra.launcher.ray.remote.resources={head:1}", "executor=ray", "executor.num_cpus=0.5", multirun=True)
        with (tmp_path / "sweep.log").open("w") as log:
            run = subprocess.Popen(["ip", "netns", "exec", netns, *cmd], stdout=log, stderr=subprocess.STDOUT)
        try:
            cache, deadline = tmp_path / "on_ray" / "cache", time.time() + 180
            while stored_episodes(cache) < 4 and run.poll() is None and time.time() < deadline:
                time.sleep(0.2)
            done_at_kill = stored_episodes(cache)
            killed, killed_at = kill_tree(worker), time.time()
            print(f"killed the worker node ({killed} processes) after {done_at_kill} of 24 episodes")
            assert run.wait(timeout=120) == 0, (tmp_path / "sweep.log").read_text()[-3000:]
            print(f"the sweep ended {time.time() - killed_at:.0f} s after the kill")
        finally:
            if run.poll() is None:
                kill_tree(run)
    assert 4 <= done_at_kill < 24, "the node was not killed midway"
    lost = [line for line in (tmp_path / "sweep.log").read_text().splitlines() if "lost its worker" in line]
    print("\n".join(lost))
    assert lost, "no episode ran on the killed node"
    for job in ("0", "1"):
        with (ray_out / job / "episodes.csv").open() as f:
            assert [r["error"] for r in csv.DictReader(f)] == [""] * 12
    local, local_out, _ = run_py(tmp_path / "local", *sweep, "tracking.enabled=false", multirun=True)
    assert local.returncode == 0, local.stderr
    assert summaries(ray_out, (*METRICS, "n_errors")) == summaries(local_out, (*METRICS, "n_errors"))
    client = MlflowClient(f"sqlite:///{db}")
    runs = client.search_runs([client.get_experiment_by_name("cluster").experiment_id])
    assert len(runs) == 3 and {r.info.status for r in runs} == {"FINISHED"}, [(r.info.run_name, r.info.status) for r in runs]
