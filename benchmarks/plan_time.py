"""Benchmark: time of one ``plan()`` plus ``make_policy()`` (median over many hypotheses).

``make_policy()`` is timed with the plan's first ``enter()``, where the door-push policy
time-parameterises its path (it waits until then: most of an ensemble's plans never run).

    .venv/bin/python benchmarks/plan_time.py [N] [key=value overrides...]

Prints the median, 90th percentile and the share of hypotheses that needed more than one
contact sample. Not a test: numbers depend on the machine.
"""

from __future__ import annotations

import statistics
import sys
import time

from common import config

from mpl.core.rng import environment_seed, stream
from mpl.jobs.components import build_components
from mpl.method.interfaces import PlanningError


def main(n: int, overrides: list[str]) -> None:
    cfg = config(*overrides)
    c = build_components(cfg)
    plan_times, policy_times, failures = [], [], 0
    for i in range(n):
        c.simulator.reset(environment_seed(cfg.seeds.val, i))
        rng = stream(cfg.seed, "benchmark", i)
        hypothesis = c.planner.sample_world(c.simulator.estimate(), rng)
        t0 = time.perf_counter()
        try:
            path = c.planner.plan(hypothesis, c.task.goal, rng)
        except PlanningError:
            failures += 1
            continue
        t1 = time.perf_counter()
        c.planner.make_policy(path).enter(c.simulator.observe())
        t2 = time.perf_counter()
        plan_times.append(t1 - t0)
        policy_times.append(t2 - t1)
    total = [a + b for a, b in zip(plan_times, policy_times)]
    q = statistics.quantiles(total, n=10)
    print(f"hypotheses: {n} (uncertainty {cfg.task.uncertainty} m), infeasible: {failures}")
    print(f"plan():                 median {1e3 * statistics.median(plan_times):6.1f} ms")
    print(f"make_policy(), enter(): median {1e3 * statistics.median(policy_times):6.1f} ms")
    print(f"plan() + make_policy():  median {1e3 * statistics.median(total):6.1f} ms, p90 {1e3 * q[-1]:6.1f} ms")


if __name__ == "__main__":
    args = sys.argv[1:]
    count = int(args.pop(0)) if args and args[0].isdigit() else 200
    main(count, args)
