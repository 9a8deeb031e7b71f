"""mpl: meta-policy learning over plan ensembles (Chamzas et al.).

Five layers, each importing only those below it (``lint-imports`` checks it, see pyproject.toml):

- :mod:`mpl.gym`: the skills as Gymnasium environments, and the RL baselines trained on them;
- :mod:`mpl.jobs`: what ``run.py`` runs: the config schema, evaluation, collection, training,
  executors, caches, sweeps and the paper's pipelines;
- :mod:`mpl.records`: what a run leaves: MLflow tracking and its model registry, rerun
  recordings, summaries and figures;
- :mod:`mpl.method`: the method itself (Algorithm 1): interfaces, ensemble, execution,
  features, dataset and the learned ``best``;
- :mod:`mpl.core`: checks, geometry, random streams, atomic files, the code version.
"""

from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parents[1]
