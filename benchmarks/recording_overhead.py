"""Benchmark: how much recording an episode to rerun adds to its wall time.

    .venv/bin/python benchmarks/recording_overhead.py [N] [key=value overrides...]

Runs each of N validation episodes (one process, one worker) without and then with recording and
prints the mean wall time per episode and the overhead. Not a test: numbers depend on the machine.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

from common import config
from omegaconf import OmegaConf

from mpl.jobs.components import build_components
from mpl.jobs.evaluation import run_one


def timed(components, cfg, index: int, record_dir: str | None) -> float:
    OmegaConf.update(cfg, "record.episodes", [index] if record_dir else [])
    OmegaConf.update(cfg, "record.dir", record_dir)
    start = time.perf_counter()
    run_one(components, cfg, index)
    return time.perf_counter() - start


def main(n: int, overrides: list[str]) -> None:
    cfg = config(*overrides)
    components = build_components(cfg)
    with tempfile.TemporaryDirectory() as tmp:
        # Warm-up: the first scene build and rerun's first recording stream in a process
        # (about 0.4 s, paid once per worker) are not per-episode costs.
        first = timed(components, cfg, n, tmp) - timed(components, cfg, n, None)
        plain, recorded = [], []
        for i in range(n):  # interleaved, so drift in machine load hits both alike
            plain.append(timed(components, cfg, i, None))
            recorded.append(timed(components, cfg, i, tmp))
        size = statistics.mean(p.stat().st_size for p in Path(tmp).glob("*.rrd"))
    a, b = statistics.mean(plain), statistics.mean(recorded)
    print(f"episodes: {n} (validation split, {cfg.ensemble.size} plans), each run without and with recording")
    print(f"without recording: {1e3 * a:7.1f} ms per episode (median {1e3 * statistics.median(plain):.1f})")
    print(f"with recording:    {1e3 * b:7.1f} ms per episode (median {1e3 * statistics.median(recorded):.1f}), "
          f"{size / 1e6:.2f} MB per .rrd")
    print(f"overhead:          {100 * (b - a) / a:+6.1f} % (first recording in a process: {1e3 * first:+.0f} ms once)")


if __name__ == "__main__":
    args = sys.argv[1:]
    count = int(args.pop(0)) if args and args[0].isdigit() else 20
    main(count, args)
