"""The pipelines ``run.py`` runs by ``job=NAME`` (``conf/job/NAME.yaml``: ``_target_: mpl.jobs.pipelines.run``).

Each pipeline module declares its steps and report (a :class:`mpl.jobs.steps.Pipeline`) and
imports no other pipeline (an import-linter contract in ``pyproject.toml``); a pipeline made of
others' steps is composed here: ``baselines`` runs the data-efficiency steps too, and its report
ends with their section.
"""

from __future__ import annotations

import functools
from pathlib import Path

from omegaconf import DictConfig

from mpl.jobs import baselines, efficiency
from mpl.jobs.images import IMAGES
from mpl.jobs.modes import MODES
from mpl.jobs.objects import OBJECTS
from mpl.jobs.paper import PAPER
from mpl.jobs.steps import Pipeline, chain, run_pipeline
from mpl.jobs.transfer import TRANSFER

PIPELINES: dict[str, Pipeline] = {
    "paper": PAPER,
    "transfer": TRANSFER,
    "images": IMAGES,
    "objects": OBJECTS,
    "modes": MODES,
    "data_efficiency": efficiency.EFFICIENCY,
    "baselines": Pipeline(chain(baselines.baseline_steps, efficiency.efficiency_steps),  # "collect" is the same step
                          functools.partial(baselines.write_baseline_report, appendix=efficiency.appendix)),
}


def run(cfg: DictConfig, out: Path) -> dict:
    """Run ``cfg.job``'s pipeline (:data:`PIPELINES`) and write its report."""
    return run_pipeline(PIPELINES[cfg.job.name], cfg, out)
