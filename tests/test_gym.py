"""The Gymnasium environments (mpl.gym): every skill in every simulator passes Gymnasium's checker;
actions out of range are clipped, non-finite ones refused before the simulator sees them; the
same seed gives the same episode; episodes end at success and at eval.max_steps."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from omegaconf import OmegaConf

import mpl.gym
from mpl.core.checks import ConfigError
from mpl.core.rng import environment_seed
from mpl.gym.env import JointActions
from mpl.jobs.schema import ActionMode
from plugins.panda import PandaModel
from tests.conftest import SIMULATORS, compose_config
from tests.test_sensors import EGL_ERROR

SKILLS = mpl.gym.skills()


def _distinct_environments(skills: list[str]) -> list[str]:
    """The first of the skills whose environments are the same (the same task and gym settings:
    a preset that differs only in its planner, as the contact-modes skills do)."""
    seen: dict[str, str] = {}
    for skill in skills:
        cfg = compose_config(f"skill={skill}")
        seen.setdefault(OmegaConf.to_yaml(cfg.task) + OmegaConf.to_yaml(cfg.gym), skill)
    return list(seen.values())


#: Each environment once: the env checker's runs are the suite's dearest.
CHECKED = _distinct_environments(SKILLS)
#: Gymnasium's checker warns about unbounded Box observations: the state's parts have no bounds every task shares.
UNBOUNDED = ("minimum value is -infinity", "maximum value is infinity")
SMALL_CAMERA = ["sensors=depth", "sensors.width=32", "sensors.height=24"]


def checked(env: gym.Env) -> list[str]:
    """Run Gymnasium's checker on ``env``; the warnings it gave, other than for unbounded observations."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
    return [str(w.message) for w in caught if not any(u in str(w.message) for u in UNBOUNDED)]


@pytest.fixture(scope="module")
def env():
    env = gym.make("mpl/DoorClose-v0", overrides=["simulator=mujoco"])
    yield env
    env.close()


def test_every_skill_is_registered():
    assert SKILLS == ["door_close", "door_open", "door_open_grasp", "door_open_modes", "drawer_close", "drawer_close_modes",
                      "drawer_open", "slide_close"]
    assert set(SKILLS) - set(CHECKED) == {"door_open_modes"}  # door_open_grasp's environment
    assert {mpl.gym.env_id(s) for s in SKILLS} <= set(gym.registry)
    assert mpl.gym.env_id("drawer_close") == "mpl/DrawerClose-v0"


@pytest.mark.parametrize("simulator", SIMULATORS)
@pytest.mark.parametrize("skill", CHECKED)
def test_check_env(skill, simulator):
    env = gym.make(mpl.gym.env_id(skill), overrides=[f"simulator={simulator}"])
    try:
        assert checked(env) == []
        obs, info = env.reset(seed=1)
        hand = 3 if env.unwrapped.actions.gripper else 0  # the grasping skills': fingers and grasp after the state
        assert env.observation_space.contains(obs) and obs.shape == (env.unwrapped.task.observation_layout.dim + hand,)
        assert info["distance_to_goal"] == pytest.approx(env.unwrapped.task.initial_distance, abs=1e-3)
    finally:
        env.close()


@pytest.mark.parametrize("simulator", ["mujoco", "pybullet"])
def test_check_env_with_depth(simulator):
    if simulator == "mujoco" and EGL_ERROR:
        pytest.skip(f"MuJoCo cannot render here: {EGL_ERROR}")
    env = gym.make("mpl/DoorClose-v0", overrides=[f"simulator={simulator}", *SMALL_CAMERA])
    try:
        assert checked(env) == []
        obs, _ = env.reset(seed=0)
        assert set(obs) == {"state", "depth"} and obs["depth"].shape == (24, 32)
        assert 0.05 <= obs["depth"].min() < obs["depth"].max() <= 3.0  # it sees something nearer than far
        obs, *_ = env.step(np.zeros(7))
        assert env.observation_space.contains(obs)
    finally:
        env.close()


def test_limits_are_the_pandas():
    actions = mpl.gym.make_env("door_close").actions
    panda = PandaModel(collision=False)
    assert np.array_equal(actions.lower, panda.lower) and np.array_equal(actions.upper, panda.upper)


def test_actions_map_to_bounded_targets():
    lower, upper = -np.ones(7), 2 * np.ones(7)
    delta = JointActions(ActionMode.delta, lower, upper, 0.1)
    joints = np.full(7, 1.95)
    assert np.allclose(delta.targets(np.full(7, -0.5), joints), 1.90)
    assert np.allclose(delta.targets(np.full(7, 1.0), joints), 2.0)  # the joint limit, not 2.05
    assert np.allclose(delta.targets(np.full(7, 50.0), np.zeros(7)), 0.1)  # clipped to [-1, 1]: at most max_delta
    absolute = JointActions(ActionMode.absolute, lower, upper, 0.1)
    assert np.allclose(absolute.targets(np.zeros(7), joints), 0.5)
    assert np.allclose(absolute.targets(np.full(7, -3.0), joints), lower)


@pytest.mark.parametrize("bad", [np.full(7, np.nan), np.array([0, 0, np.inf, 0, 0, 0, 0]), np.zeros(6), np.zeros((1, 7))])
def test_bad_actions_never_reach_the_simulator(env, bad):
    env.reset(seed=0)
    before = env.unwrapped.simulator.observe().vector()
    with pytest.raises(ValueError, match="an action (must be finite|is 7 numbers)"):
        env.step(bad)
    assert np.array_equal(env.unwrapped.simulator.observe().vector(), before)
    obs, *_ = env.step(np.zeros(7))  # the episode goes on
    assert np.all(np.isfinite(obs))


