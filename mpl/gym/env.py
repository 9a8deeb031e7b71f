"""One Gymnasium environment over a composed config: the configured task in the configured simulator.

Observation: the task's observation vector (:meth:`mpl.method.interfaces.Observation.vector`:
end-effector pose, arm joints, object joints; float32; with ``gym.gripper`` above 0, the finger
positions and the grasp (1 or 0) after it), or, with a camera (``sensors=depth``), a dict
of that vector (``"state"``) and the depth image (``"depth"``, float32 metres, height x width).
Action: 7 numbers in [-1, 1], one per arm joint, turned into joint-position targets as ``gym.action``
says (``delta``: the joints' positions plus ``action * gym.max_delta`` rad; ``absolute``: the joint
range scaled to [-1, 1]), then clipped to the robot's joint limits (``gym.robot``); with
``gym.gripper`` above 0 (the grasping skills), an eighth sets the hand's opening, [-1, 1] onto
[0, ``gym.gripper``] m. Components outside
[-1, 1] are clipped to it; an action of the wrong shape or with a non-finite component is refused with
a ValueError before anything reaches the simulator. Reward: the task's progress in the step, the
distance to goal before it minus after it (``task.goal.distance``). Terminated when the goal is
reached, truncated after ``eval.max_steps`` steps.

Environments are the project's splits (:func:`mpl.core.rng.environment_seed`): ``reset(options=
{"split": S, "index": I})`` builds environment I of split S (the one ``run.py eval.split=S`` runs
as episode I); without ``index`` it is drawn uniformly from the first ``eval.n_envs`` of the split by
the environment's random generator (seeded by ``reset(seed=...)``); without ``split``, ``eval.split``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.utils import instantiate
from omegaconf import DictConfig

from mpl import PROJECT_ROOT
from mpl.core.checks import choice, number
from mpl.core.options import group_options
from mpl.core.rng import environment_seed
from mpl.jobs.components import build_simulator, build_task
from mpl.jobs.evaluation import split_root
from mpl.jobs.schema import SPLITS, ActionMode, Split, build
from mpl.method.interfaces import Observation, SimulationError

#: What ``reset(options=...)`` reads.
RESET_OPTIONS = ("split", "index")


@dataclass(frozen=True)
class JointActions:
    """Actions in [-1, 1] per joint to joint-position targets within ``lower``..``upper`` (see the module docstring)."""

    mode: ActionMode
    lower: np.ndarray
    upper: np.ndarray
    max_delta: float
    gripper: float = 0.0  # the hand's widest opening (m); 0: actions hold no opening

    @property
    def dim(self) -> int:
        return len(self.lower) + (self.gripper > 0)

    def targets(self, action: Any, joints: np.ndarray) -> np.ndarray:
        """The joint targets of ``action`` with the arm at ``joints`` (and the hand's opening after them)."""
        action = np.asarray(action, dtype=float)
        if action.shape != (self.dim,):
            what = "one per arm joint" + (" and the hand's opening" if self.gripper > 0 else "")
            raise ValueError(f"an action is {self.dim} numbers in [-1, 1] ({what}), got shape {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"an action must be finite, got {action.tolist()}: nothing was sent to the simulator")
        action = np.clip(action, -1.0, 1.0)
        arm = action[: len(self.lower)]
        if self.mode == ActionMode.delta:
            targets = joints + arm * self.max_delta
        else:
            targets = self.lower + (arm + 1.0) / 2.0 * (self.upper - self.lower)
        targets = np.clip(targets, self.lower, self.upper)
        return targets if self.gripper == 0 else np.append(targets, (action[-1] + 1.0) / 2.0 * self.gripper)

    def actions(self, targets: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """The actions (in [-1, 1]) nearest to reaching ``targets`` from ``joints``: :meth:`targets`'
        inverse where the targets are within reach, clipped where they are not (rows may be batched).
        Targets with the hand's opening after the arm's give actions with it; without one, an
        environment with a gripper gets the hand held closed (-1)."""
        arm = targets[..., : len(self.lower)]
        if self.mode == ActionMode.delta:
            action = (arm - joints) / self.max_delta
        else:
            action = 2.0 * (arm - self.lower) / (self.upper - self.lower) - 1.0
        if self.gripper > 0:
            opening = targets[..., len(self.lower)] if targets.shape[-1] > len(self.lower) else np.zeros(arm.shape[:-1])
            action = np.concatenate([action, (2.0 * opening / self.gripper - 1.0)[..., None]], axis=-1)
        return np.clip(action, -1.0, 1.0)


def joint_actions(cfg: DictConfig) -> JointActions:
    """The configured action mapping (``gym``): the robot's joint limits from ``gym.robot``."""
    robot = instantiate(cfg.gym.robot)
    lower, upper = np.asarray(robot.lower, dtype=float), np.asarray(robot.upper, dtype=float)
    return JointActions(ActionMode(cfg.gym.action), lower, upper, number("gym.max_delta", cfg.gym.max_delta, 0, ends="(]"),
                        number("gym.gripper", cfg.gym.gripper, 0))


class MplEnv(gym.Env):
    """The configured task and simulator of ``cfg`` as a Gymnasium environment (see the module docstring)."""

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, cfg: DictConfig) -> None:
        build(cfg)  # the schema's ranges, as run.py checks them
        self.task = build_task(cfg)
        self.simulator = build_simulator(cfg, self.task)
        self.actions = joint_actions(cfg)
        self.roots = {split: split_root(cfg, split) for split in SPLITS}
        self.split = Split(cfg.eval.split)
        self.n_envs = int(cfg.eval.n_envs)
        self.max_steps = int(cfg.eval.max_steps)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.actions.dim,), np.float32)
        hand = 0 if self.actions.gripper == 0 else 3  # two fingers and the grasp
        state = gym.spaces.Box(-np.inf, np.inf, (self.task.observation_layout.dim + hand,), np.float32)
        camera = self.simulator.camera
        self.observation_space = state if camera is None else gym.spaces.Dict(
            {"state": state, "depth": gym.spaces.Box(camera.near, camera.far, (camera.height, camera.width), np.float32)})
        self._last: Observation | None = None
        self._distance = 0.0
        self._steps = 0
        self._over = True

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        split, index = self._environment(options or {})
        env_seed = environment_seed(self.roots[split], index)
        self.simulator.reset(env_seed)
        obs = self._observe()
        self._distance, self._steps, self._over = self.task.goal.distance(obs), 0, False
        return self._observation(obs), {**self._info(obs), "split": split.value, "index": index, "env_seed": env_seed}

    def _environment(self, options: dict[str, Any]) -> tuple[Split, int]:
        """The split and index ``reset``'s options choose (see the module docstring)."""
        unknown = sorted(set(options) - set(RESET_OPTIONS))
        if unknown:
            raise ValueError(f"reset options {unknown} unknown; expected some of {list(RESET_OPTIONS)}")
        split = options.get("split", self.split)
        if split not in SPLITS:
            raise ValueError(f"reset option split must be one of {[s.value for s in SPLITS]}, got {split!r}")
        if "index" not in options:
            return Split(split), int(self.np_random.integers(self.n_envs))
        index = options["index"]
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or index < 0:
            raise ValueError(f"reset option index must be an integer >= 0, got {index!r}")
        return Split(split), int(index)

    def step(self, action: Any):
        if self._over:
            raise RuntimeError("the episode is over (or never began): call reset() before step()")
        assert self._last is not None, "an episode that began has observed"
        targets = self.actions.targets(action, self._last.joints)
        self.simulator.execute(targets)
        obs = self._observe()
        distance = self.task.goal.distance(obs)
        reward, self._distance = self._distance - distance, distance
        self._steps += 1
        terminated = self.task.goal.reached(obs)
        truncated = not terminated and self._steps >= self.max_steps
        self._over = terminated or truncated
        return self._observation(obs), float(reward), terminated, truncated, self._info(obs)

    def _observe(self) -> Observation:
        obs = self.simulator.observe()
        if not np.all(np.isfinite(obs.vector())):
            self._over = True
            raise SimulationError(f"the simulator returned a non-finite observation {obs.vector().tolist()}: call reset()")
        self._last = obs
        return obs

    def _observation(self, obs: Observation) -> np.ndarray | dict[str, np.ndarray]:
        state = obs.vector().astype(np.float32)
        if self.actions.gripper > 0:
            state = np.concatenate([state, obs.fingers, [float(obs.grasp)]]).astype(np.float32)
        if self.simulator.camera is None:
            return state
        assert obs.depth is not None, "a simulator with a camera observes its depth image"
        return {"state": state, "depth": obs.depth.astype(np.float32)}

    def _info(self, obs: Observation) -> dict[str, Any]:
        return {"distance_to_goal": self.task.goal.distance(obs), "is_success": self.task.goal.reached(obs), "steps": self._steps}

    def close(self) -> None:
        self.simulator.close()
        super().close()


