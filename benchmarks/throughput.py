"""Benchmark: where the time goes, against the targets of docs/benchmarks.md.

    .venv/bin/python benchmarks/throughput.py [--episodes N] [--sweep-envs N] [--no-sweep] [KEY=VALUE ...]
    .venv/bin/python benchmarks/throughput.py --images SIMULATOR [--episodes N] [KEY=VALUE ...]

The trailing Hydra overrides apply to every measurement, e.g. ``skill=drawer_close`` or
``simulator=mujoco``; none: the door in SAPIEN. The physics is timed on the configured engine's
own steps (SAPIEN's PhysX system, MuJoCo's ``mj_step``, PyBullet's ``stepSimulation``). Prints, on this machine:
1. raw physics steps per second: the same scene stepped with no controller at all;
2. full episode timesteps per second, planning, control, features (the learned F2 selector)
   and MLflow logging included, and the share of that time the physics itself takes (timed
   inside the episodes), with plans made fresh and with plans from the plan cache;
3. the median time to build a 10-plan ensemble (no plan cache);
4. the ablation sweep's wall time with 1 and with 2 workers (caches off).
With ``--images SIMULATOR`` (one that renders), instead: the wall time of LearnedF3 episodes
(``sensors=depth``, the depth image encoded at each selection) against LearnedF2 episodes (no
camera) in that simulator, plans from the plan cache, models untrained (the same architecture as
trained ones; their choices, and so episode lengths, differ, so time per timestep is printed too).
Not a test: the numbers depend on the machine and what else runs on it.
"""

from __future__ import annotations

import argparse
import functools
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from common import ROOT, config, untrained_f2

from mpl.core.rng import environment_seed
from mpl.jobs.components import build_components
from mpl.jobs.evaluation import run_one
from mpl.method.ensemble import create_ensemble
from mpl.method.learning import ProgressRegressor
from plugins.features import F3


def bare_step(sim) -> Callable[[], None]:
    """One physics step of ``sim``'s engine, nothing else (the engines the project has)."""
    if hasattr(sim, "scene"):  # SAPIEN
        return sim.scene.physx_system.step
    if hasattr(sim, "data"):  # MuJoCo
        import mujoco

        return functools.partial(mujoco.mj_step, sim.model, sim.data)
    import pybullet

    return functools.partial(pybullet.stepSimulation, physicsClientId=sim._client)


def raw_physics(cfg, seconds: float = 3.0) -> float:
    """Steps per second of the scene stepped bare: no controller, nothing moving."""
    sim = build_components(cfg).simulator
    sim.reset(environment_seed(cfg.seeds.val, 0))
    step, steps, start = bare_step(sim), 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(240):
            step()
        steps += 240
    return steps / (time.perf_counter() - start)


class Clock:
    """Adds up the time spent in the given methods, patched in place (a call inside another counts
    once), and their calls: ``count(kwargs)`` each (1 by default; MuJoCo's ``mj_step`` steps
    ``nstep`` physics steps in one call)."""

    def __init__(self, *methods: tuple[type, str], count: Callable[[dict], int] = lambda kwargs: 1) -> None:
        self.seconds, self.calls, self._depth = 0.0, 0, 0
        self._count = count
        for owner, name in methods:
            setattr(owner, name, self._timed(getattr(owner, name)))

    def _timed(self, original):
        def timed(*args, **kwargs):
            self._depth += 1
            start = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                self._depth -= 1
                if not self._depth:
                    self.seconds += time.perf_counter() - start
                    self.calls += self._count(kwargs)

        return timed

    def reset(self) -> None:
        self.seconds, self.calls = 0.0, 0


def physics_step(cfg) -> tuple[object, str]:
    """Where the configured simulator's engine steps its physics (patched by the clock)."""
    target = cfg.simulator._target_
    if "sapien" in target:
        import sapien

        return sapien.physx.PhysxCpuSystem, "step"
    if "mujoco" in target:
        import mujoco

        return mujoco, "mj_step"
    import pybullet

    return pybullet, "stepSimulation"


