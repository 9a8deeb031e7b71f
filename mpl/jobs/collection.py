"""``job=collect``: execute plans at random and keep every (state, plan, progress) triplet."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig, OmegaConf

from mpl.core.version import git_commit
from mpl.jobs.components import Components, axis_values, build_components
from mpl.jobs.evaluation import iter_episodes, split_root
from mpl.method.dataset import FIELDS, IMAGE_DTYPE, SCHEMA_VERSION, WINDOW, Dataset, layout_metadata
from mpl.method.execution import Episode
from mpl.method.features import trace_window
from mpl.records.summary import EpisodeRecord


def collect(cfg: DictConfig, desc: str = "collect", components: Components | None = None) -> tuple[Dataset, list[EpisodeRecord]]:
    """Run ``eval.n_envs`` episodes of ``eval.split`` and turn each segment into a sample, followed
    by one per probe of its plan (``collect.probe_every``); with the depth image at each where a
    camera is configured."""
    components = components or build_components(cfg)
    camera = components.simulator.camera
    columns: dict[str, list] = {k: [] for k in (*FIELDS, *(("image",) if camera else ()))}
    records = []
    for record, episode in iter_episodes(cfg, range(cfg.eval.n_envs), desc=desc, components=components):
        records.append(record)
        if not isinstance(episode, Episode):  # a failed episode leaves no triplets
            continue
        for segment in episode.segments:
            for probe in segment.samples():
                row = {"window": trace_window(episode.observations, probe.step, WINDOW), "context": probe.context,
                       "progress": probe.progress, "plan": segment.plan, "episode": record.index,
                       "env_seed": record.env_seed, "start": probe.step, "length": segment.end - probe.step,
                       "offset": probe.step - segment.start, "image": probe.image}
                for name, column in columns.items():
                    column.append(row[name])
    dtypes = {"window": np.float64, "context": np.float64, "progress": np.float64, "image": IMAGE_DTYPE}
    arrays = {k: np.asarray(v, dtype=dtypes.get(k, np.int64)) for k, v in columns.items()}
    metadata = {
        "schema_version": SCHEMA_VERSION,
        "layout": layout_metadata(components.task.observation_layout, None if camera is None else (camera.height, camera.width),
                                  len(components.planner.modes)),
        "n_samples": len(arrays["progress"]),
        "n_episodes": len(records),
        "split": cfg.eval.split,
        "split_root": split_root(cfg, cfg.eval.split),
        "episode_indices": [0, int(cfg.eval.n_envs)],
        "seed": int(cfg.seed),
        "uncertainty_axes": axis_values(cfg, components.task),
        "ensemble_size": int(cfg.ensemble.size),
        "code_version": git_commit(),
        "config": OmegaConf.to_yaml(cfg, resolve=True),
    }
    return Dataset(arrays, metadata), records

