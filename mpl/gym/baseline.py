"""RL baselines (``+experiment=rl_baseline``): a stable-baselines3 agent trained on the skill's
Gymnasium environment (:mod:`mpl.gym.env`), then run on the test environments like any method.

Training: ``rl.timesteps`` environment steps on the train split (environments drawn from its first
``rl.train_envs``), the task at ``task.uncertainty = rl.train_uncertainty``; its curves (every
value stable-baselines3 logs: episode return, length and success rate, losses) go to the job's
MLflow run, step = timesteps, and to ``training/progress.csv``. The trained policy's weights
are kept in ``cache.dir/rl/<key>/policy.pt`` (with ``cache.episodes``; the key covers every setting
that changes training and the code version), so the same agent evaluated at another
``task.uncertainty`` is not trained again; they are read with ``torch.load(weights_only=True)``.
Evaluation: the deterministic policy on ``eval.n_envs`` environments of ``eval.split`` (the
environments ``run.py`` runs as episodes ``0..n-1``), summarised as :func:`mpl.jobs.app.evaluate_job`
does (``summary.json``, ``episodes.csv``), so the rows join the other methods' tables.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, cast

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.logger import CSVOutputFormat, KVWriter, Logger
from stable_baselines3.common.monitor import Monitor

from mpl.core.checks import ConfigError
from mpl.gym.env import MplEnv
from mpl.jobs.app import choices, job_params, task_point
from mpl.jobs.components import axis_values, build_task
from mpl.jobs.keys import result_key
from mpl.jobs.store import job_key
from mpl.records.summary import EpisodeRecord, format_table, summarize, write_episodes, write_summary
from mpl.records.tracking import JobRun, flatten, job_run, log_config

ALGORITHMS: dict[str, type[BaseAlgorithm]] = {"sac": SAC, "ppo": PPO}


class MlflowOutput(KVWriter):
    """stable-baselines3's logged values as metrics of an MLflow run, at step = timesteps so far."""

    def __init__(self, run: JobRun) -> None:
        self.run = run

    def write(self, key_values: dict[str, Any], key_excluded: dict, step: int = 0) -> None:
        numbers = {k: float(v) for k, v in key_values.items() if isinstance(v, (int, float, np.number)) and np.isfinite(v)}
        if numbers:
            self.run.log_metrics(numbers, step=step)


def label(cfg: DictConfig) -> str:
    return str(cfg.label or f"rl/{cfg.rl.algorithm}")


def training_config(cfg: DictConfig) -> DictConfig:
    """``cfg`` as training sees it: the train split's first ``rl.train_envs``, the task at ``rl.train_uncertainty``."""
    train = cfg.copy()
    train.eval.split, train.eval.n_envs = "train", int(cfg.rl.train_envs)
    train.task.uncertainty = float(cfg.rl.train_uncertainty)
    return train


def hyperparameters(cfg: DictConfig) -> dict[str, Any]:
    """``rl.hyperparameters.<algorithm>``: keyword arguments of the algorithm over its defaults."""
    return cast(dict, OmegaConf.to_container(cfg.rl.hyperparameters.get(str(cfg.rl.algorithm)) or OmegaConf.create({}), resolve=True))


def policy_key(cfg: DictConfig) -> str:
    """What decides the trained policy: training's config (not ``task.uncertainty``, which only evaluation uses) and the code."""
    train = training_config(cfg)
    return result_key(train, ("task", "simulator", "sensors", "gym", "seeds", "seed"), build_task(train).assets,
                      {"max_steps": int(cfg.eval.max_steps), "algorithm": str(cfg.rl.algorithm),
                       "timesteps": int(cfg.rl.timesteps), "train_envs": int(cfg.rl.train_envs),
                       "hyperparameters": hyperparameters(cfg)})


def new_agent(cfg: DictConfig, env) -> BaseAlgorithm:
    return ALGORITHMS[str(cfg.rl.algorithm)]("MlpPolicy", env, seed=int(cfg.seed), device="cpu", **hyperparameters(cfg))


def checked_agent(cfg: DictConfig, env) -> BaseAlgorithm:
    """:func:`new_agent`, hyperparameters the algorithm does not take refused as a ConfigError naming the key."""
    try:
        return new_agent(cfg, env)
    except (TypeError, ValueError) as err:
        raise ConfigError(f"rl.hyperparameters.{cfg.rl.algorithm}: {err}") from None


def check(cfg: DictConfig) -> None:
    """The job's own settings (``job.check``): the environments build, the algorithm takes its hyperparameters."""
    if cfg.rl is None:
        raise ConfigError("job=rl_baseline needs the rl settings: run it as +experiment=rl_baseline")
    env = MplEnv(training_config(cfg))
    checked_agent(cfg, env)
    env.close()


