"""The options of the config groups, from every place Hydra looks for them.

Hydra composes a run from its config search path: mpl's ``conf/``, the paths that the
SearchPathPlugins of installed packages add (a package's ``hydra_plugins/<name>/__init__.py``),
and in a running app the user's ``hydra.searchpath``. Whatever lists a group's options (error
messages naming the allowed ones, the Gymnasium skills) reads that same search path here, so an
option an installed package adds is listed like one of ``conf/``.
"""

from __future__ import annotations

from hydra._internal.config_repository import ConfigRepository
from hydra._internal.config_search_path_impl import ConfigSearchPathImpl
from hydra._internal.utils import create_config_search_path
from hydra.core.config_search_path import ConfigSearchPath
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from mpl import PROJECT_ROOT


def search_path() -> ConfigSearchPath:
    """The running app's search path (what it composed with, ``hydra.searchpath`` included);
    outside one, mpl's ``conf/`` and the installed SearchPathPlugins' paths, as ``run.py`` starts."""
    if not HydraConfig.initialized():
        return create_config_search_path(str(PROJECT_ROOT / "conf"))
    path = ConfigSearchPathImpl()
    for source in HydraConfig.get().runtime.config_sources:
        path.append(source.provider, f"{source.schema}://{source.path}")
    return path


def group_options(group: str) -> list[str]:
    """The options of config group ``group`` (``selector``, ``hydra/launcher``), sorted."""
    return ConfigRepository(search_path()).get_group_options(group)


def option_configs(group: str) -> dict[str, DictConfig]:
    """Each option of ``group`` and its config (the file as written, before composition)."""
    repository = ConfigRepository(search_path())
    configs = {name: repository.load_config(f"{group}/{name}") for name in repository.get_group_options(group)}
    return {name: result.config if isinstance(result.config, DictConfig) else OmegaConf.create()
            for name, result in configs.items() if result is not None}
