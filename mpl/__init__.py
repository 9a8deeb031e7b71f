"""mpl: meta-policy learning over plan ensembles (Chamzas et al.)."""

from pathlib import Path

from omegaconf import OmegaConf

PROJECT_ROOT = Path(__file__).resolve().parents[1]

#: ``${mpl_root:}`` in configs: the project's folder.
OmegaConf.register_new_resolver("mpl_root", lambda: str(PROJECT_ROOT), replace=True)

from mpl import schema  # noqa: E402,F401 - registers the config schema conf/config.yaml builds on
from mpl.tracking import default_store_uri  # noqa: E402

#: ``${mpl_store:}`` in configs: the embedded MLflow store, by absolute URI.
OmegaConf.register_new_resolver("mpl_store", default_store_uri, replace=True)
