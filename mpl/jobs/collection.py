"""``job=collect``: execute plans at random and keep every (state, plan, progress) triplet."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig, OmegaConf

from mpl.core.version import git_commit
from mpl.jobs.components import Components, axis_values, build_components
from mpl.jobs.evaluation import iter_episodes, split_root
from mpl.method.dataset import IMAGE_DTYPE, SCHEMA_VERSION, WINDOW, Dataset, layout_metadata
from mpl.method.execution import Episode
from mpl.method.features import trace_window
from mpl.records.summary import EpisodeRecord


def collect(cfg: DictConfig, desc: str = "collect", components: Components | None = None) -> tuple[Dataset, list[EpisodeRecord]]:
    """Run ``eval.n_envs`` episodes of ``eval.split`` and turn each segment into a sample (with
    the depth image at its choice where a camera is configured)."""
    components = components or build_components(cfg)
    camera = components.simulator.camera
    names = ("window", "context", "progress", "plan", "episode", "env_seed", "start", "length", *(("image",) if camera else ()))
    columns: dict[str, list] = {k: [] for k in names}
    records = []
    for record, episode in iter_episodes(cfg, range(cfg.eval.n_envs), desc=desc, components=components):
        records.append(record)
        if not isinstance(episode, Episode):  # a failed episode leaves no triplets
            continue
        for segment in episode.segments:
            columns["window"].append(trace_window(episode.observations, segment.start, WINDOW))
            columns["context"].append(segment.context)
            columns["progress"].append(segment.progress)
            columns["plan"].append(segment.plan)
            columns["episode"].append(record.index)
            columns["env_seed"].append(record.env_seed)
            columns["start"].append(segment.start)
            columns["length"].append(segment.end - segment.start)
            if camera:
                columns["image"].append(segment.image)
    dtypes = {"window": np.float64, "context": np.float64, "progress": np.float64, "image": IMAGE_DTYPE}
    arrays = {k: np.asarray(v, dtype=dtypes.get(k, np.int64)) for k, v in columns.items()}
    metadata = {
        "schema_version": SCHEMA_VERSION,
        "layout": layout_metadata(components.task.observation_layout, camera and (camera.height, camera.width)),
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

