"""selector=oracle: the nearest hypothesis, read of the true world through the simulator's privileged channel."""

from dataclasses import replace

import numpy as np
import pytest

from mpl.core.checks import ConfigError
from mpl.core.rng import environment_seed
from mpl.jobs.components import build_components, privileged
from mpl.jobs.evaluation import run_one, split_root
from mpl.jobs.store import episode_key
from mpl.method.ensemble import create_ensemble
from mpl.method.execution import run_episode
from mpl.method.learning import ProgressRegressor
from plugins.cabinet import Cabinet, CabinetPose
from plugins.selectors import OracleSelector
from tests.conftest import CONF, SIMULATORS, compose_config

SKILLS = sorted(f.stem for f in (CONF / "skill").glob("*.yaml"))
SELECTORS = sorted(f.stem for f in (CONF / "selector").glob("*.yaml"))


class KeywordSelector:
    """A selector that keeps whatever build_components hands it."""

    privileged = False
    history = 1
    predicts_progress = False
    fingerprint = ""
    image_shape = None

    def __init__(self, **handed) -> None:
        self.handed = handed


class PrivilegedKeywordSelector(KeywordSelector):
    privileged = True


class Undeclared:
    """A selector and a simulator plugin that leave out the class attributes their Protocols
    declare (``privileged``; ``renders``), which build_components reads off the class."""

    history = 1
    predicts_progress = False
    fingerprint = ""
    image_shape = None

    def __init__(self, *args, **settings) -> None:
        pass


class WorldWithoutTruth:
    """A simulator plugin that offers no privileged channel (only what build_components reads of it)."""

    renders = False
    no_render_reason = "it is a test's stand-in"
    control_dt = 0.05
    camera = None

    def __init__(self, task, **settings) -> None:
        self.task = task


@pytest.fixture(scope="module")
def oracle():
    """The default skill and simulator, selector=oracle; the world reset to a val environment."""
    components = build_components(compose_config("method=oracle"))
    components.simulator.reset(environment_seed(2000, 0))
    return components


def _plans_for(components, offsets):
    """One plan for the true cabinet shifted by each offset (m), and their hypotheses."""
    truth = components.simulator.truth()
    rng = np.random.default_rng(0)
    hypotheses = [replace(truth, objects=truth.objects.translated(np.array(o))) for o in offsets]
    planner = components.planner
    return [planner.make_policy(planner.plan(h, components.task.goal, rng)) for h in hypotheses]


def test_the_truth_is_the_drawn_environment_which_the_estimate_is_not(oracle):
    sim = oracle.simulator
    truth, estimate = sim.truth(), sim.estimate()
    drawn = oracle.task.sample_environment(environment_seed(2000, 0)).cabinet
    assert np.allclose(truth.objects.pose.position, drawn.pose.position) and truth.objects.geometry == drawn.geometry
    assert not np.allclose(truth.objects.pose.position, estimate.objects.pose.position)
    assert np.allclose(truth.joints, estimate.joints) and np.allclose(truth.object_joints, estimate.object_joints)


def test_distance_is_how_far_the_pushed_face_truly_stands_from_the_hypothesis(oracle):
    planner, truth = oracle.planner, oracle.simulator.truth()
    assert planner.distance(truth, truth) == 0.0
    shifted = replace(truth, objects=truth.objects.translated(np.array([0.03, -0.04, 0.0])))
    assert planner.distance(shifted, truth) == pytest.approx(0.05)
    cabinet, turn = truth.objects, 0.1
    turned = replace(truth, objects=Cabinet(CabinetPose(cabinet.pose.position, cabinet.pose.yaw + turn), cabinet.geometry))
    # every corner of the face swings about the vertical through the cabinet's origin: the furthest moves most
    corners = planner._face_corners(cabinet, float(truth.object_joints[0]))
    radius = np.max(np.linalg.norm((corners - cabinet.pose.position)[:, :2], axis=1))
    assert planner.distance(turned, truth) == pytest.approx(2 * radius * np.sin(turn / 2))


def test_the_oracle_follows_the_plans_nearest_the_truth_first(oracle):
    ensemble = _plans_for(oracle, [(0.06, 0, 0), (0, 0.02, 0), (0, 0, -0.04)])
    selector, obs, rng = oracle.selector, oracle.simulator.observe(), np.random.default_rng(0)
    first = selector.best([obs], ensemble, rng)
    assert np.allclose(first, [-0.06, -0.02, -0.04]) and np.argmax(first) == 1
    # each re-selection (the history holds more than the first observation) passes to the next nearest,
    # not back to a plan already followed; once all have had their turn, the order starts over
    again = [int(np.argmax(selector.best([obs, obs], ensemble, rng))) for _ in range(4)]
    assert again == [2, 0, 1, 2]
    assert int(np.argmax(selector.best([obs], ensemble, rng))) == 1  # a new episode starts from the nearest


