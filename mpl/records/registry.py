"""Trained models by file or by MLflow URI: ``selector.model`` and the ``models.*`` keys.

A file path is read directly; ``models:/NAME/VERSION``, ``models:/NAME/latest`` and
``runs:/ID/model`` are downloaded from the tracking store first. Either way only a ``model.pt``
is read, with ``weights_only`` (:func:`mpl.method.learning.read_regressor`): loading runs no code.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from mpl.method.learning import MODEL_FILE, ModelError, Regressor, read_regressor
from mpl.records.tracking import client_for


def load_regressor(source: str, tracking_uri: str | None = None) -> Regressor:
    """A model from a file path or an MLflow model URI (``models:/NAME/VERSION``, ``models:/NAME/latest``,
    ``runs:/ID/model``). Either way only a ``model.pt`` is read, with ``weights_only``: loading runs no code."""
    if source is None or str(source) in ("", "???"):
        raise ModelError("selector.model is not set: give a model file or an MLflow model URI")
    source = str(source)
    if not source.startswith(("models:/", "runs:/")):
        path = Path(source)
        if not path.is_file():
            raise ModelError(f"selector.model: no model file at {path}")
        return read_regressor(path, source)
    with tempfile.TemporaryDirectory(prefix="mpl-model-") as folder:
        path = download_model(source, tracking_uri, Path(folder))
        if not path.is_file():
            raise ModelError(f"selector.model: {source} holds no {MODEL_FILE} (a model that an older mpl logged "
                             "as an MLflow pytorch pickle is never loaded: train it again)")
        return read_regressor(path, source)


def download_model(uri: str, tracking_uri: str | None, folder: Path) -> Path:
    """The ``model.pt`` of a registered model version or of a run's artifacts, downloaded into ``folder``."""
    import mlflow.artifacts
    from mlflow.exceptions import MlflowException

    if not tracking_uri:
        raise ModelError(f"selector.model: {uri} needs tracking.uri, the store that holds it")
    try:
        artifacts = _version_source(client_for(tracking_uri), uri) if uri.startswith("models:/") else uri
        local = Path(mlflow.artifacts.download_artifacts(artifact_uri=artifacts, dst_path=str(folder),
                                                         tracking_uri=tracking_uri, registry_uri=tracking_uri))
    except (MlflowException, OSError) as err:
        raise ModelError(f"selector.model: cannot load {uri} from {tracking_uri} ({err})") from err
    return local if local.is_file() else local / MODEL_FILE


def _version_source(client, uri: str) -> str:
    """Where the artifacts of ``models:/NAME/VERSION`` (or ``/latest``, the highest version) are."""
    name, _, version = uri.removeprefix("models:/").partition("/")
    if version == "latest":
        versions = [int(v.version) for v in client.search_model_versions(f"name = '{name}'")]
        if not versions:
            raise ModelError(f"selector.model: no model named {name!r} is registered in {client.tracking_uri}")
        version = str(max(versions))
    elif not version.isdigit():
        raise ModelError(f"selector.model: {uri} must be models:/NAME/VERSION or models:/NAME/latest")
    return client.get_model_version_download_uri(name, version)


