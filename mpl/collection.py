"""``job=collect``: execute plans at random and keep every (state, plan, progress) triplet."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from mpl.components import Components
from mpl.dataset import SCHEMA_VERSION, WINDOW, Dataset
from mpl.evaluation import EpisodeRecord, iter_episodes, split_root
from mpl.execution import Episode
from mpl.features import trace_window
from mpl.version import git_commit


def collect(cfg: DictConfig, desc: str = "collect", components: Components | None = None) -> tuple[Dataset, list[EpisodeRecord]]:
    """Run ``eval.n_envs`` episodes of ``eval.split`` and turn each segment into a sample."""
    columns: dict[str, list] = {k: [] for k in ("window", "context", "progress", "plan", "episode", "env_seed", "start", "length")}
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
    arrays = {
        k: np.asarray(v, dtype=np.float64 if k in ("window", "context", "progress") else np.int64)
        for k, v in columns.items()
    }
    metadata = {
        "schema_version": SCHEMA_VERSION,
        "n_samples": len(arrays["progress"]),
        "n_episodes": len(records),
        "split": cfg.eval.split,
        "split_root": split_root(cfg, cfg.eval.split),
        "episode_indices": [0, int(cfg.eval.n_envs)],
        "seed": int(cfg.seed),
        "uncertainty": float(cfg.task.uncertainty),
        "ensemble_size": int(cfg.ensemble.size),
        "code_version": git_commit(),
        "config": OmegaConf.to_yaml(cfg, resolve=True),
    }
    return Dataset(arrays, metadata), records


def dataset_input(dataset: Dataset, path: Path):
    """The dataset as an MLflow input entity (name, digest, source, schema, profile)."""
    import json

    from mlflow.entities import Dataset as MlflowDataset

    schema = {k: list(v.shape[1:]) for k, v in dataset.arrays.items()}
    profile = {"n_samples": len(dataset), "n_episodes": dataset.n_episodes,
               "split": dataset.metadata.get("split"), "uncertainty": dataset.metadata.get("uncertainty")}
    return MlflowDataset(name=f"triplets-{dataset.digest()[:8]}", digest=dataset.digest(), source_type="local",
                         source=str(Path(path).resolve()), schema=json.dumps(schema), profile=json.dumps(profile))
