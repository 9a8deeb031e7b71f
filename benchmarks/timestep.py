"""Benchmark: where one timestep of an episode goes, call by call.

    .venv/bin/python benchmarks/timestep.py [--episodes N] [KEY=VALUE ...]

The trailing Hydra overrides apply as in ``throughput.py`` (none: the door in SAPIEN; e.g.
``simulator=mujoco``, ``skill=drawer_close``). LearnedF2 episodes with 10 plans (an untrained
model of the trained one's architecture, which costs the same), on validation environments, their
plans from the plan cache, which an untimed first pass fills. Each of Algorithm 1's calls is
timed where the episode makes it, and printed in microseconds per timestep:

- the physics: the engine's own steps, as ``throughput.py`` times them;
- ``execute`` beside its physics (the drive targets of every physics step), ``observe``, the plan
  policy's ``act``, ``best`` (with the plans it scores, loaded from the cache when first scored),
  the switching rule's ``progress``, the goal check and the world's ``reset``;
- the rest: the episode loop itself and the job's bookkeeping.

Last, what physics at 85% of the time that is not planning (the target in docs/benchmarks.md) leaves per
timestep for everything else. Not a test: the numbers depend on the machine and what else runs on it.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import torch
from common import config, untrained_f2
from throughput import Clock, clocks

from mpl.core.rng import environment_seed
from mpl.jobs.components import build_components
from mpl.jobs.evaluation import run_one
from mpl.method.ensemble import create_ensemble


def call_clocks(cfg, components) -> dict[str, Clock]:
    """A clock on each of Algorithm 1's calls, patched on the classes of ``components`` (the plan
    policy's class is that of a plan made for the first validation environment)."""
    sim, goal = components.simulator, components.task.goal
    sim.reset(environment_seed(cfg.seeds.val, 0))
    policy = next(iter(create_ensemble(components.planner, sim.estimate(), goal, 1, (0, "timestep", 0))))
    world = type(sim)
    return {"execute": Clock((world, "execute")), "observe": Clock((world, "observe")),
            "act": Clock((type(policy), "act")), "best": Clock((type(components.selector), "best")),
            "progress": Clock((type(components.switching), "progress")), "goal check": Clock((type(goal), "reached")),
            "reset": Clock((world, "reset"))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. simulator=mujoco")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        torch.manual_seed(0)  # the same untrained model, so the same episodes, in every run
        model = untrained_f2(tmp)
        cfg = config("method=learned_f2", f"models.f2={model}", "cache.plans=true", f"cache.dir={tmp}/cache",
                     *args.overrides)
        components = build_components(cfg)
        for i in range(args.episodes):  # fills the plan cache; imports and first scenes
            run_one(components, cfg, i)
        physics, planning = clocks(cfg)
        calls = call_clocks(cfg, components)
        for clock in (physics, planning, *calls.values()):
            clock.reset()
        start = time.perf_counter()
        steps = sum(run_one(components, cfg, i)[0].steps for i in range(args.episodes))
        wall = time.perf_counter() - start

    def us(seconds: float) -> float:
        """Microseconds per timestep."""
        return 1e6 * seconds / steps

    rows = {"physics (the engine's steps)": us(physics.seconds),
            "execute, beside its physics": us(calls.pop("execute").seconds - physics.seconds),
            **{name: us(clock.seconds) for name, clock in calls.items()}}
    rows["the rest (the episode loop, the job's bookkeeping)"] = us(wall) - sum(rows.values())
    print(f"{args.episodes} episodes, {steps} timesteps, {us(wall):.0f} us each "
          f"(planning inside them: {us(planning.seconds):.0f} us, in best and the policies' first act):")
    for name, value in rows.items():
        print(f"  {name:52s} {value:7.1f} us")
    physics_us = rows["physics (the engine's steps)"]
    print(f"physics at 85% of what is not planning leaves {physics_us * 15 / 85:.0f} us a timestep for all but the "
          f"physics; here they take {us(wall - planning.seconds) - physics_us:.0f} us")


if __name__ == "__main__":
    main()
