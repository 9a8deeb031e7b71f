"""An outside package that adds ``selector=first_plan`` to mpl without editing mpl.

Put this folder on PYTHONPATH (or pip-install a package like it) and add its config folder
to Hydra's search path: ``python run.py hydra.searchpath=[pkg://mpl_example_plugin.conf] selector=first_plan``.
"""
