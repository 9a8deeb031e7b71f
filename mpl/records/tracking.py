"""MLflow tracking: one experiment per ``name``, one run per job, sweeps grouped under a parent.

The default store (``${mpl_store:}``, :func:`default_store_uri`) is a SQLite file in the project's ``outputs/``
folder, by absolute URI (MLflow otherwise picks a store from the working directory). ``tracking.uri`` points
elsewhere, e.g. ``tracking.uri=http://127.0.0.1:5000``. A run always ends FINISHED, FAILED (an exception)
or KILLED (Ctrl-C or SIGTERM), never left RUNNING; a job run again (after an interruption,
even a SIGKILL) reopens its earlier run, found by a key of its configuration, instead of
adding a duplicate.

A tracking server that stops answering ends the job with one line (:class:`TrackingUnavailable`) after
bounded retries (:data:`MLFLOW_SETTINGS`); the episodes computed so far stay in ``cache.dir`` and the job's
run is closed when the same command runs again against the server.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from mpl import PROJECT_ROOT
from mpl.core.version import git_commit
from mpl.records.stores import create_store

#: MLflow settings, unless set in the environment. MLflow's own HTTP defaults (7 retries, backoff factor 2,
#: 120 s timeout) keep a job waiting about 4 minutes per request when the server is gone; these give up on a
#: refused connection after about 7 s, on a server that accepts but never answers after about 2 minutes.
#: No telemetry, and no progress bars for the small artifacts of this project.
MLFLOW_SETTINGS = {"MLFLOW_HTTP_REQUEST_MAX_RETRIES": "3", "MLFLOW_HTTP_REQUEST_BACKOFF_FACTOR": "1",
                   "MLFLOW_HTTP_REQUEST_TIMEOUT": "30", "MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR": "false",
                   "MLFLOW_DISABLE_TELEMETRY": "true"}
for _name, _value in MLFLOW_SETTINGS.items():
    os.environ.setdefault(_name, _value)

SQLITE = "sqlite:///"

PARENT_FILE = ".mlflow_parent_run"
#: MLflow tags this project sets.
TAG_SWEEP = "mpl.jobs.sweep"
TAG_SWEEP_NAME = "mpl.sweep_name"
TAG_ROLE = "mpl.role"
TAG_COMMIT = "mlflow.source.git.commit"
TAG_PARENT = "mlflow.parentRunId"
TAG_KEY = "mpl.job_key"


class Terminated(BaseException):
    """Raised in a job on SIGTERM, so that its run ends KILLED like on Ctrl-C."""


class TrackingUnavailable(SystemExit):
    """The tracking server stopped answering. A ``SystemExit`` carrying one line: Hydra neither prints a
    traceback nor goes on with the sweep's remaining jobs, and the process exits with status 1."""


#: Tracking URIs found unreachable in this process: not asked again (e.g. by the sweep's end).
_lost: set[str] = set()


def default_store_uri() -> str:
    """The project's SQLite store, ``outputs/mlflow.db``, by absolute URI (``${mpl_store:}``)."""
    return f"{SQLITE}{PROJECT_ROOT / 'outputs' / 'mlflow.db'}"


def sqlite_path(uri: str) -> Path | None:
    """The database file of a ``sqlite:///`` URI; None for any other store."""
    return Path(uri.removeprefix(SQLITE)) if uri.startswith(SQLITE) else None


def tracking_uri(cfg: DictConfig) -> str:
    uri = cfg.tracking.uri
    if not uri:
        raise ValueError("tracking.uri must be a tracking URI (default ${mpl_store:}, the project's SQLite store)")
    return str(uri)


def override_key(override: str) -> str:
    """The config key of a command-line override (``+a.b=1`` -> ``a.b``)."""
    return override.split("=", 1)[0].lstrip("+~")


def size_suffix(cfg: DictConfig) -> str:
    """`` n=<eval.n_envs>`` for a run name where the command line set ``eval.n_envs`` (a sweep's size
    other than its experiment's), so runs of sweeps of different sizes read apart; else empty."""
    from hydra.core.hydra_config import HydraConfig

    overrides = HydraConfig.get().overrides.task if HydraConfig.initialized() else []
    return f" n={cfg.eval.n_envs}" if any(override_key(o) == "eval.n_envs" for o in overrides) else ""


