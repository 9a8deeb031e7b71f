"""MLflow: what a job and a sweep leave in the store, and that no run is left RUNNING."""

import signal
import sqlite3
import subprocess
import time

import pytest
from mlflow import MlflowClient

from mpl.jobs.report import main as report_main
from mpl.records.tracking import client_for, experiment_id
from tests.conftest import run_command, run_py


def runs(db, experiment="trk"):
    client = MlflowClient(f"sqlite:///{db}")
    exp = client.get_experiment_by_name(experiment)
    return client, ([] if exp is None else client.search_runs([exp.experiment_id]))


def has_run(db) -> bool:
    """Whether the job has created its run (read-only: MLflow may still be creating tables)."""
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
            return con.execute("select count(*) from runs").fetchone()[0] > 0
    except sqlite3.Error:
        return False


def test_job_run_holds_params_metrics_artifacts_and_commit(tmp_path):
    proc, _, db = run_py(tmp_path, "name=trk", "eval.n_envs=2", "ensemble.size=2", "eval.workers=1", "switching=fixed")
    assert proc.returncode == 0, proc.stderr
    client, found = runs(db)
    (run,) = found
    assert run.info.status == "FINISHED"
    assert run.info.run_name == "trk multi/fixed/random u=0.10 n=2"  # n: eval.n_envs was set on the command line
    params = run.data.params
    assert params["method"] == "multi/fixed/random" and params["switching"] == "fixed"
    assert params["simulator"] == "sapien" and params["planner"] == "door_push" and params["executor"] == "local"
    assert params["ensemble.size"] == "2" and params["task.uncertainty"] == "0.1" and params["switching.interval"] == "10"
    for metric in ("success_rate", "success_std", "mean_steps", "std_steps", "mean_distance_to_goal",
                   "std_distance_to_goal", "wall_time"):
        assert metric in run.data.metrics
    assert 0 <= run.data.metrics["success_rate"] <= 1
    artifacts = {a.path for a in client.list_artifacts(run.info.run_id)}
    assert {"config.yaml", "episodes.csv", "summary.json", "door_angle.png"} <= artifacts
    assert len(run.data.tags["mlflow.source.git.commit"]) >= 7


def test_error_inside_a_job_leaves_its_run_failed(tmp_path):
    proc, _, db = run_py(tmp_path, "name=trk", "eval.n_envs=1", "eval.workers=1", "faults.job=true")
    assert proc.returncode != 0
    assert "job failure injected" in proc.stderr
    _, found = runs(db)
    assert [r.info.status for r in found] == ["FAILED"]


def _interruptible() -> None:
    """The job's SIGINT as a terminal's Ctrl-C finds it (run in its process before it starts): a
    shell without job control starts a background command with SIGINT ignored, its children
    inherit that, and Python then never turns the signal into KeyboardInterrupt."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("sig,status", [(signal.SIGINT, "KILLED"), (signal.SIGTERM, "KILLED")])
def test_interrupted_job_ends_its_run_killed(tmp_path, sig, status):
    cmd, _, db = run_command(tmp_path, "name=trk", "eval.n_envs=200", "eval.workers=1")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_interruptible)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not has_run(db):
            time.sleep(0.5)
        time.sleep(1.0)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode != 0, err[-3000:]
    _, found = runs(db)
    assert [r.info.status for r in found] == [status]


def test_sweep_groups_its_jobs_and_the_figure_redraws_from_the_store(tmp_path, capsys):
    proc, out, db = run_py(tmp_path, "name=trk", "ensemble.size=1,2", "eval.n_envs=1", "eval.workers=1",
                           multirun=True)
    assert proc.returncode == 0, proc.stderr
    client, found = runs(db)
    parents = [r for r in found if r.data.tags.get("mpl.role") == "sweep"]
    assert len(parents) == 1
    parent = parents[0]
    children = [r for r in found if r.data.tags.get("mlflow.parentRunId") == parent.info.run_id]
    assert sorted(r.data.params["ensemble.size"] for r in children) == ["1", "2"]
    assert all(r.info.status == "FINISHED" for r in found)
    assert parent.data.tags["mpl.sweep_status"] == "complete"
    assert {"trk.png", "sweep_summary.json", "sweep_table.txt"} <= {a.path for a in client.list_artifacts(parent.info.run_id)}
    assert (out / "trk.png").stat().st_size > 1000
    figure = report_main(["--experiment", "trk", "--uri", f"sqlite:///{db}", "--out", str(tmp_path / "redrawn.png")])
    assert figure.read_bytes()[:4] == b"\x89PNG"
    # Lines against one of the task's axes (read from a job's logged config); a name that is none is refused.
    against = report_main(["--experiment", "trk", "--uri", f"sqlite:///{db}", "--plot", "yaw_uncertainty",
                           "--out", str(tmp_path / "yaw.png")])
    assert against.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(SystemExit) as exit_info:
        report_main(["--experiment", "trk", "--uri", f"sqlite:///{db}", "--plot", "pie", "--out", str(tmp_path / "pie.png")])
    assert exit_info.value.code == 2 and not (tmp_path / "pie.png").exists()
    assert "--plot: 'pie' is not a sweep figure; expected one of [methods, uncertainty" in capsys.readouterr().err


def test_sweeps_of_different_sizes_have_runs_named_apart(tmp_path):
    for n_envs in (1, 2):
        proc, _, db = run_py(tmp_path, "name=trk", "ensemble.size=1,2", f"eval.n_envs={n_envs}", "eval.workers=1",
                             multirun=True)
        assert proc.returncode == 0, proc.stderr
    _, found = runs(db)
    parents = {r.info.run_id: r.info.run_name for r in found if r.data.tags["mpl.role"] == "sweep"}
    assert sorted(parents.values()) == ["trk sweep ensemble.size=1,2 eval.n_envs=1", "trk sweep ensemble.size=1,2 eval.n_envs=2"]
    children = [r for r in found if r.data.tags["mpl.role"] == "job"]
    assert sorted(r.info.run_name for r in children) == [
        "trk multi/progress/random u=0.10 n=1", "trk multi/progress/random u=0.10 n=2",
        "trk single/progress/random u=0.10 n=1", "trk single/progress/random u=0.10 n=2"]
    for child in children:
        sweep = parents[child.data.tags["mlflow.parentRunId"]]
        assert child.data.tags["mpl.sweep_name"] == sweep and sweep.endswith(f"n_envs={child.data.params['eval.n_envs']}")


def test_an_experiment_that_another_process_just_created_is_found_not_an_error(tmp_path, monkeypatch):
    """Two pipeline steps side by side may both look for a new experiment, find none, and both
    create it: the one that loses the race gets the other's id."""
    client = client_for(f"sqlite:///{tmp_path / 'mlflow.db'}")
    created = client.create_experiment("race")  # by the other process, after this one looked
    real, looked = client.get_experiment_by_name, []

    def before_then_after(name):
        looked.append(name)
        return None if len(looked) == 1 else real(name)

    monkeypatch.setattr(client, "get_experiment_by_name", before_then_after)
    assert experiment_id(client, "race") == created and looked == ["race", "race"]