def test_only_a_selector_that_declares_it_is_handed_the_channel(tmp_path):
    assert [o for o in SELECTORS if privileged(str(compose_config(f"selector={o}").selector._target_))] == ["hindsight", "oracle"]
    plain = build_components(compose_config("selector._target_=tests.test_oracle.KeywordSelector"))
    assert plain.selector.handed == {}
    ceiling = build_components(compose_config("selector._target_=tests.test_oracle.PrivilegedKeywordSelector"))
    handed = ceiling.selector.handed
    assert set(handed) == {"truth", "distance", "rollouts"}  # all of it, to a constructor that takes any keyword
    assert handed["truth"].__self__ is ceiling.simulator and handed["truth"].__func__ is type(ceiling.simulator).truth
    assert handed["distance"].__self__ is ceiling.planner
    assert handed["rollouts"].world is ceiling.simulator
    assert set(vars(build_components(compose_config("method=oracle")).selector)) == {"truth", "distance", "_chosen"}


@pytest.mark.parametrize("option", [o for o in SELECTORS if o not in ("oracle", "hindsight")])
def test_no_configured_selector_but_the_privileged_ones_holds_anything_of_the_simulator(option, tmp_path):
    model = ProgressRegressor(29, feature_set="F1").save(tmp_path / "f1.pt")
    components = build_components(compose_config(f"selector={option}", f"models.f1={model}"))
    sim = components.simulator
    held = list(vars(components.selector).values())
    assert not any(v is sim or getattr(v, "__self__", None) is sim for v in held)


def test_a_plugin_that_leaves_out_a_declared_class_attribute_is_refused_by_name():
    target = "tests.test_oracle.Undeclared"
    with pytest.raises(ConfigError, match=rf"selector={target}: {target} does not declare 'privileged', which every selector"):
        build_components(compose_config(f"selector._target_={target}"))
    with pytest.raises(ConfigError, match=rf"simulator={target}: {target} does not declare 'renders', which every simulator"):
        build_components(compose_config("sensors=depth", f"simulator._target_={target}"))


def test_a_simulator_without_the_channel_is_refused_the_oracle():
    with pytest.raises(ConfigError, match=r"selector=oracle reads the true world .* truth\(\)"):
        build_components(compose_config("method=oracle", "simulator._target_=tests.test_oracle.WorldWithoutTruth"))


def test_the_preset_labels_the_oracle_the_nearest_hypothesis_and_keys_its_episodes_apart():
    cfg, baseline = compose_config("method=oracle"), compose_config("method=rand_progress")
    assert cfg.label == "Nearest hypothesis" and cfg.switching == baseline.switching
    assert OracleSelector.fingerprint == ""
    assert episode_key(cfg, OracleSelector.fingerprint, ()) != episode_key(baseline, "", ())


@pytest.mark.parametrize("simulator", SIMULATORS)
@pytest.mark.parametrize("skill", SKILLS)
def test_the_oracle_runs_every_skill_in_every_simulator(skill, simulator):
    cfg = compose_config(f"skill={skill}", f"simulator={simulator}", "method=oracle")
    components = build_components(cfg)
    sim, planner = components.simulator, components.planner
    sim.reset(environment_seed(split_root(cfg, "val"), 0))
    ensemble = create_ensemble(planner, sim.estimate(), components.task.goal, size=3, seed=(0, "oracle"), cache=None)
    truth = sim.truth()
    distances = [planner.distance(p.path.info["hypothesis"], truth) for p in ensemble]
    episode = run_episode(sim, ensemble, components.selector, components.switching, components.task.goal,
                          max_steps=15, rng=np.random.default_rng(0))
    assert episode.steps == 15 and episode.segments[0].plan == int(np.argmin(distances))
    assert episode.segments[0].score == pytest.approx(-min(distances)) and min(distances) > 0


def _successes(method: str, n_envs: int) -> int:
    cfg = compose_config(f"method={method}", "task.uncertainty=0.1", "eval.split=val")
    components = build_components(cfg)
    return sum(run_one(components, cfg, index)[0].success for index in range(n_envs))


def test_the_nearest_hypothesis_closes_at_least_as_many_doors_as_rand_progress_at_10_cm():
    # Measured (SAPIEN, +-10 cm, the first 20 val environments): Oracle 20/20, RandProgress 17/20; an oracle
    # that always re-chose the nearest plan left a stalled plan in control and closed 15.
    oracle, baseline = _successes("oracle", 20), _successes("rand_progress", 20)
    assert oracle >= baseline