def client_for(uri: str):
    from mlflow import MlflowClient

    database = sqlite_path(uri)
    if database:
        create_store(database)  # a new store copied from an empty one: MLflow's migrations take seconds
    return MlflowClient(tracking_uri=uri, registry_uri=uri)


def server_lost(err: BaseException) -> BaseException | None:
    """The connection error, timeout or exhausted retries behind ``err``, if the server is what failed."""
    from requests.exceptions import ConnectionError, RetryError, Timeout

    seen: BaseException | None = err
    while seen is not None:
        if isinstance(seen, (ConnectionError, RetryError, Timeout)):
            return seen
        seen = seen.__cause__ or seen.__context__
    return None


def reachable(uri: str) -> bool:
    """False once this process has found the tracking server at ``uri`` gone."""
    return uri not in _lost


@contextmanager
def server_errors(uri: str) -> Iterator[None]:
    """Turn a tracking server that stopped answering into :class:`TrackingUnavailable`."""
    try:
        yield
    except Exception as err:
        cause = server_lost(err)
        if cause is None:
            raise
        _lost.add(uri)
        retries = os.environ["MLFLOW_HTTP_REQUEST_MAX_RETRIES"]
        raise TrackingUnavailable(
            f"mpl: the MLflow tracking server at {uri} stopped answering ({type(cause).__name__}, after {retries} "
            "retries; MLFLOW_HTTP_REQUEST_MAX_RETRIES and MLFLOW_HTTP_REQUEST_TIMEOUT set the patience). Finished "
            "episodes are kept in cache.dir: start the server again and rerun the same command to resume."
        ) from err


def experiment_id(client, name: str) -> str:
    """The experiment's id, creating it if needed. With a SQLite store its artifacts go beside
    the database (``<db folder>/mlartifacts/<name>``), not under the working directory."""
    experiment = client.get_experiment_by_name(name)
    if experiment:
        return experiment.experiment_id
    database = sqlite_path(client.tracking_uri)
    location = (database.parent / "mlartifacts" / name).resolve().as_uri() if database else None
    try:
        return client.create_experiment(name, artifact_location=location)
    except Exception as err:  # another process on the same store (a job started beside this one) created it meanwhile
        if not already_exists(err):
            raise
        return client.get_experiment_by_name(name).experiment_id


def already_exists(err: Exception) -> bool:
    """Whether MLflow refused to create something because it exists."""
    from mlflow.exceptions import MlflowException
    from mlflow.protos.databricks_pb2 import RESOURCE_ALREADY_EXISTS, ErrorCode

    return isinstance(err, MlflowException) and err.error_code == ErrorCode.Name(RESOURCE_ALREADY_EXISTS)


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
    """Open the job's run (or yield None when tracking is off) and always close it; if the tracking
    server stops answering, the run is left to the next run of the same command to close."""
    if not cfg.tracking.enabled:
        yield None
        return
    uri = tracking_uri(cfg)
    client = client_for(uri)
    tags = {TAG_COMMIT: git_commit(), TAG_ROLE: "job", "mpl.output_dir": str(output_dir)}
    # before the run exists: no moment where SIGTERM would strand it
    with _sigterm_as_exception(), server_errors(uri):
        parent = sweep_parent(output_dir)
        if parent:
            tags.update({TAG_PARENT: parent, TAG_SWEEP: parent, TAG_SWEEP_NAME: client.get_run(parent).info.run_name})
        run_id = open_run(client, str(cfg.tracking.experiment), key, run_name, tags)
        status: str | None = "FAILED"
        try:
            yield JobRun(client, run_id)
            status = "FINISHED"
        except (KeyboardInterrupt, Terminated):
            status = "KILLED"
            raise
        except Exception as err:
            if server_lost(err):
                status = None
            raise
        finally:
            if status:
                client.set_terminated(run_id, status)


def log_config(run: JobRun, cfg: DictConfig, output_dir: Path) -> None:
    path = output_dir / "config.yaml"
    path.write_text(OmegaConf.to_yaml(cfg, resolve=True))
    run.log_artifact(path)
