"""Evaluation over environments: workers, seeds and splits."""

from dataclasses import asdict

import pytest

from mpl.core.rng import environment_seed
from mpl.jobs.evaluation import iter_episodes, split_root
from tests.conftest import compose_config


def strip_timing(record):
    row = asdict(record)
    row.pop("planning_time")
    row.pop("wall_time")
    return row


def test_results_do_not_depend_on_the_number_of_workers():
    cfg = compose_config("ensemble.size=3", "eval.n_envs=4")
    one = [strip_timing(r) for r, _ in iter_episodes(cfg, range(4), workers=1)]
    two = [strip_timing(r) for r, _ in iter_episodes(cfg, range(4), workers=2)]
    assert one == two
    assert len({r["env_seed"] for r in one}) == 4


def test_splits_are_disjoint_and_named():
    cfg = compose_config()
    seeds = {split: {environment_seed(split_root(cfg, split), i) for i in range(1000)} for split in ("train", "val", "test")}
    assert not (seeds["train"] & seeds["val"]) and not (seeds["train"] & seeds["test"]) and not (seeds["val"] & seeds["test"])
    with pytest.raises(ValueError, match="not a valid Split"):
        split_root(cfg, "holdout")
