"""Ends the processes of a local Ray instance once the job that started it has ended, however it ended.

Ray ties the processes ``ray.init()`` starts to the driver (the GCS, the raylet and its workers die
with a SIGKILLed job), but each raylet's agents (``ray::DashboardAgent``, ``ray::RuntimeEnvAgent``)
then wait 60 s on the dead GCS before they exit. So a job that starts a local instance also starts
this reaper with the instance's session folder and a pipe on its stdin; when the pipe closes (the
job closed it or died), the reaper kills every process that still has a file open in that folder
(each Ray process keeps its logs there). Run as ``python -m mpl.jobs.reaper SESSION_DIR``; it needs
psutil (a dependency of ``ray[default]``).
"""

from __future__ import annotations

import os
import subprocess
import sys


def start(session_dir: str) -> subprocess.Popen:
    """A reaper for ``session_dir``'s processes: close its stdin to have them killed. In a session of
    its own, so that Ctrl-C in a terminal reaches only the job, which then shuts Ray down itself."""
    return subprocess.Popen([sys.executable, "-m", "mpl.jobs.reaper", session_dir], stdin=subprocess.PIPE,
                            start_new_session=True)


def reap(session_dir: str, spare: set[int]) -> list[int]:
    """Kill the processes (but ``spare``) with a file open under ``session_dir``; returns their pids."""
    import psutil

    folder, killed = os.path.join(os.path.abspath(session_dir), ""), []
    for proc in psutil.process_iter():
        try:
            if proc.pid not in spare and any(f.path.startswith(folder) for f in proc.open_files()):
                proc.kill()
                killed.append(proc.pid)
        except psutil.Error:  # gone meanwhile, or not ours to look into
            continue
    return killed


if __name__ == "__main__":
    job = os.getppid()
    sys.stdin.buffer.read()  # until the job closes the pipe, or dies
    reap(sys.argv[1], spare={job, os.getpid()})
