"""mpl: meta-policy learning over plan ensembles (Chamzas et al.)."""

from pathlib import Path

from omegaconf import OmegaConf

PROJECT_ROOT = Path(__file__).resolve().parents[1]

#: ``${mpl_root:}`` in configs: the project's folder.
OmegaConf.register_new_resolver("mpl_root", lambda: str(PROJECT_ROOT), replace=True)
#: ``${mpl_store:}`` in configs: the embedded MLflow store, by absolute URI.
OmegaConf.register_new_resolver(
    "mpl_store", lambda: f"sqlite:///{PROJECT_ROOT / 'outputs' / 'mlflow.db'}", replace=True
)

from mpl import schema  # noqa: E402,F401 - registers the config schema conf/config.yaml builds on
