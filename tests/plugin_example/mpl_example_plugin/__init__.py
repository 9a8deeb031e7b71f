"""An outside package that adds ``selector=first_plan`` and ``skill=short_drawer_close`` to mpl without editing mpl.

Installed (``pip install tests/plugin_example``), its SearchPathPlugin
(``hydra_plugins/mpl_example_plugin/``) adds this package's ``conf/`` to Hydra's search path:
``python run.py selector=first_plan``. Where only this module is importable (without the
SearchPathPlugin), its ``conf/`` can be named by hand:
``python run.py hydra.searchpath=[pkg://mpl_example_plugin.conf] selector=first_plan``.
"""
