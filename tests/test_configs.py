"""Every option of every config group composes and instantiates; unknown options fail clearly."""

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException, MissingConfigException

from mpl.core.options import group_options
from mpl.jobs.components import build_components
from mpl.method.learning import ProgressRegressor
from plugins.mujoco_world.world import rendering_error
from tests.conftest import CONF, compose_config

GROUPS = sorted(p.name for p in CONF.iterdir() if p.is_dir() and p.name != "experiment")
#: Every option on Hydra's search path (conf/ and installed plugin packages'), as run.py finds them.
OPTIONS = [(g, option) for g in GROUPS for option in group_options(g)]
EXPERIMENTS = group_options("experiment")


def _skill_of() -> dict[tuple[str, str], str]:
    """The skill preset (``skill=NAME``) that chooses each task and planner: a task or planner
    made for one skill composes with that skill's other parts."""
    out = {}
    with initialize_config_dir(str(CONF), version_base="1.3"):
        for skill in group_options("skill"):
            choices = compose("config", [f"skill={skill}"], return_hydra_config=True).hydra.runtime.choices
            out.update({("task", choices.task): skill, ("planner", choices.planner): skill})
    return out


SKILL_OF = _skill_of()
#: Groups (or options) that need other choices: a sensor needs a simulator that renders, and
#: LearnedF3 a sensor too.
NEEDS = {"sensors": ["simulator=mujoco"], ("method", "learned_f3"): ["simulator=mujoco", "sensors=depth"]}


def test_contract_groups_exist():
    for group in ("simulator", "planner", "switching", "selector"):
        assert group in GROUPS
    assert ("simulator", "sapien") in OPTIONS and ("planner", "door_push") in OPTIONS
    assert SKILL_OF[("task", "drawer_close")] == "drawer_close" and SKILL_OF[("planner", "door_push")] == "door_close"


@pytest.fixture(scope="module")
def model_overrides(tmp_path_factory):
    """Real (untrained) model files for the learned selectors, so no config depends on what
    some MLflow store happens to hold."""
    folder = tmp_path_factory.mktemp("models")
    f1 = ProgressRegressor(29, feature_set="F1").save(folder / "f1.pt")
    f2 = ProgressRegressor(175, feature_set="F2", history=6).save(folder / "f2.pt")
    f3 = ProgressRegressor(175, feature_set="F3", history=6, image_shape=[96, 128]).save(folder / "f3.pt")
    return [f"models.f1={f1}", f"models.f2={f2}", f"models.f3={f3}"]


@pytest.mark.parametrize("group,option", OPTIONS)
def test_every_option_instantiates(group, option, model_overrides):
    skill = SKILL_OF.get((group, option))
    needs = NEEDS.get((group, option), NEEDS.get(group, []))
    if "sensors=depth" in needs + [f"{group}={option}"] and (error := rendering_error()):
        pytest.skip(f"MuJoCo cannot render here: {error}")
    cfg = compose_config(f"{group}={option}" if skill is None else f"skill={skill}", *needs, *model_overrides)
    components = build_components(cfg)
    assert components.simulator.control_dt > 0
    assert cfg.eval.max_steps == 200


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_composes(experiment, model_overrides):
    cfg = compose_config(f"+experiment={experiment}", *model_overrides)
    assert experiment.startswith(cfg.name)  # transfer_eval runs under the transfer experiment's name
    build_components(cfg)


@pytest.mark.parametrize("group", GROUPS)
def test_unknown_option_names_the_allowed_ones(group):
    with pytest.raises((MissingConfigException, ConfigCompositionException)) as err:
        compose_config(f"{group}=no_such_option")
    message = str(err.value)
    assert f"'{group}/no_such_option'" in message
    for _, option in (o for o in OPTIONS if o[0] == group):
        assert option in message
