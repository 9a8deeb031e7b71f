import atexit
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

import mpl.jobs  # noqa: F401 - registers the config schema and the resolvers conf/ uses

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"

os.environ.setdefault("MLFLOW_DISABLE_TELEMETRY", "true")
warnings.filterwarnings("ignore", message=".*libvulkan.*")


#: Caches of in-process runs (compose_config) go here, never into the project's outputs/.
TEST_CACHE = tempfile.mkdtemp(prefix="mpl-test-cache-")
atexit.register(shutil.rmtree, TEST_CACHE, ignore_errors=True)  # one per test process: left, they filled the disk


#: Most pytest workers ``-n auto`` starts: a worker's test may run ``run.py`` with workers of its own
#: (a pipeline: three processes of about 1 GB each), so more than this would trade cores for memory.
MAX_TEST_WORKERS = 8


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int | None:
    """``-n auto``: one worker per core this process may use (its CPU affinity, which a container's
    CPU set limits). xdist counts with psutil instead: physical cores (half the vCPUs where each
    core runs two threads), or with ``-n logical`` every CPU of the host, whatever the affinity.
    None (xdist's own count) where ``PYTEST_XDIST_AUTO_NUM_WORKERS`` is set or the OS has no affinity."""
    if os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS") or not hasattr(os, "sched_getaffinity"):
        return None
    return max(1, min(len(os.sched_getaffinity(0)), MAX_TEST_WORKERS))


def compose_config(*overrides: str) -> DictConfig:
    with initialize_config_dir(str(CONF), version_base="1.3"):
        return compose("config", overrides=[f"cache.dir={TEST_CACHE}", f"tracking.uri=sqlite:///{TEST_CACHE}/mlflow.db",
                                            *overrides])


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stored_episodes(cache: Path) -> int:
    """How many finished episodes the episode cache under ``cache`` (a ``cache.dir``) holds."""
    return len(list((cache / "episodes").rglob("*.pkl"))) if cache.exists() else 0


def run_command(tmp_path: Path, *overrides: str, multirun: bool = False) -> tuple[list[str], Path, Path]:
    """A ``run.py`` command line kept inside ``tmp_path``: output folder, MLflow store, caches."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    out, db = tmp_path / ("sweep" if multirun else "out"), tmp_path / "mlflow.db"
    dir_key = "hydra.sweep.dir" if multirun else "hydra.run.dir"
    cmd = [sys.executable, str(ROOT / "run.py"), *(["-m"] if multirun else []), f"{dir_key}={out}",
           f"tracking.uri=sqlite:///{db}", f"cache.dir={tmp_path / 'cache'}", *overrides]
    return cmd, out, db


def run_py(tmp_path: Path, *overrides: str, multirun: bool = False, env: dict | None = None):
    """Run ``run.py`` (see :func:`run_command`); returns the finished process, output folder and store."""
    cmd, out, db = run_command(tmp_path, *overrides, multirun=multirun)
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env)
    return proc, out, db


@pytest.fixture(scope="session")
def components():
    """Real plugins (SAPIEN, Pinocchio, toppra) for the default config, built once."""
    from mpl.jobs.components import build_components

    return build_components(compose_config())


SIMULATORS = sorted(f.stem for f in (CONF / "simulator").glob("*.yaml"))


@pytest.fixture(scope="session", params=SIMULATORS)
def world_components(request):
    """The default plugins with each simulator plugin in turn: simulator tests run on all."""
    from mpl.jobs.components import build_components

    return build_components(compose_config(f"simulator={request.param}"))


@pytest.fixture(scope="session")
def exact_components():
    """The same plugins with no position error: a plan for the estimate fits the world."""
    from mpl.jobs.components import build_components

    return build_components(compose_config("task.uncertainty=0"))


def follow_true_pose_plan(sim, planner, task) -> float:
    """Plan for the world as the simulator estimates it (a config with ``task.uncertainty=0``: the
    truth), follow the plan's reference to its end and ten timesteps more, and return the acted
    joint's value then (a test compares it with the task's success threshold)."""
    from mpl.core.rng import stream

    path = planner.plan(planner.sample_world(sim.estimate(), stream(0)), task.goal, stream(1))
    reference, *_ = planner.parameterise(path)
    for q in [*reference, *[reference[-1]] * 10]:
        sim.execute(q)
    return float(sim.observe().object_joints[0])
