"""Hydra finds this SearchPathPlugin in every installed ``hydra_plugins`` package (a namespace
package: ``hydra_plugins/`` itself has no ``__init__.py``), so installing ``mpl-example-plugin``
adds its config options to mpl's: no ``hydra.searchpath`` to type."""

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin


class MplExamplePluginSearchPath(SearchPathPlugin):
    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        search_path.append(provider="mpl-example-plugin", path="pkg://mpl_example_plugin.conf")
