"""MLflow over HTTP: a real ``mlflow server`` on 127.0.0.1 holds the runs, artifacts and registered models of
sweeps and training, serves models to the learned selector, and may disappear mid-sweep without losing work."""

import os
import re
import signal
import subprocess
import time
import urllib.request
from pathlib import Path

import pytest
from mlflow import MlflowClient

from mpl.records.ui import command
from tests.conftest import free_port, run_command, run_py, stored_episodes


class Server:
    """``mlflow server`` on a SQLite store, serving the artifacts logged through it (as ``mpl.records.ui`` starts it)."""

    def __init__(self, folder: Path) -> None:
        self.folder, self.port = folder, free_port()
        self.uri = f"http://127.0.0.1:{self.port}"
        self.proc: subprocess.Popen | None = None

    def start(self) -> None:
        log = (self.folder / "server.log").open("a")
        self.proc = subprocess.Popen(command(f"sqlite:///{self.folder / 'server.db'}", "127.0.0.1", self.port),
                                     stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.time() + 90
        while True:
            try:
                with urllib.request.urlopen(f"{self.uri}/health", timeout=2):
                    return
            except OSError:
                if time.time() > deadline or self.proc.poll() is not None:
                    raise AssertionError(f"mlflow server did not answer on /health; see {self.folder / 'server.log'}") from None
                time.sleep(0.5)

    def kill(self) -> None:
        """SIGKILL, to the server and its workers: it vanishes without closing anything."""
        os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait()

    def client(self) -> MlflowClient:
        return MlflowClient(self.uri, registry_uri=self.uri)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    server = Server(tmp_path_factory.mktemp("server"))
    server.start()
    yield server
    if server.proc.poll() is None:
        server.kill()


def runs(client, experiment):
    return client.search_runs([client.get_experiment_by_name(experiment).experiment_id])


@pytest.mark.slow
def test_sweep_training_and_the_registered_model_go_through_the_server(server, tmp_path):
    http = f"tracking.uri={server.uri}"
    sweep, out, _ = run_py(tmp_path / "sweep", "name=http", "ensemble.size=1,2", "eval.n_envs=2", "eval.workers=1",
                           http, multirun=True)
    assert sweep.returncode == 0, sweep.stderr
    client = server.client()
    found = runs(client, "http")
    (parent,) = [r for r in found if r.data.tags["mpl.role"] == "sweep"]
    children = [r for r in found if r.data.tags.get("mlflow.parentRunId") == parent.info.run_id]
    assert sorted(r.data.params["ensemble.size"] for r in children) == ["1", "2"]
    assert all(r.info.status == "FINISHED" for r in found)
    assert all(0 <= r.data.metrics["success_rate"] <= 1 for r in children)
    assert {"config.yaml", "episodes.csv", "summary.json"} <= {a.path for a in client.list_artifacts(children[0].info.run_id)}
    assert {"http.png", "sweep_summary.json"} <= {a.path for a in client.list_artifacts(parent.info.run_id)}
    assert list((server.folder / "mlartifacts").rglob("sweep_summary.json"))  # stored by the server, not here

    collect, data, _ = run_py(tmp_path / "collect", "+experiment=collect", "eval.n_envs=4", "ensemble.size=2",
                              "eval.workers=1", http)
    assert collect.returncode == 0, collect.stderr
    train, trained, _ = run_py(tmp_path / "train", "+experiment=train", f"train.dataset={data / 'dataset.npz'}",
                               "train.epochs=5", http)
    assert train.returncode == 0, train.stderr
    (run,) = runs(client, "train")
    assert run.info.status == "FINISHED" and len(client.get_metric_history(run.info.run_id, "val_loss")) == 5
    assert [a.path for a in client.list_artifacts(run.info.run_id, "model")] == ["model/model.pt"]
    (version,) = client.search_model_versions("name = 'mpl-best-f1'")
    assert version.run_id == run.info.run_id and version.source.endswith("/model")

    learned, _, _ = run_py(tmp_path / "learned", "name=learned", "method=learned_f1",
                           "models.f1=models:/mpl-best-f1/latest", "eval.n_envs=1", "eval.workers=1", http)
    assert learned.returncode == 0, learned.stderr
    (run,) = runs(client, "learned")
    assert run.info.status == "FINISHED" and run.data.params["method"] == "LearnedF1"


def wait_for_config_of_second_job(client, experiment: str, proc: subprocess.Popen) -> None:
    """Until the sweep's second job has opened its run and logged its config (its episodes run next)."""
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        exp = client.get_experiment_by_name(experiment)
        jobs = [] if exp is None else client.search_runs([exp.experiment_id], "params.`ensemble.size` = '2'")
        if jobs and "config.yaml" in {a.path for a in client.list_artifacts(jobs[0].info.run_id)}:
            return
        time.sleep(0.2)
    raise AssertionError(f"the sweep's second job never logged its config (sweep exit status {proc.poll()})")


#: A tqdm progress bar's line: its rate is in episodes a second, or seconds an episode below one a second.
PROGRESS_BAR = re.compile(r"(ep/s|s/ep)\]")


@pytest.mark.slow
def test_server_lost_mid_sweep_ends_with_one_line_and_the_same_command_resumes(server, tmp_path):
    cmd, out, _ = run_command(tmp_path, "name=lost", "ensemble.size=1,2", "eval.n_envs=3", "eval.workers=1",
                              f"tracking.uri={server.uri}", multirun=True)
    client = server.client()
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for_config_of_second_job(client, "lost", proc)
        server.kill()
        start = time.time()
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        proc.kill()
    waited = time.time() - start
    assert proc.returncode == 1, stderr
    assert "Traceback" not in stdout + stderr
    lines = [line for line in re.split(r"[\r\n]", stderr) if line.strip() and not PROGRESS_BAR.search(line)]
    assert len(lines) == 1, stdout + stderr
    line = lines[0]
    assert line.startswith(f"mpl: the MLflow tracking server at {server.uri} stopped answering") and "resume" in line
    assert waited < 60
    computed = stored_episodes(tmp_path / "cache")
    assert computed == 6  # both jobs' episodes, the second's computed after the server went
    assert (out / "1" / "summary.json").is_file()

    server.start()  # the same port and store
    resumed = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert stored_episodes(tmp_path / "cache") == computed  # nothing computed again
    found = runs(client, "lost")
    assert len(found) == 3 and all(r.info.status == "FINISHED" for r in found)
    (parent,) = [r for r in found if r.data.tags["mpl.role"] == "sweep"]
    assert parent.data.tags["mpl.sweep_status"] == "complete"
    assert all("success_rate" in r.data.metrics for r in found if r is not parent)
