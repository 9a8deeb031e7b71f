"""The jobs ``run.py`` runs; importing this package registers what ``conf/`` composes with: the
config schema and the resolvers ``${mpl_root:}`` (the project's folder) and ``${mpl_store:}``
(the embedded MLflow store, by absolute URI)."""

from omegaconf import OmegaConf

from mpl import PROJECT_ROOT
from mpl.records.tracking import default_store_uri

OmegaConf.register_new_resolver("mpl_root", lambda: str(PROJECT_ROOT), replace=True)
OmegaConf.register_new_resolver("mpl_store", default_store_uri, replace=True)

from mpl.jobs import schema  # noqa: E402,F401 - registers the config schema conf/config.yaml builds on