def test_huge_actions_are_clipped_within_the_limits(env):
    env.reset(seed=0)
    unwrapped = env.unwrapped
    for _ in range(20):
        obs, *_ = env.step(np.full(7, 1e6))
    joints = obs[unwrapped.task.observation_layout.slices["joints"]]
    assert np.all(joints <= unwrapped.actions.upper + 0.05) and np.all(np.isfinite(obs))


def rollout(env: gym.Env, seed: int, steps: int = 30) -> tuple[dict, np.ndarray]:
    _, info = env.reset(seed=seed)
    env.action_space.seed(seed)
    return info, np.array([env.step(env.action_space.sample())[0] for _ in range(steps)])


def test_same_seed_same_episode(env):
    info, trajectory = rollout(env, 7)
    again_info, again = rollout(env, 7)
    assert info == again_info and np.array_equal(trajectory, again)
    other_info, other = rollout(env, 8)
    assert other_info["index"] != info["index"] and not np.array_equal(other, trajectory)


def test_environments_are_the_splits(env):
    cfg_seeds = {"train": 1000, "val": 2000, "test": 3000}
    for split, root in cfg_seeds.items():
        _, info = env.reset(options={"split": split, "index": 5})
        assert (info["split"], info["index"], info["env_seed"]) == (split, 5, environment_seed(root, 5))
    _, info = env.reset(seed=3)
    assert info["split"] == "test" and 0 <= info["index"] < 4  # eval.split and eval.n_envs
    with pytest.raises(ValueError, match="split must be one of"):
        env.reset(options={"split": "holdout"})
    with pytest.raises(ValueError, match="unknown"):
        env.reset(options={"env": 3})
    with pytest.raises(ValueError, match="index must be an integer"):
        env.reset(options={"index": -1})


def test_truncated_at_max_steps():
    env = mpl.gym.make_env("door_close", ["simulator=mujoco", "eval.max_steps=3"])
    env.reset(seed=0)
    ends = [env.step(np.zeros(7))[2:4] for _ in range(3)]
    assert ends == [(False, False), (False, False), (False, True)]
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.zeros(7))
    env.close()


def test_terminated_at_success_and_rewards_sum_to_progress():
    """A plan for the true pose, followed through the environment, closes the door: the episode
    terminates there, and its rewards add up to the distance it covered."""
    from hydra.utils import instantiate

    env = mpl.gym.make_env("door_close", ["simulator=mujoco", "task.uncertainty=0", "gym.action=absolute"])
    _, info = env.reset(options={"index": 0})
    start = info["distance_to_goal"]
    unwrapped = env.unwrapped
    planner = instantiate(mpl.gym.env.compose_config(["task.uncertainty=0"]).planner, task=unwrapped.task,
                          control_dt=unwrapped.simulator.control_dt)
    policy = planner.make_policy(planner.plan(unwrapped.simulator.estimate(), unwrapped.task.goal, np.random.default_rng(0)))
    policy.enter(unwrapped.simulator.observe())
    lower, upper = unwrapped.actions.lower, unwrapped.actions.upper
    rewards, terminated, truncated = [], False, False
    while not (terminated or truncated):
        targets = policy.act(unwrapped.simulator.observe())
        _, reward, terminated, truncated, info = env.step(2 * (targets - lower) / (upper - lower) - 1)
        rewards.append(reward)
    assert terminated and not truncated and info["is_success"] and len(rewards) < 200
    assert sum(rewards) == pytest.approx(start - info["distance_to_goal"])
    env.close()


@pytest.mark.parametrize("skill", ["drawer_open", "door_open_grasp"])
def test_a_grasping_skills_actions_open_and_close_the_hand_and_a_true_pose_plan_succeeds(skill):
    """Its eighth action number is the hand's opening, its observations end with the fingers and
    the grasp; a grasp plan for the true pose, sent as actions (absolute), opens the object."""
    from hydra.utils import instantiate

    env = mpl.gym.make_env(skill, ["task.uncertainty=0", "gym.action=absolute"])
    unwrapped = env.unwrapped
    assert env.action_space.shape == (8,) and env.observation_space.shape == (18,)
    obs, _ = env.reset(options={"index": 0})
    assert np.allclose(obs[15:17], 0.0, atol=1e-4) and obs[17] == 0.0  # closed, holding nothing
    planner = instantiate(mpl.gym.env.compose_config([f"skill={skill}", "task.uncertainty=0"]).planner, task=unwrapped.task,
                          control_dt=unwrapped.simulator.control_dt)
    policy = planner.make_policy(planner.plan(unwrapped.simulator.estimate(), unwrapped.task.goal, np.random.default_rng(0)))
    policy.enter(unwrapped.simulator.observe())
    held, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        targets = policy.act(unwrapped.simulator.observe())
        obs, _, terminated, truncated, info = env.step(unwrapped.actions.actions(targets, targets[:7]))
        held += obs[17] == 1.0
    assert terminated and info["is_success"] and held >= 5
    env.close()


def test_bad_skill_and_overrides():
    with pytest.raises(ConfigError, match="skill must be one of"):
        mpl.gym.make_env("door_slam")
    with pytest.raises(ValueError, match="list of Hydra overrides"):
        mpl.gym.make_env("door_close", "simulator=mujoco")
    with pytest.raises(ConfigError, match="gym.max_delta"):
        mpl.gym.make_env("door_close", ["gym.max_delta=0"])
