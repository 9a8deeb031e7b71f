"""Rerun recordings of episodes, and the MLflow UI command."""

import csv
import json
import os
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from mlflow import MlflowClient
from rerun.chunk import RrdReader

from tests.conftest import ROOT, free_port, run_py

RERUN = Path(sys.executable).with_name("rerun")
#: The rerun CLI keeps its usage analytics off on CI; tests never let it phone home.
QUIET = {**os.environ, "CI": "1"}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    proc, out, db = run_py(tmp_path_factory.mktemp("rec"), "eval.n_envs=3", "ensemble.size=4", "eval.workers=2",
                           "name=rec")
    assert proc.returncode == 0, proc.stderr
    return out, db, proc


def entities(path):
    chunks = list(RrdReader(path).stream())
    rows: dict[str, int] = {}
    for chunk in chunks:
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    return rows, chunks


def test_default_run_records_two_episodes_that_rerun_verifies(short_run):
    out, _, proc = short_run
    files = sorted((out / "recordings").glob("*.rrd"))
    assert [f.name for f in files] == ["episode_0000.rrd", "episode_0001.rrd"]
    assert "rerun FILE" in proc.stdout
    verify = subprocess.run([str(RERUN), "rrd", "verify", *map(str, files)], capture_output=True, text=True,
                            timeout=120, env=QUIET)
    assert verify.returncode == 0, verify.stderr + verify.stdout


def test_recording_holds_robot_door_plans_and_scalars_per_timestep(short_run):
    out, _, _ = short_run
    with (out / "episodes.csv").open() as f:
        steps = {int(r["index"]): int(r["steps"]) for r in csv.DictReader(f)}
    rows, chunks = entities(out / "recordings" / "episode_0000.rrd")
    n = steps[0] + 1  # the first observation and one per timestep
    assert rows["/scalars/door_angle"] == n and rows["/scalars/distance_to_goal"] == n
    assert rows["/world/robot/panda_link7"] == n and rows["/world/cabinet/door"] == n
    assert rows["/world/cabinet/body"] == 1  # it never moves: one static pose
    assert "/world/robot/panda_hand/mesh" in rows and "/world/cabinet/door/boxes" in rows
    strips = [c for c in chunks if c.entity_path == "/world/plans"]
    assert len(strips) == 1 and "plan 3" in str(strips[0].to_record_batch())
    ghosts = [c for c in chunks if c.entity_path == "/world/hypotheses"]
    assert len(ghosts) == 1 and "plan 3" in str(ghosts[0].to_record_batch())
    assert rows["/world/chosen"] >= 1 and rows["/events"] == rows["/world/chosen"]
    timelines = {t for c in chunks if c.entity_path == "/scalars/door_angle" for t in c.timeline_names}
    assert {"step", "sim_time"} <= timelines


def test_recordings_are_logged_to_the_mlflow_run(short_run):
    _, db, _ = short_run
    client = MlflowClient(f"sqlite:///{db}")
    (run,) = client.search_runs([client.get_experiment_by_name("rec").experiment_id])
    names = {a.path for a in client.list_artifacts(run.info.run_id, "recordings")}
    assert names == {"recordings/episode_0000.rrd", "recordings/episode_0001.rrd"}


def test_sweeps_record_nothing_by_default(tmp_path):
    proc, _, _ = run_py(tmp_path, "tracking.enabled=false", "eval.n_envs=1", "ensemble.size=1,2", "eval.workers=1",
                        multirun=True)
    assert proc.returncode == 0, proc.stderr
    assert list(tmp_path.rglob("*.rrd")) == []


@pytest.mark.slow
def test_ui_command_serves_the_store_on_loopback(short_run):
    _, db, _ = short_run
    port = free_port()
    log = db.with_name("ui.log").open("w+")
    proc = subprocess.Popen([sys.executable, "-m", "mpl.records.ui", "--uri", f"sqlite:///{db}", "--port", str(port)],
                            stdout=log, stderr=subprocess.STDOUT, text=True, cwd=ROOT)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.time() + 90
        while True:
            try:
                with urllib.request.urlopen(f"{base}/health", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                if time.time() > deadline or proc.poll() is not None:
                    raise AssertionError("MLflow UI did not answer on /health") from None
                time.sleep(1)
        exp = json.load(urllib.request.urlopen(f"{base}/api/2.0/mlflow/experiments/get-by-name?experiment_name=rec"))
        body = json.dumps({"experiment_ids": [exp["experiment"]["experiment_id"]]}).encode()
        request = urllib.request.Request(f"{base}/api/2.0/mlflow/runs/search", data=body,
                                         headers={"Content-Type": "application/json"})
        runs = json.load(urllib.request.urlopen(request))["runs"]
        assert len(runs) == 1 and runs[0]["info"]["run_name"].startswith("rec multi/progress/random")
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    log.seek(0)
    assert f"open http://127.0.0.1:{port}" in log.read()
    # The server went with the command: nothing answers on the port any more.
    with pytest.raises(OSError):
        urllib.request.urlopen(f"{base}/health", timeout=2)