def train_agent(cfg: DictConfig, out: Path, run: JobRun | None) -> tuple[BaseAlgorithm, dict[str, float]]:
    """A new agent trained on the training environments; its curves logged (see the module docstring)."""
    env = Monitor(MplEnv(training_config(cfg)))
    agent = checked_agent(cfg, env)
    folder = out / "training"
    folder.mkdir(parents=True, exist_ok=True)
    agent.set_logger(Logger(str(folder), [CSVOutputFormat(str(folder / "progress.csv")), *([MlflowOutput(run)] if run else [])]))
    start = time.perf_counter()
    agent.learn(int(cfg.rl.timesteps), progress_bar=bool(cfg.rl.progress_bar))
    stats = {"train_wall_time": time.perf_counter() - start, "train_timesteps": int(agent.num_timesteps),
             "train_episodes": len(env.get_episode_rewards())}
    env.close()
    return agent, stats


def trained_agent(cfg: DictConfig, out: Path, run: JobRun | None) -> tuple[BaseAlgorithm, dict[str, Any]]:
    """The agent of this config: from the cache if trained before, else trained now (and cached)."""
    path = Path(cfg.cache.dir) / "rl" / policy_key(cfg) / "policy.pt"
    if cfg.cache.episodes and path.is_file():
        saved = torch.load(path, weights_only=True)
        agent = new_agent(cfg, MplEnv(training_config(cfg)))
        agent.policy.load_state_dict(saved["policy"])
        return agent, {**saved["stats"], "policy": str(path), "trained_now": False}
    agent, stats = train_agent(cfg, out, run)
    if cfg.cache.episodes:
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save({"policy": agent.policy.state_dict(), "stats": stats}, path)
    return agent, {**stats, "policy": str(path) if cfg.cache.episodes else "", "trained_now": True}


def run_episode(agent: BaseAlgorithm, env: MplEnv, split: str, index: int) -> EpisodeRecord:
    """Environment ``index`` of ``split`` with the agent's deterministic actions, as a table row."""
    start = time.perf_counter()
    obs, info = env.reset(options={"split": split, "index": index})
    env_seed, done = info["env_seed"], False
    while not done:
        action, _ = agent.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    return EpisodeRecord(index, env_seed, bool(info["is_success"]), int(info["steps"]), float(info["distance_to_goal"]),
                         0, "", "", 0.0, time.perf_counter() - start)


def rl_params(cfg: DictConfig) -> dict[str, object]:
    return {f"rl.{k}": v for k, v in flatten(cast(dict, OmegaConf.to_container(cfg.rl, resolve=True))).items()}


def rl_job(cfg: DictConfig, out: Path) -> Mapping[str, Any]:
    """Train (or load) the agent, run it on the evaluation environments, write and log the summary."""
    check(cfg)  # a bad setting fails here, before any run exists (run.py has checked already)
    extra = {"rl": OmegaConf.to_container(cfg.rl, resolve=True), "gym": OmegaConf.to_container(cfg.gym, resolve=True)}
    return baseline_job(cfg, out, label(cfg), rl_params(cfg), extra, trained_agent)


def baseline_job(cfg: DictConfig, out: Path, name: str, params: Mapping[str, object], extra: Any,
                 trained: Callable[[DictConfig, Path, JobRun | None], tuple[Any, dict[str, Any]]]) -> Mapping[str, Any]:
    """A policy learnt end to end (``trained`` gives it, with ``predict(obs, deterministic)`` and its
    training stats) run on the evaluation environments; the summary written and logged as
    :func:`mpl.jobs.app.evaluate_job` does. ``params`` and ``extra`` (the job key's) are its own settings."""
    torch.set_num_threads(1)  # small networks: a second thread does not help, and on shared cores it costs much
    env = MplEnv(cfg)
    task = env.task
    with job_run(cfg, f"{cfg.name} {name} {task_point(cfg, task)}", out, job_key(cfg, "", task.assets, extra=extra)) as run:
        if run:
            run.log_params({**job_params(cfg, name, task), **params})
            log_config(run, cfg, out)
        agent, stats = trained(cfg, out, run)
        start = time.perf_counter()
        records = [run_episode(agent, env, str(cfg.eval.split), i) for i in range(int(cfg.eval.n_envs))]
        summary = summarize(records)
        info = {"method": name, **axis_values(cfg, task), "simulator": choices(cfg)["simulator"], "split": cfg.eval.split,
                "seed": int(cfg.seed), "wall_time": time.perf_counter() - start, **stats}
        write_episodes(out / "episodes.csv", records)
        write_summary(out / "summary.json", summary, {name: summary}, info)
        if run:
            run.log_metrics({**summary, "wall_time": info["wall_time"], "train_wall_time": stats["train_wall_time"]})
            for path in (out / "episodes.csv", out / "summary.json", *(out / "training").glob("*.csv")):
                run.log_artifact(path)
    env.close()
    trained_now = "trained" if stats["trained_now"] else "loaded from the cache, trained"
    print(f"\n{cfg.name}: {name} {trained_now} on {stats['train_timesteps']} timesteps ({stats['train_episodes']} episodes, "
          f"{stats['train_wall_time']:.0f} s); {task_point(cfg, task)}, {cfg.eval.split} split -> {out}")
    print(format_table({name: summary}))
    return summary
