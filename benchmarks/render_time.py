"""Benchmark: what the depth camera (``sensors=depth``) costs per frame and per episode.

    .venv/bin/python benchmarks/render_time.py [FRAMES] [key=value overrides...]

By default ``simulator=mujoco sensors=depth`` at the configured resolution (``sensors.width=...``
etc. override it; ``simulator=NAME`` measures another simulator that renders). Over FRAMES
timesteps of an episode's world (the arm moving towards home, one timestep of physics between
frames, not timed) it prints the mean wall time of one depth frame (the engine's render alone) and
of a whole ``observe()`` with and without the camera, and the extra time a ``reset`` (a fresh world
with its renderer) takes. Not a test: numbers depend on the machine.
"""

from __future__ import annotations

import statistics
import sys
import time

from common import config

from mpl.jobs.components import build_components


def per_call(function, frames: int, between) -> float:
    """Mean wall time (s) of ``function()``, with ``between()`` (not timed) before each call,
    after a few untimed calls (the renderer's first frames are slower)."""
    for _ in range(10):
        between()
        function()
    times = []
    for _ in range(frames):
        between()
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.mean(times)


def reset_time(sim, seeds: range) -> float:
    start = time.perf_counter()
    for seed in seeds:
        sim.reset(seed)
    return (time.perf_counter() - start) / len(seeds)


def main(frames: int, overrides: list[str]) -> None:
    if not any(o.startswith("simulator=") for o in overrides):
        overrides = ["simulator=mujoco", *overrides]
    cfg = config("sensors=depth", *overrides)
    sim = build_components(cfg).simulator
    plain = build_components(config(*[o for o in overrides if not o.startswith("sensors")])).simulator
    camera = sim.camera
    resets = reset_time(sim, range(5)) - reset_time(plain, range(5))
    step = lambda world: lambda: world.execute(world.home)  # noqa: E731
    render = per_call(sim._render_depth, frames, step(sim))
    observe = per_call(lambda: sim.observe().depth, frames, step(sim))  # the image is rendered when read
    state = per_call(plain.observe, frames, step(plain))
    print(f"{cfg.simulator._target_} depth {camera.width}x{camera.height} (fov_y {camera.fov_y:g} deg), {frames} frames:")
    print(f"  render     {1000 * render:7.3f} ms per frame")
    print(f"  observe()  {1000 * observe:7.3f} ms with the camera, {1000 * state:.3f} ms without")
    print(f"  reset()    {1000 * resets:+7.1f} ms per episode for the camera (its renderer)")


if __name__ == "__main__":
    args = sys.argv[1:]
    n = int(args.pop(0)) if args and args[0].isdigit() else 200
    main(n, args)
