"""What computing cache keys and writing entries once costs: milliseconds per episode, plan and job
key (the first in a process, which hashes the files and packages, and the later ones, which find
them by their ``stat``), per entry write, and per check of an existing entry.

    .venv/bin/python benchmarks/keys.py [--urdf tests/fixtures/cabinet.urdf] [--repeat 200]
"""

from __future__ import annotations

import argparse
import functools
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from benchmarks.common import ROOT, config
from mpl.jobs.components import build_components
from mpl.jobs.evaluation import episode_identity, run_one
from mpl.jobs.keys import provenance
from mpl.jobs.store import EpisodeStore, PlanCache, episode_key, job_key, plan_key_base
from mpl.method.ensemble import create_ensemble


def ms(call: Callable[[], object], repeat: int) -> tuple[float, float]:
    """The first call's CPU time and the mean of ``repeat`` more, in milliseconds (CPU time: shared cores do not inflate it)."""
    start = time.process_time()
    call()
    first = time.process_time() - start
    start = time.process_time()
    for _ in range(repeat):
        call()
    return 1e3 * first, 1e3 * (time.process_time() - start) / repeat


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--urdf", default=str(ROOT / "tests" / "fixtures" / "cabinet.urdf"))
    parser.add_argument("--repeat", type=int, default=200)
    args = parser.parse_args()
    cfg = config(f"task.object.urdf={args.urdf}", "task.object.joint=hinge", "cache.plans=true", "ensemble.size=1",
                 "eval.max_steps=100")
    with tempfile.TemporaryDirectory() as tmp:
        cfg.cache.dir = tmp
        components = build_components(cfg)
        task, fingerprint = components.task, components.selector.fingerprint
        rows = {
            "episode_key": ms(lambda: episode_key(cfg, fingerprint, task.assets), args.repeat),
            "plan_key_base": ms(lambda: plan_key_base(cfg, task.assets), args.repeat),
            "job_key": ms(lambda: job_key(cfg, fingerprint, task.assets), args.repeat),
            "provenance": ms(lambda: provenance(cfg), args.repeat),
        }
        sim = components.simulator
        sim.reset(3000)
        plan = list(create_ensemble(components.planner, sim.estimate(), task.goal, 1, (0, 3000, "ensemble")))[0]
        plans = PlanCache(Path(tmp), "base", provenance=functools.partial(provenance, cfg))
        counter = iter(range(10**9))
        rows["plan entry, new"] = ms(lambda: plans.put(f"{next(counter):020d}", plan), args.repeat)
        rows["plan entry, saved again"] = ms(lambda: plans.put("0" * 20, plan), args.repeat)
        store = EpisodeStore(Path(tmp), "e" * 20, lambda i, v: True, episode_identity, functools.partial(provenance, cfg))
        value = run_one(components, cfg, 0)  # a real episode: its observations and actions are hashed
        rows["episode entry, new"] = ms(lambda: store.put_episode(next(counter), value), args.repeat)
        rows["episode entry, verified"] = ms(lambda: store.put_episode(0, value), args.repeat)
    print(f"{'':28} {'first (CPU ms)':>15} {'then (CPU ms)':>14}")
    for name, (first, then) in rows.items():
        print(f"{name:28} {first:15.3f} {then:14.3f}")


if __name__ == "__main__":
    main()
