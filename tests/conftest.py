import os
import warnings
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"

os.environ.setdefault("MLFLOW_DISABLE_TELEMETRY", "true")
warnings.filterwarnings("ignore", message=".*libvulkan.*")


def compose_config(*overrides: str) -> DictConfig:
    with initialize_config_dir(str(CONF), version_base="1.3"):
        return compose("config", overrides=list(overrides))


@pytest.fixture(scope="session")
def components():
    """Real plugins (SAPIEN, Pinocchio, toppra) for the default config, built once."""
    from mpl.components import build_components

    return build_components(compose_config())


@pytest.fixture(scope="session")
def exact_components():
    """The same plugins with no position error: a plan for the estimate fits the world."""
    from mpl.components import build_components

    return build_components(compose_config("task.uncertainty=0"))
