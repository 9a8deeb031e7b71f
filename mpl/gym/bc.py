"""Behaviour cloning (``+experiment=bc_baseline``): a policy network trained on the (observation,
action) pairs of the successful episodes of the meta-policy's training collection, then run on
the test environments as the RL baselines are (:func:`mpl.gym.baseline.baseline_job`).

Demonstrations: the collection's episodes (``+experiment=collect``'s settings: ``bc.episodes``
train-split episodes at ``task.uncertainty = bc.train_uncertainty``, random selection among the
ensemble's plans, the progress rule), run with the same config and seeds, so they are the same
episodes (read from the episode cache when the collection ran with this code). Of those that
succeeded, every timestep's observation and the joint targets executed after it, as the
environment's actions (:meth:`mpl.gym.env.JointActions.actions`; in ``delta`` mode the targets'
difference from the joints over ``gym.max_delta``, clipped to [-1, 1]).

Policy: the observation normalised by the demonstrations' mean and standard deviation,
``bc.hidden`` ReLU layers, a tanh to [-1, 1]; MSE on the actions, Adam, early stopping on the loss
of the validation episodes (``bc.val_fraction`` of the successful episodes, whole episodes).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from torch import nn
from tqdm import tqdm

from mpl.core.checks import ConfigError
from mpl.gym.baseline import baseline_job
from mpl.gym.env import joint_actions
from mpl.jobs.components import build_task
from mpl.jobs.evaluation import iter_episodes
from mpl.method.execution import Episode
from mpl.method.learning import split_by_episode, train_regressor
from mpl.records.tracking import JobRun, flatten


class BCPolicy(nn.Module):
    """Observation to action: normalised input, ReLU layers of ``hidden`` units, tanh output.

    It has what :func:`mpl.method.learning.train_regressor` fits (``mean``/``std`` buffers for the
    inputs, no image ``encoder``), and what :func:`mpl.gym.baseline.run_episode` calls (``predict``)."""

    encoder = None
    mean: torch.Tensor  # buffers (register_buffer)
    std: torch.Tensor

    def __init__(self, obs_dim: int, action_dim: int, hidden: Sequence[int]) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        width = obs_dim
        for units in hidden:
            layers += [nn.Linear(width, units), nn.ReLU()]
            width = units
        self.net = nn.Sequential(*layers, nn.Linear(width, action_dim), nn.Tanh())
        self.register_buffer("mean", torch.zeros(obs_dim))
        self.register_buffer("std", torch.ones(obs_dim))

    def forward(self, x: torch.Tensor, image: None = None) -> torch.Tensor:
        return self.net((x - self.mean) / self.std)

    @torch.no_grad()
    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        self.eval()
        return self(torch.as_tensor(np.asarray(obs)[None], dtype=torch.float32))[0].numpy(), None


def collection_config(cfg: DictConfig) -> DictConfig:
    """``cfg`` as the collection ran: ``bc.episodes`` of the train split at ``bc.train_uncertainty``."""
    collect = cfg.copy()
    collect.eval.split, collect.eval.n_envs = "train", int(cfg.bc.episodes)
    collect.task.uncertainty = float(cfg.bc.train_uncertainty)
    collect.record.episodes = []
    return collect


def demonstrations(cfg: DictConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Observations, actions and episode indices of every step of the collection's successful episodes."""
    collect = collection_config(cfg)
    joints = build_task(cfg).observation_layout.slices["joints"]
    mapping = joint_actions(cfg)
    obs, actions, episodes = [], [], []
    for record, episode in iter_episodes(collect, range(int(collect.eval.n_envs)), desc="demonstrations"):
        if isinstance(episode, Episode) and episode.success and episode.steps:
            states = episode.observations[:-1]
            obs.append(states)
            actions.append(mapping.actions(episode.actions, states[:, joints]))
            episodes.append(np.full(len(states), record.index))
    if len(episodes) < 2:
        raise ConfigError(f"bc.episodes: {cfg.bc.episodes} episodes gave {len(episodes)} successful ones; "
                          "behaviour cloning needs at least 2 (one to validate on)")
    return np.concatenate(obs), np.concatenate(actions), np.concatenate(episodes)


def trained_policy(cfg: DictConfig, out: Path, run: JobRun | None) -> tuple[BCPolicy, dict[str, Any]]:
    """A policy fitted to the demonstrations (see the module docstring); its losses logged to ``run``."""
    start = time.perf_counter()
    x, y, episodes = demonstrations(cfg)
    train_mask, _ = split_by_episode(episodes, float(cfg.bc.val_fraction), int(cfg.seed))
    torch.manual_seed(int(cfg.seed))
    policy = BCPolicy(x.shape[1], y.shape[1], list(cfg.bc.hidden))
    with tqdm(total=int(cfg.bc.epochs), desc="train BC", unit="epoch") as bar:
        def on_epoch(epoch: int, train_loss: float, val_loss: float) -> None:
            bar.update()
            bar.set_postfix(train=f"{train_loss:.4f}", val=f"{val_loss:.4f}")
            if run:
                run.log_metrics({"bc_train_loss": train_loss, "bc_val_loss": val_loss}, step=epoch)

        # BCPolicy has what train_regressor fits (mean, std, no encoder) but is no ProgressRegressor
        result = train_regressor(x, y, train_mask, policy, seed=int(cfg.seed), epochs=int(cfg.bc.epochs),  # type: ignore[arg-type]
                                 batch_size=int(cfg.bc.batch_size), lr=float(cfg.bc.lr), weight_decay=0.0,
                                 patience=int(cfg.bc.patience), on_epoch=on_epoch)
    stats = {"train_wall_time": time.perf_counter() - start, "train_timesteps": len(x),
             "train_episodes": len(np.unique(episodes)), "best_val_loss": min(result.val_loss),
             "best_epoch": result.best_epoch, "trained_now": True}
    return policy, stats


def check(cfg: DictConfig) -> None:
    """The job's own settings (``job.check``)."""
    if cfg.get("bc") is None:
        raise ConfigError("job=bc_baseline needs the bc settings: run it as +experiment=bc_baseline")


def bc_job(cfg: DictConfig, out: Path) -> Mapping[str, Any]:
    """Fit the policy to the demonstrations, run it on the evaluation environments, write and log the summary."""
    check(cfg)
    settings = cast(dict, OmegaConf.to_container(cfg.bc, resolve=True))
    params = {f"bc.{k}": v for k, v in flatten(settings).items()}
    extra = {"bc": settings, "gym": OmegaConf.to_container(cfg.gym, resolve=True)}
    return baseline_job(cfg, out, str(cfg.label or "BC"), params, extra, trained_policy)
