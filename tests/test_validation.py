"""Bad input: one clear error naming the key and what is allowed, a non-zero exit, nothing written."""

import dataclasses
import math
import typing

import pytest
from hydra.errors import InstantiationException
from omegaconf import MISSING, OmegaConf

from mpl.jobs import schema
from mpl.jobs.schema import ConfigError, check_everything
from mpl.method.ensemble import create_ensemble
from tests.conftest import CONF, compose_config, run_py

# (override(s), texts the error must contain)
BAD_INPUTS = [
    (["selector=nope"], "Available options in 'selector'"),
    (["simulator=nope"], "Available options in 'simulator'"),
    (["job=nope"], "Available options in 'job'"),
    (["task.uncertainty=-0.1"], "task.uncertainty must be a finite number >= 0, got -0.1"),
    (["task.uncertainty=nan"], "task.uncertainty must be a finite number >= 0, got nan"),
    (["task.uncertainty=inf"], "task.uncertainty must be a finite number >= 0, got inf"),
    (["task.friction=[0.02,nan]"], "task.friction must be [low, high] of finite numbers with 0.0 <= low <= high"),
    (["ensemble.size=0"], "ensemble.size must be an integer in [1, 1000], got 0"),
    (["ensemble.size=100000"], "ensemble.size must be an integer in [1, 1000], got 100000"),
    (["ensemble.size=abc"], "full_key: ensemble.size"),
    (["eval.n_envs=1.5"], "full_key: eval.n_envs"),
    (["eval.max_steps=0"], "eval.max_steps must be an integer >= 1"),
    (["eval.split=holdout"], ("full_key: eval.split", "expected one of [train, val, test]")),
    (["eval.workers=0"], "eval.workers must be an integer >= 1 or null"),
    (["executor=slurm"], "Could not find 'executor/slurm'"),
    (["seeds.val=1000"], "seeds.train, seeds.val and seeds.test must differ"),
    (["switching.window=0"], "switching.window must be an integer >= 1"),
    (["record.episodes=[-1]"], "record.episodes must be 'auto' or a list of episode indices >= 0"),
    (["eval.n_envs=3", "record.episodes=[1,3]"],
     "record.episodes: episode(s) [3] outside the 3 episodes of eval.n_envs=3; allowed: indices 0 to 2, or 'auto'"),
    (["sweep_plot=pie"], ("sweep_plot: 'pie' is not a sweep figure",
                          "expected one of [methods, uncertainty, yaw_uncertainty, width_uncertainty]")),
    (["planner.velocity_scale=2"], "planner.velocity_scale must be a finite number in (0, 1], got 2"),
    (["planner.controller.kp=inf"], "planner.controller.kp must be a finite number >= 0, got inf"),
    (["task.success_threshold=-1"], "task.success_threshold must be a finite number in (0, 1.5707963267948966)"),
    (["train.lr=nan"], "train.lr must be a finite number > 0, got nan"),
    (["collect.probe_every=-1"], "collect.probe_every must be an integer >= 0, got -1"),
    (["method=learned_f1", "models.f1=/no/such/model.pt"], "selector.model: no model file at /no/such/model.pt"),
    (["+experiment=train", "train.dataset=/no/such/dataset.npz"], "dataset file not found: /no/such/dataset.npz"),
    (["hydra.run.dir=/proc/mpl-out"], "hydra.run.dir: cannot write to /proc/mpl-out"),
    (["cache.dir=/proc/mpl-cache"], "cache.dir: cannot write to /proc/mpl-cache"),
    (["executor=ray", "executor.num_cpus=-1"], "executor.num_cpus must be a finite number >= 0"),
    (["executor.max_restarts=-1"], "executor.max_restarts must be an integer >= 0"),
    (["simulator=mujoco", "simulator.noslip_iterations=-1"], "simulator.noslip_iterations must be an integer >= 0, got -1"),
    (["simulator=mujoco", "simulator.cone=round"], "simulator.cone must be one of ['pyramidal', 'elliptic'], got 'round'"),
    (["simulator=pybullet", "simulator.solver_iterations=0"], "simulator.solver_iterations must be an integer >= 1, got 0"),
    (["skill=door_open", "planner.face=[outer]"], "planner.face must be one of ['outer', 'inner'], got ['outer']"),
    (["task.object.urdf=/no/such.urdf"], "task.object.urdf: no such file '/no/such.urdf'"),
    (["skill=drawer_open", "task.geometry.handle.standout=0.01"],
     "task.geometry.handle.standout (0.01) must exceed its thickness (0.012): the posts stand the bar off the face"),
    ([f"task.object.urdf={CONF.parent / 'tests/fixtures/cabinet.urdf'}", "task.object.joint=door"],
     "task.object.joint: no joint 'door' in task.object.urdf"),
]


@pytest.mark.parametrize("overrides,message", BAD_INPUTS, ids=[" ".join(o) for o, _ in BAD_INPUTS])
def test_bad_input_is_rejected_before_anything_is_written(tmp_path, overrides, message):
    proc, out, db = run_py(tmp_path, "eval.n_envs=1", *overrides)
    assert proc.returncode != 0
    for text in (message,) if isinstance(message, str) else message:
        assert text in proc.stderr, proc.stderr
    assert not out.exists() and not db.exists() and not (tmp_path / "cache").exists()
    assert "Traceback" not in proc.stderr and "Error in call to target" not in proc.stderr  # one line, the plugin's own


