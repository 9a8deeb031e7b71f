"""Every option of every config group composes and instantiates; unknown options fail clearly."""

import pytest
from hydra.errors import ConfigCompositionException, MissingConfigException

from mpl.components import build_components
from tests.conftest import CONF, compose_config

GROUPS = sorted(p.name for p in CONF.iterdir() if p.is_dir() and p.name != "experiment")
OPTIONS = [(g, f.stem) for g in GROUPS for f in sorted((CONF / g).glob("*.yaml"))]
EXPERIMENTS = sorted(f.stem for f in (CONF / "experiment").glob("*.yaml"))


def test_contract_groups_exist():
    for group in ("simulator", "planner", "switching", "selector"):
        assert group in GROUPS
    assert ("simulator", "sapien") in OPTIONS and ("planner", "door_push") in OPTIONS


@pytest.mark.parametrize("group,option", OPTIONS)
def test_every_option_instantiates(group, option):
    cfg = compose_config(f"{group}={option}")
    components = build_components(cfg)
    assert components.simulator.control_dt > 0
    assert cfg.eval.max_steps == 200


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_composes(experiment):
    cfg = compose_config(f"+experiment={experiment}")
    assert cfg.name == experiment
    build_components(cfg)


@pytest.mark.parametrize("group", GROUPS)
def test_unknown_option_names_the_allowed_ones(group):
    with pytest.raises((MissingConfigException, ConfigCompositionException)) as err:
        compose_config(f"{group}=no_such_option")
    message = str(err.value)
    assert f"'{group}/no_such_option'" in message
    for _, option in (o for o in OPTIONS if o[0] == group):
        assert option in message