def compose_config(overrides: Sequence[str] = ()) -> DictConfig:
    """The project's config (``conf/config.yaml``) with Hydra ``overrides``; inside a running Hydra
    app, composed with its search path."""
    if GlobalHydra.instance().is_initialized():
        return compose("config", overrides=list(overrides))
    with initialize_config_dir(str(PROJECT_ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def skills() -> list[str]:
    """The skills (the ``skill`` group's options: ``conf/skill/`` and installed packages'), by option name."""
    return group_options("skill")


def env_id(skill: str) -> str:
    """``door_close`` -> ``mpl/DoorClose-v0``."""
    return f"mpl/{''.join(part.capitalize() for part in skill.split('_'))}-v0"


def make_env(skill: str, overrides: Sequence[str] = ()) -> MplEnv:
    """The environment of ``skill`` (``conf/skill/``) with Hydra ``overrides`` (e.g. ``["simulator=mujoco"]``)."""
    choice("skill", skill, skills())
    if isinstance(overrides, str):
        raise ValueError(f"overrides is a list of Hydra overrides, e.g. [{overrides!r}], not a string")
    return MplEnv(compose_config([f"skill={skill}", *overrides]))


def register_skills() -> None:
    """Register ``mpl/<Skill>-v0`` for every skill (``gymnasium.make(id, overrides=[...])``)."""
    for skill in skills():
        if env_id(skill) not in gym.registry:
            gym.register(id=env_id(skill), entry_point="mpl.gym.env:make_env", kwargs={"skill": skill})
