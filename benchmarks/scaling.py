"""Benchmark: how the framework's time grows with the ensemble, the episodes and the workers.

    .venv/bin/python benchmarks/scaling.py [--sizes 1,10,30,100] [--envs N] [--worker-envs N]
                                           [--episodes-scaling] [KEY=VALUE ...]

Prints one Markdown table, each row measured on this machine (trailing Hydra overrides apply to
every measurement, e.g. ``skill=drawer_close`` or ``simulator=mujoco``; none: the door in SAPIEN):

1. per ensemble size (``--sizes``): the median time to build an ensemble (no plan cache) over
   ``--envs`` validation environments, and the median time of one LearnedF2 selection over it
   (the features of every plan and the network's scores for all of them; an untrained model of
   the trained one's architecture, which costs the same);
2. the ablation sweep (4 points of ``--worker-envs`` environments each, caches off) with 1 and
   with 2 local workers, and with ``--ray`` also with 2 Ray actors (``executor=ray``; start it
   where Ray may run, e.g. in a network namespace with only loopback, as docs/scaling.md says);
3. with ``--episodes-scaling``: the wall time of one evaluation (multi/progress/random at the
   ablation's +-10 cm, 2 workers, caches off) of 100 and of 1000 episodes; minutes of work, for an
   otherwise idle machine.

Not a test: the numbers depend on the machine and what else runs on it.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import ROOT, config, untrained_f2
from throughput import sweep_time

from mpl.core.rng import environment_seed
from mpl.jobs.components import build_components
from mpl.method.ensemble import create_ensemble


def ensemble_row(cfg, size: int, envs: int) -> tuple[float, float]:
    """Median seconds to build an ensemble of ``size`` plans and to select among it once."""
    components = build_components(cfg)
    sim, selector = components.simulator, components.selector
    builds, selections = [], []
    for i in range(envs + 1):  # environment 0 warms up (imports, first scene)
        sim.reset(environment_seed(cfg.seeds.val, i))
        start = time.perf_counter()
        ensemble = list(create_ensemble(components.planner, sim.estimate(), components.task.goal, size, (0, "scaling", i)))
        built = time.perf_counter()
        selector.best([sim.observe()] * selector.history, ensemble, None)
        if i:
            builds.append(built - start)
            selections.append(time.perf_counter() - built)
    return statistics.median(builds), statistics.median(selections)


def evaluation_time(n_envs: int, tmp: Path, overrides: list[str]) -> float:
    """Wall seconds of one ablation-like evaluation (multi/progress/random, +-10 cm) of ``n_envs`` episodes."""
    cmd = [sys.executable, str(ROOT / "run.py"), "task.uncertainty=0.10", f"eval.n_envs={n_envs}", "eval.workers=2",
           "cache.episodes=false", "cache.plans=false", "record.episodes=[]", f"tracking.uri=sqlite:///{tmp}/e.db",
           f"hydra.run.dir={tmp}/eval{n_envs}", *overrides]
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="1,10,30,100", help="ensemble sizes, comma-separated")
    parser.add_argument("--envs", type=int, default=10, help="environments per ensemble size")
    parser.add_argument("--worker-envs", type=int, default=20, help="environments per ablation point (0: skip)")
    parser.add_argument("--ray", action="store_true", help="also the ablation sweep on 2 Ray actors")
    parser.add_argument("--episodes-scaling", action="store_true", help="also evaluate 100 and 1000 episodes")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides for every measurement")
    args = parser.parse_args()
    rows = ["| measurement | time |", "| --- | --- |"]
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        model = untrained_f2(tmp)
        cfg = config("method=learned_f2", f"models.f2={model}", "tracking.enabled=false", *args.overrides)
        for size in (int(s) for s in args.sizes.split(",")):
            build, select = ensemble_row(cfg, size, args.envs)
            rows += [f"| ensemble of {size}: build (median of {args.envs}) | {1e3 * build:.1f} ms |",
                     f"| ensemble of {size}: one LearnedF2 selection | {1e3 * select:.2f} ms |"]
            print(rows[-2], rows[-1], sep="\n", flush=True)
        if args.worker_envs:
            runs = [(1, "local", []), (2, "local", [])] + ([(2, "Ray", ["executor=ray"])] if args.ray else [])
            for workers, where, extra in runs:
                seconds = sweep_time(workers, args.worker_envs, tmp, [*args.overrides, *extra], where)
                rows.append(f"| ablation sweep, 4 x {args.worker_envs} episodes, {workers} {where} worker(s) | {seconds:.1f} s |")
                print(rows[-1], flush=True)
        if args.episodes_scaling:
            for n in (100, 1000):
                rows.append(f"| evaluation of {n} episodes, 2 workers | {evaluation_time(n, tmp, args.overrides):.1f} s |")
                print(rows[-1], flush=True)
    print("\n" + "\n".join(rows))


if __name__ == "__main__":
    main()