def schema(db) -> list[list[str]]:
    """Every table's and index's definition, as sorted lines: MLflow's own migrations write a table's
    constraints in an order that differs from one new store to the next."""
    with sqlite3.connect(db) as con:
        rows = con.execute("select sql from sqlite_master where sql is not null").fetchall()
    return sorted(sorted(line.strip().rstrip(",") for line in sql.splitlines()) for (sql,) in rows)


def test_a_new_store_is_the_store_mlflow_makes(tmp_path):
    own, copied = tmp_path / "own.db", tmp_path / "copied.db"
    ours = client_for(f"sqlite:///{copied}")
    theirs = MlflowClient(tracking_uri=f"sqlite:///{own}", registry_uri=f"sqlite:///{own}")
    assert schema(copied) == schema(own)
    for client in (ours, theirs):  # the default experiment, made when the store is opened, and ids after it
        assert [e.name for e in client.search_experiments()] == ["Default"]
        assert experiment_id(client, "a") == "1" and experiment_id(client, "b") == "2"
        client.create_registered_model("m")
    assert [m.name for m in ours.search_registered_models()] == ["m"]


def test_an_untrusted_empty_store_is_made_again_and_a_store_is_never_overwritten(tmp_path, monkeypatch):
    from mpl.records import stores

    template = tmp_path / "templates" / "empty.db"
    monkeypatch.setattr(stores, "template_path", lambda: template)
    template.parent.mkdir()
    template.write_bytes(b"SQLite format 3\x00" + b"\x00" * 100)  # a truncated file
    assert not stores.trusted(template)
    db = tmp_path / "store.db"
    client = client_for(f"sqlite:///{db}")
    assert stores.trusted(template)
    run = client.create_run(experiment_id(client, "kept"))
    client_for(f"sqlite:///{db}")  # the store exists: left as it is
    assert MlflowClient(f"sqlite:///{db}").get_run(run.info.run_id).info.run_id == run.info.run_id


def test_where_no_empty_store_can_be_kept_mlflow_makes_the_store(tmp_path, monkeypatch):
    from mpl.records import stores

    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder")
    monkeypatch.setattr(stores, "template_path", lambda: blocked / "empty.db")
    client = client_for(f"sqlite:///{tmp_path / 'store.db'}")
    assert experiment_id(client, "x") == "1"


def _open_store(db: str) -> int:
    return len(client_for(f"sqlite:///{db}").search_experiments())


def test_two_processes_that_create_one_new_store_at_once_both_open_it(tmp_path):
    import multiprocessing as mp

    db = tmp_path / "shared.db"
    with mp.get_context("spawn").Pool(2) as pool:
        assert pool.map(_open_store, [str(db)] * 2) == [1, 1]
