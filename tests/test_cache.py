"""Caches never change a result: a cached episode is this run's result without another run's files,
and an entry that cannot be read, or holds something else, is a miss (recomputed and rewritten)."""

import csv
import os
import pickle
import shutil
from pathlib import Path

import pytest
import torch

from mpl.jobs.store import EpisodeStore, PlanCache
from tests.conftest import run_py

FAST = ("eval.n_envs=2", "eval.max_steps=40", "ensemble.size=3", "tracking.enabled=false", "eval.workers=1")
QUIET = (*FAST, "record.episodes=[]")  # a recorded episode is always run, never read from the cache


def episodes(out: Path) -> list[dict]:
    with (out / "episodes.csv").open() as f:
        return list(csv.DictReader(f))


def results(out: Path) -> list[tuple]:
    return [(r["success"], r["steps"], r["distance_to_goal"], r["choices"]) for r in episodes(out)]


@pytest.mark.slow
def test_a_cached_episode_never_points_into_another_runs_folder(tmp_path):
    first, out, _ = run_py(tmp_path, *FAST, "tracking.enabled=true")  # records episodes 0 and 1 (auto)
    assert first.returncode == 0, first.stderr
    assert all(Path(r["recording"]).is_file() for r in episodes(out))
    shutil.rmtree(out)
    # Same episodes from the cache; this run records none, then only episode 1 (which it re-runs).
    again, out, _ = run_py(tmp_path, *FAST, "tracking.enabled=true", "record.episodes=[]")
    assert again.returncode == 0, again.stderr[-2000:]
    assert [r["recording"] for r in episodes(out)] == ["", ""]
    shutil.rmtree(out)
    third, out, _ = run_py(tmp_path, *FAST, "record.episodes=[1]")
    assert third.returncode == 0, third.stderr[-2000:]
    rows = episodes(out)
    assert rows[0]["recording"] == "" and Path(rows[1]["recording"]).parent == out / "recordings"


#: Ways an entry goes bad beyond truncation (already a miss): each entry gets one of them in turn.
GARBAGE = [
    lambda data: os.urandom(len(data)),  # random bytes
    lambda data: b"\x80\x09" + data[2:],  # an unsupported pickle protocol
    lambda data: data[:2] + b"\xff\xfe" + data[4:],  # undecodable bytes inside
    lambda data: pickle.dumps({"not": "what the key promises"}),  # a readable entry of the wrong kind
]


def scramble(folder: Path) -> int:
    entries = sorted(folder.rglob("*.pkl"))
    for i, path in enumerate(entries):
        path.write_bytes(GARBAGE[i % len(GARBAGE)](path.read_bytes()))
    return len(entries)


@pytest.mark.parametrize("kind", ["episodes", "plans"])
def test_an_unreadable_cache_entry_is_a_miss_not_a_failed_episode(tmp_path, kind):
    first, out, _ = run_py(tmp_path, *QUIET)
    assert first.returncode == 0, first.stderr
    expected = results(out)
    cache = tmp_path / "cache"
    if kind == "plans":  # plan entries only: the episodes must be re-run, and they then read the plans
        shutil.rmtree(cache / "episodes")
    n = scramble(cache / kind)
    assert n >= 2
    again, out, _ = run_py(tmp_path, *QUIET)
    assert again.returncode == 0, again.stderr[-2000:]
    assert results(out) == expected and all(r["error"] == "" for r in episodes(out))
    warnings = [line for line in again.stderr.splitlines() if "unreadable cache entries" in line]
    assert len(warnings) == 1 and f"{n} unreadable cache entries" in warnings[0], again.stderr[-2000:]
    # Rewritten: a third run reads them all and says nothing.
    third, out, _ = run_py(tmp_path, *QUIET)
    assert results(out) == expected and "unreadable" not in third.stderr


