"""Gymnasium environments over any simulator plugin: importing this package registers
``mpl/<Skill>-v0`` for every skill (``conf/skill/``), e.g. ``gymnasium.make("mpl/DoorClose-v0",
overrides=["simulator=mujoco"])`` (see :mod:`mpl.gym.env`). The top layer: it builds on :mod:`mpl.jobs`."""

from mpl.gym.env import MplEnv, env_id, make_env, register_skills, skills

register_skills()

__all__ = ["MplEnv", "env_id", "make_env", "register_skills", "skills"]