def clocks(cfg) -> tuple[Clock, Clock]:
    """The physics (every step of the configured engine: SAPIEN's PhysX system, MuJoCo's
    ``mj_step``, PyBullet's ``stepSimulation``) and the planning: ``plan``, ``make_policy``, the
    time-parameterisation (done when a plan is first entered) and loading plans from the cache."""
    from mpl.jobs.store import PlanCache
    from plugins.push.planner import PushPlanner
    from plugins.push.policy import TimeParameterisation

    planning = Clock((PushPlanner, "plan"), (PushPlanner, "make_policy"),
                     (TimeParameterisation, "__call__"), (PlanCache, "get"))
    return Clock(physics_step(cfg), count=lambda kwargs: kwargs.get("nstep", 1)), planning


def full_episodes(cfg, n: int, physics: Clock, planning: Clock, tmp: Path, label: str) -> None:
    from mpl.records.tracking import JobRun, client_for, experiment_id

    components = build_components(cfg)
    run_one(components, cfg, n)  # warm-up: first scene build, imports
    client = client_for(f"sqlite:///{tmp / 'bench.db'}")
    run = JobRun(client, client.create_run(experiment_id(client, "bench")).info.run_id)
    physics.reset()
    planning.reset()
    start = time.perf_counter()
    records = [run_one(components, cfg, i)[0] for i in range(n)]
    steps = sum(r.steps for r in records)
    run.log_metrics({"success_rate": sum(r.success for r in records) / n, "mean_steps": steps / n})
    client.set_terminated(run.run_id, "FINISHED")
    wall = time.perf_counter() - start
    rest = wall - physics.seconds - planning.seconds
    print(f"2. full episodes, {label}: {1e3 * wall / n:6.1f} ms an episode ({steps / n:.0f} timesteps), "
          f"{steps / wall:5.0f} timesteps/s = {physics.calls / wall:5.0f} physics steps/s; "
          f"inside them the physics alone runs at {physics.calls / physics.seconds:5.0f} steps/s. Time: physics "
          f"{100 * physics.seconds / wall:3.0f}%, planning {100 * planning.seconds / wall:3.0f}%, the rest (control, "
          f"features, selection, logging) {100 * rest / wall:3.0f}%; physics share of what is not planning "
          f"{100 * physics.seconds / (wall - planning.seconds):3.0f}%   [target: physics >= 85%]")


def ensemble_time(cfg, n: int) -> None:
    components = build_components(cfg)
    sim, times = components.simulator, []
    for i in range(n + 1):
        sim.reset(environment_seed(cfg.seeds.val, i))
        start = time.perf_counter()
        list(create_ensemble(components.planner, sim.estimate(), components.task.goal, 10, (0, "bench", i)))  # every plan made
        times.append(time.perf_counter() - start)
    times = times[1:]
    print(f"3. 10-plan ensemble: median {1e3 * statistics.median(times):.0f} ms, "
          f"p90 {1e3 * statistics.quantiles(times, n=10)[-1]:.0f} ms over {n} environments   [target: median <= 35 ms, p90 <= 60 ms]")


def sweep_time(workers: int, n_envs: int, tmp: Path, overrides: list[str], label: str = "") -> float:
    """Wall seconds of the ablation sweep (``n_envs`` per point, caches off) into ``tmp/sweep<workers><label>``
    (its MLflow store ``tmp/s<label>.db``: a run of the same points on another executor is another run)."""
    cmd = [sys.executable, str(ROOT / "run.py"), "-m", "+experiment=ablation", f"eval.workers={workers}",
           f"eval.n_envs={n_envs}", "cache.episodes=false", "cache.plans=false", f"tracking.uri=sqlite:///{tmp}/s{label}.db",
           f"hydra.sweep.dir={tmp}/sweep{workers}{label}", *overrides]
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stdout[-1500:]}{done.stderr[-1500:]}")
    return time.perf_counter() - start


