"""The jobs ``run.py`` runs; importing this package registers what ``conf/`` composes with: the
config schema and the resolvers ``${mpl_root:}`` (the project's folder), ``${mpl_store:}``
(the embedded MLflow store, by absolute URI) and ``${mpl_modes:}`` (how many contact modes the
configured planner's plans take: the entries of ``planner.weights``, 0 without; the feature sets'
``modes``)."""

from typing import Any

from omegaconf import OmegaConf

from mpl import PROJECT_ROOT
from mpl.records.tracking import default_store_uri

OmegaConf.register_new_resolver("mpl_root", lambda: str(PROJECT_ROOT), replace=True)
OmegaConf.register_new_resolver("mpl_store", default_store_uri, replace=True)


def _modes(*, _root_: Any) -> int:
    weights = OmegaConf.select(_root_, "planner.weights", default=None)
    return 0 if weights is None else len(weights)


OmegaConf.register_new_resolver("mpl_modes", _modes, replace=True)

from mpl.jobs import schema  # noqa: E402,F401 - registers the config schema conf/config.yaml builds on