class Exploit:
    """A pickle that would write a file when loaded, were its callable allowed."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (Path.write_text, (self.marker, "pwned"))


def test_a_cache_entry_cannot_run_code(tmp_path):
    marker = tmp_path / "marker"
    store = EpisodeStore(tmp_path, "key", lambda index, value: True)
    plans = PlanCache(tmp_path, "base")
    store.put_episode(0, Exploit(marker))
    plans.put("k" * 20, Exploit(marker))
    assert store.get_episode(0) is None and plans.get("k" * 20) is None
    assert not marker.exists() and store.unreadable == 1 and plans.unreadable == 1
    # Numbers and the project's own classes still load.
    store.put_episode(1, {"a": [1.5, 2]})
    assert store.get_episode(1) == {"a": [1.5, 2]}


def _register(uri: str, model_file: Path) -> None:
    from mpl.jobs.training import register
    from mpl.records.tracking import JobRun, client_for, experiment_id

    client = client_for(uri)
    run = JobRun(client, client.create_run(experiment_id(client, "models")).info.run_id)
    run.log_artifact(model_file, "model")
    register(run, "mpl-best-f1")


@pytest.mark.slow
def test_a_retrained_registry_model_is_not_served_from_the_cache(tmp_path):
    """``models:/NAME/latest`` names other weights after a training: episodes run by the old model
    must not be reused for the new one (their key holds the weights' digest, not only the URI)."""
    from mpl.method.learning import ProgressRegressor

    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    files = []
    for seed in (0, 1):
        torch.manual_seed(seed)
        (tmp_path / f"m{seed}").mkdir()
        files.append(ProgressRegressor(29, feature_set="F1").save(tmp_path / f"m{seed}" / "model.pt"))
    args = (*QUIET, "method=learned_f1", "models.f1=models:/mpl-best-f1/latest", f"tracking.uri={uri}")

    def timings():
        proc, out, _ = run_py(tmp_path / "a", *args)
        assert proc.returncode == 0, proc.stderr[-2000:]
        return [r["wall_time"] for r in episodes(out)]

    _register(uri, files[0])
    first = timings()
    assert timings() == first  # the same model: served from the cache
    _register(uri, files[1])
    assert timings() != first  # the new latest: run again


def test_the_plans_an_episode_ran_are_saved_again_with_their_trajectory(tmp_path):
    """A plan is saved as it was made (no toppra for plans that never run); once an episode has run
    it, it is saved again with its trajectory, so a later job that loads it does not compute it
    again, and the episode that job runs is the same."""
    from mpl.core.rng import environment_seed
    from mpl.jobs.components import build_components
    from mpl.jobs.evaluation import run_one
    from mpl.method.ensemble import create_ensemble
    from tests.conftest import compose_config

    cfg = compose_config(*FAST[:3], "tracking.enabled=false", "record.episodes=[]", f"cache.dir={tmp_path}",
                         "cache.episodes=false")
    components = build_components(cfg)
    record, episode = run_one(components, cfg, 0)
    cache, env_seed = components.plan_cache, environment_seed(int(cfg.seeds.test), 0)
    components.simulator.reset(env_seed)  # the estimate the plans were made from
    estimate = components.simulator.estimate()
    seed = (int(cfg.seed), env_seed, "ensemble")
    stored = lambda: [cache.get(cache.key(estimate, (*seed, i))) for i in range(3)]  # noqa: E731
    ran = set(episode.choices)
    assert ran and all((plan is not None) == (i in ran) for i, plan in enumerate(stored()))  # random selection made no other
    assert all(stored()[i]._reference is not None for i in ran)
    list(create_ensemble(components.planner, estimate, components.task.goal, 3, seed, cache=cache))  # makes the others
    assert all((plan._reference is not None) == (i in ran) for i, plan in enumerate(stored()))  # saved as made
    again, replay = run_one(build_components(cfg), cfg, 0)
    assert (again.success, again.steps, again.choices) == (record.success, record.steps, record.choices)
    assert (replay.observations == episode.observations).all()


def test_a_plan_loaded_and_saved_unchanged_is_not_written_again(tmp_path, components):
    """Saving again a plan whose pickle is the one read leaves its entry alone (a run that computed
    nothing new); one that computed its trajectory meanwhile is written."""
    from mpl.method.ensemble import create_ensemble

    sim = components.simulator
    sim.reset(2)
    estimate, seed = sim.estimate(), (0, 2, "ensemble")
    list(create_ensemble(components.planner, estimate, components.task.goal, 1, seed, cache=PlanCache(tmp_path, "b")))
    cache = PlanCache(tmp_path, "b")  # another process's
    key = cache.key(estimate, (*seed, 0))
    entry = cache._path(key)
    plan = cache.get(key)
    plan.enter(sim.observe())  # computes its trajectory
    plan.act(sim.observe())  # and moves its tracking on, which a pickle does not keep
    written = entry.stat().st_mtime_ns
    cache.put(key, plan)
    assert entry.stat().st_mtime_ns != written and PlanCache(tmp_path, "b").get(key)._reference is not None
    written = entry.stat().st_mtime_ns
    again = PlanCache(tmp_path, "b")
    loaded = again.get(key)
    loaded.enter(sim.observe())
    loaded.act(sim.observe())
    os.utime(entry, ns=(written, written))
    again.put(key, loaded)
    assert entry.stat().st_mtime_ns == written


def test_a_plan_key_is_the_digest_of_its_base_estimate_and_stream(components):
    """PlanCache.key puts the JSON together from its parts: the digest of the whole, for an
    estimate asked again and for another."""
    from mpl.jobs.keys import digest

    cache, sim = PlanCache(Path("unused"), "base-x"), components.simulator
    for seed in (1, 1, 2):
        sim.reset(seed)
        estimate = sim.estimate()
        for stream_keys in ((0, seed, "ensemble", 0), (0, seed, "ensemble", 3)):
            expected = digest({"base": "base-x", "estimate": estimate, "stream": list(stream_keys)})
            assert cache.key(estimate, stream_keys) == expected
    assert cache.key(estimate, (0, 2, "ensemble", 0)) != cache.key(estimate, (0, 2, "ensemble", 1))
