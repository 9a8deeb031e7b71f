"""MLflow tracking: one experiment per ``name``, one run per job, sweeps grouped under a parent.

The default store (``${mpl_store:}``) is a SQLite file in the project's ``outputs/`` folder, by absolute URI
(MLflow otherwise picks a store from the working directory). ``tracking.uri`` points elsewhere,
e.g. ``tracking.uri=http://127.0.0.1:5000``. A run always ends FINISHED, FAILED (an exception)
or KILLED (Ctrl-C or SIGTERM), never left RUNNING; a job run again (after an interruption,
even a SIGKILL) reopens its earlier run, found by a key of its configuration, instead of
adding a duplicate.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from mpl.version import git_commit

os.environ.setdefault("MLFLOW_DISABLE_TELEMETRY", "true")

PARENT_FILE = ".mlflow_parent_run"
#: MLflow tags this project sets.
TAG_SWEEP = "mpl.sweep"
TAG_ROLE = "mpl.role"
TAG_COMMIT = "mlflow.source.git.commit"
TAG_PARENT = "mlflow.parentRunId"
TAG_KEY = "mpl.job_key"


class Terminated(BaseException):
    """Raised in a job on SIGTERM, so that its run ends KILLED like on Ctrl-C."""


def tracking_uri(cfg: DictConfig) -> str:
    uri = cfg.tracking.uri
    if not uri:
        raise ValueError("tracking.uri must be a tracking URI (default ${mpl_store:}, the project's SQLite store)")
    return str(uri)


def client_for(uri: str):
    from mlflow import MlflowClient

    if uri.startswith("sqlite:///"):
        Path(uri.removeprefix("sqlite:///")).parent.mkdir(parents=True, exist_ok=True)
    return MlflowClient(tracking_uri=uri)


def experiment_id(client, name: str) -> str:
    """The experiment's id, creating it if needed. With a SQLite store its artifacts go beside
    the database (``<db folder>/mlartifacts/<name>``), not under the working directory."""
    experiment = client.get_experiment_by_name(name)
    if experiment:
        return experiment.experiment_id
    uri = client.tracking_uri
    location = None
    if uri.startswith("sqlite:///"):
        location = (Path(uri.removeprefix("sqlite:///")).parent / "mlartifacts" / name).resolve().as_uri()
    return client.create_experiment(name, artifact_location=location)


def flatten(cfg: Mapping, prefix: str = "") -> dict[str, str]:
    out: dict[str, str] = {}
    for key, value in cfg.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten(value, f"{name}."))
        else:
            out[name] = str(value)
    return out


@contextmanager
def _sigterm_as_exception() -> Iterator[None]:
    def handler(signum, frame):
        raise Terminated(f"signal {signum}")

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class JobRun:
    """The MLflow run of one job: batch logging helpers around an open run id."""

    def __init__(self, client, run_id: str) -> None:
        self.client = client
        self.run_id = run_id

    def log_params(self, params: Mapping[str, object]) -> None:
        from mlflow.entities import Param

        self.client.log_batch(self.run_id, params=[Param(k, str(v)[:6000]) for k, v in params.items()])

    def log_metrics(self, metrics: Mapping[str, float], step: int = 0) -> None:
        from mlflow.entities import Metric

        now = int(time.time() * 1000)
        self.client.log_batch(
            self.run_id, metrics=[Metric(k, float(v), now, step) for k, v in metrics.items()]
        )

    def log_artifact(self, path: Path, folder: str | None = None) -> None:
        self.client.log_artifact(self.run_id, str(path), folder)

    def set_tags(self, tags: Mapping[str, object]) -> None:
        from mlflow.entities import RunTag

        self.client.log_batch(self.run_id, tags=[RunTag(k, str(v)) for k, v in tags.items()])


def sweep_parent(output_dir: Path) -> str | None:
    """The parent run id of the sweep this job belongs to, if it runs inside one."""
    marker = output_dir.parent / PARENT_FILE
    return marker.read_text().strip() if marker.is_file() else None


def open_run(client, experiment: str, key: str, run_name: str, tags: Mapping[str, str]) -> str:
    """The run for ``key``: the one an earlier run of the same job left (interrupted, failed or
    finished), reopened, or a new one. So rerunning a job never duplicates its run."""
    exp = experiment_id(client, experiment)
    earlier = client.search_runs([exp], f"tags.`{TAG_KEY}` = '{key}'", order_by=["attributes.start_time DESC"],
                                 max_results=1)
    tags = {**tags, TAG_KEY: key}
    if earlier:
        run_id = earlier[0].info.run_id
        resumed = int(earlier[0].data.tags.get("mpl.resumed", "0")) + 1
        client.update_run(run_id, status="RUNNING", name=run_name)
        JobRun(client, run_id).set_tags({**tags, "mpl.resumed": resumed})
        return run_id
    return client.create_run(exp, tags=tags, run_name=run_name).info.run_id


@contextmanager
def job_run(cfg: DictConfig, run_name: str, output_dir: Path, key: str) -> Iterator[JobRun | None]:
    """Open the job's run (or yield None when tracking is off) and always close it."""
    if not cfg.tracking.enabled:
        yield None
        return
    client = client_for(tracking_uri(cfg))
    tags = {TAG_COMMIT: git_commit(), TAG_ROLE: "job", "mpl.output_dir": str(output_dir)}
    parent = sweep_parent(output_dir)
    if parent:
        tags.update({TAG_PARENT: parent, TAG_SWEEP: parent})
    with _sigterm_as_exception():  # before the run exists: no moment where SIGTERM would strand it
        run_id = open_run(client, str(cfg.tracking.experiment), key, run_name, tags)
        status = "FAILED"
        try:
            yield JobRun(client, run_id)
            status = "FINISHED"
        except (KeyboardInterrupt, Terminated):
            status = "KILLED"
            raise
        finally:
            client.set_terminated(run_id, status)


def log_config(run: JobRun, cfg: DictConfig, output_dir: Path) -> None:
    path = output_dir / "config.yaml"
    path.write_text(OmegaConf.to_yaml(cfg, resolve=True))
    run.log_artifact(path)
