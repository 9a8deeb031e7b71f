"""A killed job leaves no process behind: its local workers and the Ray instance it started end with it."""

import signal
import subprocess
import tempfile
import time
from pathlib import Path

import psutil

from tests.conftest import run_command
from tests.test_ray import netns  # noqa: F401 - the fixture

#: How long the processes a killed job started may outlive it.
GRACE_S = 5.0


def stored_episodes(cache: Path) -> int:
    return len(list((cache / "episodes").rglob("*.pkl"))) if cache.exists() else 0


def kill_midway(cmd: list[str], tmp_path: Path, started: int = 2) -> tuple[list[psutil.Process], list[str]]:
    """Start ``cmd``; once ``started`` episodes are stored, SIGKILL its main process. Returns every
    process it had started by then and their command lines, both taken before the kill (after it,
    the workers end, as they should, and their command lines can no longer be read)."""
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 180
    while stored_episodes(tmp_path / "cache") < started and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    assert proc.poll() is None, "the run ended before it could be killed"
    children = psutil.Process(proc.pid).children(recursive=True)
    lines = [command_line(p) for p in children]
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return children, lines


def command_line(process: psutil.Process) -> str:
    """Its command line; "" for one that has already ended (a zombie has none to read): a short-lived
    child, such as a ``git`` call, can end between the listing of the job's children and this."""
    try:
        return " ".join(process.cmdline())
    except (psutil.ZombieProcess, psutil.NoSuchProcess):
        return ""


def survivors(children: list[psutil.Process], marker: str | None = None) -> list[str]:
    """``children`` still alive after :data:`GRACE_S`, plus any process naming ``marker`` on its command line."""
    deadline = time.time() + GRACE_S
    while True:
        alive = [p for p in children if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
        named = subprocess.run(["pgrep", "-f", marker], capture_output=True, text=True).stdout.split() if marker else []
        if (not alive and not named) or time.time() > deadline:
            return [f"{p.pid} {p.name()}" for p in alive] + [f"{pid} (names {marker})" for pid in named]
        time.sleep(0.2)


def test_local_workers_end_with_a_killed_job(tmp_path):
    cmd, _, _ = run_command(tmp_path, "eval.n_envs=60", "eval.workers=2", "tracking.enabled=false")
    children, lines = kill_midway(cmd, tmp_path)
    workers = [p for p, line in zip(children, lines) if "multiprocessing" in line]
    assert len(workers) >= 2, lines
    left = survivors(children)
    for pid in left:  # do not leave them to the next test
        psutil.Process(int(pid.split()[0])).kill()
    assert left == [], f"worker processes outlived the killed job by {GRACE_S} s"


def test_a_killed_job_takes_its_ray_instance_with_it(tmp_path, netns):  # noqa: F811
    ray_tmp = tempfile.mkdtemp(prefix="mplray-", dir="/tmp")  # Ray's socket paths must stay short
    cmd, _, _ = run_command(tmp_path, "eval.n_envs=60", "eval.workers=2", "tracking.enabled=false", "executor=ray",
                            "executor.num_cpus=0.5", f"executor.temp_dir={ray_tmp}")
    children, _ = kill_midway(["ip", "netns", "exec", netns, *cmd], tmp_path)
    names = [p.name() for p in children]
    assert "raylet" in names and any(n.startswith("ray::EpisodeActor") for n in names), names
    left = survivors(children, marker=ray_tmp)
    for pid in left:
        psutil.Process(int(pid.split()[0])).kill()
    assert left == [], f"Ray processes outlived the killed job by {GRACE_S} s"