def timed_episodes(cfg, n: int) -> tuple[float, int]:
    """Wall time and timesteps of episodes 0..n-1, after one untimed pass that fills the plan cache."""
    components = build_components(cfg)
    for i in range(n):
        run_one(components, cfg, i)
    start = time.perf_counter()
    steps = sum(run_one(components, cfg, i)[0].steps for i in range(n))
    return time.perf_counter() - start, steps


def image_episodes(simulator: str, n: int, tmp: Path, overrides: list[str]) -> None:
    """LearnedF3 episodes (with the camera) against LearnedF2 episodes (without), plans cached."""
    common = [f"simulator={simulator}", "cache.plans=true", f"cache.dir={tmp}/cache", "tracking.enabled=false",
              *(o for o in overrides if not o.startswith("models."))]
    camera = config("sensors=depth", *common).sensors
    f3 = F3()
    untrained = {"f2": lambda: untrained_f2(tmp),
                 "f3": lambda: ProgressRegressor(f3.dim, feature_set="F3", history=f3.history,
                                                 image_shape=[camera.height, camera.width]).save(tmp / "f3.pt")}
    given = {o.split("=", 1)[0].removeprefix("models."): o for o in overrides if o.startswith("models.")}
    times = {}
    for name, extra in (("f2", []), ("f3", ["sensors=depth"])):
        model = given.get(name) or f"models.{name}={untrained[name]()}"
        wall, steps = timed_episodes(config(f"method=learned_{name}", *common, model, *extra), n)
        times[name] = wall / n
        print(f"{simulator}, {n} x Learned{name.upper()} with 10 plans: {1e3 * wall / n:6.1f} ms per episode, "
              f"{1e3 * wall / steps:5.2f} ms per timestep ({steps / n:.0f} timesteps per episode)", flush=True)
    print(f"F3 episodes take {times['f3'] / times['f2']:.2f}x the time of F2 episodes   [target: <= 2x]")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--sweep-envs", type=int, default=100)
    parser.add_argument("--no-sweep", action="store_true")
    parser.add_argument("--images", metavar="SIMULATOR", help="F3 against F2 episodes in SIMULATOR (mujoco or pybullet)")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides for every measurement, e.g. skill=drawer_close")
    args = parser.parse_args()
    if args.images:
        with tempfile.TemporaryDirectory() as tmp_name:
            image_episodes(args.images, args.episodes, Path(tmp_name), args.overrides)
        return
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        model = untrained_f2(tmp)
        cfg = config("method=learned_f2", f"models.f2={model}", f"tracking.uri=sqlite:///{tmp}/b.db", *args.overrides)
        rate = raw_physics(cfg)
        print(f"1. raw physics: {rate:7.0f} steps/s (the scene stepped bare: no controller, nothing moving)")
        physics, planning = clocks(cfg)
        label = f"{args.episodes} x LearnedF2 with 10 plans"
        full_episodes(cfg, args.episodes, physics, planning, tmp, f"{label}, plans made fresh")
        cached = ["cache.plans=true", f"cache.dir={tmp}/cache"]
        cached = config("method=learned_f2", f"models.f2={model}", *cached, *args.overrides)
        full_episodes(cached, args.episodes, physics, planning, tmp, f"{label}, no plans cached yet")
        full_episodes(cached, args.episodes, physics, planning, tmp, f"{label}, plans from the cache (as in a sweep's later points)")
        ensemble_time(config(*args.overrides), args.episodes)
        if not args.no_sweep:
            one, two = (sweep_time(w, args.sweep_envs, tmp, args.overrides) for w in (1, 2))
            print(f"4. ablation sweep ({args.sweep_envs} envs per point): 1 worker {one:.0f} s, 2 workers {two:.0f} s, "
                  f"speed-up {one / two:.2f}x   [target: >= 1.85x]")


if __name__ == "__main__":
    main()