def test_bad_sweep_point_fails_without_leaving_its_folder(tmp_path):
    proc, sweep, _ = run_py(tmp_path, "eval.n_envs=1", "tracking.enabled=false", "ensemble.size=0", multirun=True)
    assert proc.returncode != 0 and "ensemble.size must be an integer in [1, 1000]" in proc.stderr
    assert not (sweep / "0").exists()


def _float_leaves(value, key=""):
    """The config keys (``a.b``, ``a.b[i]`` for list elements) whose values are floats."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _float_leaves(v, f"{key}.{k}" if key else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _float_leaves(v, f"{key}[{i}]")
    elif isinstance(value, float):
        yield key


def _schema_fields(cls=schema.MplConfig, prefix=""):
    """(key, field, type) of every field of the schema dataclasses, nested ones included, from the
    dataclasses themselves (``Optional[X]`` read as ``X``)."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        hint = hints[f.name]
        if typing.get_origin(hint) is typing.Union:
            hint = next(a for a in typing.get_args(hint) if a is not type(None))
        yield f"{prefix}{f.name}", f, hint
        if dataclasses.is_dataclass(hint):
            yield from _schema_fields(hint, f"{prefix}{f.name}.")


#: Every option of the groups whose plugins check their own float parameters.
PLUGIN_GROUPS = ("task", "simulator", "planner", "switching", "executor")
PLUGIN_OPTIONS = [f"{g.name}={f.stem}" for g in sorted(CONF.iterdir()) if g.name in PLUGIN_GROUPS for f in sorted(g.glob("*.yaml"))]


#: Schema sections that are null unless an experiment sets them: their keys are checked there.
SECTION_EXPERIMENTS = {"rl": "+experiment=rl_baseline", "bc": "+experiment=bc_baseline", "paper": "+experiment=paper"}


def _float_cases() -> list[tuple[str, str]]:
    """(option, key) for every float key of the schema and of every option of the plugin groups."""
    cases = {(SECTION_EXPERIMENTS.get(key.split(".")[0], ""), key) for key, _, hint in _schema_fields() if hint is float}
    cases |= {(SECTION_EXPERIMENTS.get(key.split(".")[0], ""), f"{key}[0]") for key, _, hint in _schema_fields()
              if hint == list[float]}  # a list of floats: its first element
    for option in PLUGIN_OPTIONS:
        group = option.split("=")[0]
        leaves = _float_leaves(OmegaConf.to_container(compose_config(option), resolve=True, throw_on_missing=False))
        cases |= {(option, key) for key in _one_per_mode(leaves) if key.startswith(f"{group}.")}
    return sorted(cases)


def _one_per_mode(keys):
    """``keys`` with one of each contact mode's planner keys (``planner.modes.<name>.planner.*``):
    those are a planner option's own, checked with it; one shows that the mode's error names its key."""
    seen = set()
    for key in keys:
        mode = key.split(".planner.")[0] if key.startswith("planner.modes.") and ".planner." in key else None
        if mode is None or mode not in seen:
            seen.add(mode)
            yield key


FLOAT_CASES = _float_cases()


def test_the_float_keys_were_found():
    keys = {key for _, key in FLOAT_CASES}
    assert {"train.lr", "train.val_fraction", "task.uncertainty", "task.friction[1]", "simulator.stiffness",
            "planner.controller.kp", "planner.paddle.offset", "ensemble.unstick_noise"} <= keys
    assert {"simulator=mujoco", "simulator=pybullet"} <= {option for option, _ in FLOAT_CASES}


def _override(option: str, key: str, value: float) -> str:
    """``key=value``; a list element is set by overriding its list."""
    if "[" not in key:
        return f"{key}={value}"
    name, index = key[:-1].split("[")
    items = list(OmegaConf.select(compose_config(*filter(None, [option])), name))
    items[int(index)] = value
    return f"{name}=[{','.join(map(str, items))}]"


@pytest.mark.parametrize("value", [math.nan, math.inf], ids=["nan", "inf"])
@pytest.mark.parametrize("option,key", FLOAT_CASES, ids=[f"{o} {k}".strip() for o, k in FLOAT_CASES])
def test_every_float_key_refuses_non_finite_values(option, key, value):
    """The check the CLI runs before anything is written (CheckConfig: check_everything) names the key."""
    cfg = compose_config(*filter(None, [option]), _override(option, key, value))
    with pytest.raises((ConfigError, InstantiationException)) as err:
        check_everything(cfg)
    assert f"{key.split('[')[0]} must be" in str(err.value)


def test_the_schema_holds_no_defaults():
    """conf/config.yaml holds every value (and documents it); the dataclasses only types and ranges."""
    with_defaults = [key for key, f, _ in _schema_fields() if (f.default is not MISSING or f.default_factory is not dataclasses.MISSING)]
    assert with_defaults == []


def test_create_ensemble_checks_its_size_before_planning():
    with pytest.raises(ConfigError, match=r"ensemble.size must be an integer in \[1, 1000\], got 100000"):
        create_ensemble(planner=None, estimate=None, goal=None, size=100000, seed=(0,))
