"""The reports' statistic: paired bootstrap intervals over the same test environments, the
verdicts they decide, and the claim lines of the reports that carry them."""

import json
import re
import time

import numpy as np
import pytest

from mpl.jobs.claims import sweep_rows
from mpl.jobs.images import image_claims
from mpl.jobs.paper import ablation_claims, meta_claims
from mpl.jobs.transfer import transfer_claims
from mpl.records.stats import Sample, average, bootstrap_mean, combine, paired_bootstrap, read_sample, verdict
from mpl.records.summary import EpisodeRecord, summarize, write_episodes
from plugins.cabinet import CabinetDoorTask

ENVS = np.arange(1000, 1100)  # 100 environment seeds
AXIS = CabinetDoorTask.uncertainty_axes["uncertainty"]  # printed as ±10 cm


def sample(name: str, values, envs=ENVS) -> Sample:
    return Sample(name, np.asarray(envs), np.asarray(values, dtype=float))


def successes(*ranges: tuple[int, int]) -> np.ndarray:
    """Success (1) in the environments of the given [start, stop) ranges, failure elsewhere."""
    out = np.zeros(len(ENVS))
    for start, stop in ranges:
        out[start:stop] = 1
    return out


def test_a_clear_difference_holds_identical_is_a_tie_and_reversed_does_not_hold():
    better, worse = sample("a", successes((0, 80))), sample("b", successes((0, 50)))
    interval = paired_bootstrap(better, worse)
    assert interval.estimate == pytest.approx(0.30) and 0 < interval.low < 0.30 < interval.high
    assert verdict(interval, "higher") == "holds"
    same = paired_bootstrap(better, sample("a again", successes((0, 80))))
    assert (same.estimate, same.low, same.high) == (0, 0, 0) and verdict(same, "higher") == "a tie"
    assert verdict(paired_bootstrap(worse, better), "higher") == "does not hold"


def test_lower_is_better_turns_the_sides():
    fewer, more = sample("a", np.full(100, 60.0) + np.arange(100) % 7), sample("b", np.full(100, 80.0) + np.arange(100) % 5)
    interval = paired_bootstrap(fewer, more)
    assert interval.high < 0
    assert verdict(interval, "lower") == "holds" and verdict(interval, "higher") == "does not hold"


def test_environments_are_paired_by_seed_not_by_position():
    """The same values listed in another order of environments give the same interval; a
    positional pairing would not (b's gains fall in environments where a also succeeds)."""
    a, b = successes((0, 60)), successes((10, 65))
    order = np.random.default_rng(3).permutation(100)
    straight = paired_bootstrap(sample("a", a), sample("b", b))
    shuffled = paired_bootstrap(sample("a", a), sample("b", b[order], ENVS[order]))
    assert straight == shuffled


def test_samples_over_other_environments_are_refused():
    a = sample("LearnedF2", successes((0, 80)))
    with pytest.raises(ValueError, match=r"LearnedF2 and RandProgress are not over the same test environments: 5 only in the first, "
                                         r"5 only in the second"):
        paired_bootstrap(a, sample("RandProgress", successes((0, 50)), np.r_[ENVS[:95], np.arange(5)]))
    with pytest.raises(ValueError, match="not over the same test environments: 50 only in the first, 0 only"):
        paired_bootstrap(a, sample("RandProgress", successes((0, 50))[:50], ENVS[:50]))
    with pytest.raises(ValueError, match="an environment appears more than once"):
        sample("twice", [1, 0], [7, 7])


def test_the_interval_is_deterministic_and_the_seed_and_resamples_are_its_own():
    values = np.random.default_rng(0).random((2, 100))  # continuous values: another resampling moves the bounds
    a, b = sample("a", values[0]), sample("b", values[1])
    first = paired_bootstrap(a, b)
    assert paired_bootstrap(a, b) == first
    assert paired_bootstrap(a, b, seed=1) != first
    few = paired_bootstrap(a, b, resamples=200)
    assert few.estimate == first.estimate and few != first
    with pytest.raises(ValueError, match="resamples=0"):
        paired_bootstrap(a, b, resamples=0)


def test_ten_thousand_resamples_of_a_hundred_environments_take_milliseconds():
    a, b = sample("a", successes((0, 87))), sample("b", successes((0, 82)))
    paired_bootstrap(a, b)
    start = time.perf_counter()
    paired_bootstrap(a, b)
    assert time.perf_counter() - start < 0.25  # about 10 ms on a busy 2-core machine


def test_a_relative_gain_and_a_goal_are_decided_against_their_threshold():
    learned, base = sample("a", successes((0, 80))), sample("b", successes((0, 40)))
    relative = paired_bootstrap(learned, base, relative=True)
    assert relative.estimate == pytest.approx(1.0) and verdict(relative, "higher", boundary=0.3) == "holds"
    assert verdict(relative, "higher", boundary=1.0) == "a tie"
    assert verdict(bootstrap_mean(sample("all", np.ones(100))), "higher", boundary=0.99) == "holds"
    assert verdict(bootstrap_mean(sample("99", successes((0, 99)))), "higher", boundary=0.99) == "a tie"


def test_a_relative_gain_over_a_baseline_that_fails_in_some_resamples_is_infinite_there_not_undefined():
    """Two environments, the baseline succeeds in one: a quarter of the resamples have a baseline of 0."""
    interval = paired_bootstrap(sample("a", [1, 1], [1, 2]), sample("b", [1, 0], [1, 2]), relative=True)
    assert (interval.estimate, interval.low, interval.high) == (1.0, 0.0, np.inf)
    assert verdict(interval, "higher", boundary=0.3) == "a tie"


def test_several_parts_hold_only_if_each_holds():
    assert combine(["holds", "holds"]) == "holds"
    assert combine(["holds", "a tie"]) == "a tie"
    assert combine(["a tie", "does not hold", "holds"]) == "does not hold"


def test_average_is_per_environment_and_needs_the_same_environments():
    x, y = sample("x", successes((0, 50))), sample("y", successes((50, 100))[::-1], ENVS[::-1])
    assert np.all(average([x, y], "mean").values == 0.5)
    with pytest.raises(ValueError, match="not over the same test environments"):
        average([x, sample("z", np.ones(10), ENVS[:10])], "mean")


def test_read_sample_takes_a_metric_of_episodes_csv_by_env_seed(tmp_path):
    write_episodes(tmp_path / "episodes.csv", [_record(i, 50 + i, i % 2 == 0, 10 * i, 0.1 * i) for i in range(3)], "m")
    success, steps = read_sample(tmp_path / "episodes.csv", "success"), read_sample(tmp_path / "episodes.csv", "steps")
    assert list(success.envs) == [50, 51, 52] and list(success.values) == [1, 0, 1] and list(steps.values) == [0, 10, 20]
    with pytest.raises(ValueError, match="metric='n_switches': expected one of success, steps, distance_to_goal"):
        read_sample(tmp_path / "episodes.csv", "n_switches")


# -- the reports' claim lines, from sweep folders as the sweeps write them ------------------

def _record(index: int, seed: int, success: bool, steps: float, distance: float) -> EpisodeRecord:
    return EpisodeRecord(index, seed, bool(success), int(steps), float(distance), 0, "", "", 0.0, 0.0)


def _sweep(folder, arms: list[tuple[dict, dict]]) -> list[dict]:
    """A sweep folder (job folders with ``episodes.csv``, ``sweep_summary.json``) with one job per
    arm: its row's fields (method, uncertainty...), and its success in each environment, steps and
    distance (constants or arrays)."""
    rows = []
    for job, (fields, arm) in enumerate(arms):
        steps, distance = (np.broadcast_to(arm.get(k, default), (100,)) for k, default in (("steps", 100.0), ("distance", 0.1)))
        records = [_record(i, int(seed), s, st, d) for i, (seed, s, st, d) in enumerate(zip(ENVS, arm["success"], steps, distance))]
        (folder / str(job)).mkdir(parents=True)
        write_episodes(folder / str(job) / "episodes.csv", records, fields["method"])
        rows.append(summarize(records) | fields | {"job": str(job)})
    (folder / "sweep_summary.json").write_text(json.dumps({"rows": rows}))
    return sweep_rows(folder)


BOUNDS = r"\[[+-]\d+\.\d+, [+-]\d+\.\d+\]"
CI = rf"[+-]\d+\.\d+ {BOUNDS}"


def test_ablation_claims_carry_intervals_and_take_their_verdicts_from_them(tmp_path):
    """multi/progress's 0.87 against multi/fixed's 0.82 (5 gains net of 15 changed environments) is
    a tie, though its point estimate is higher; its distance, worse in every environment, does not hold."""
    rows = _sweep(tmp_path, [
        ({"method": "single/fixed/random"}, {"success": successes((0, 46))}),
        ({"method": "single/progress/random"}, {"success": successes((0, 70))}),
        ({"method": "multi/fixed/random"}, {"success": successes((0, 82))}),
        ({"method": "multi/progress/random"}, {"success": successes((0, 77), (82, 92)), "distance": 0.2}),
    ])
    lines = ablation_claims(rows)
    multi, progress, best, parts = lines[0], lines[1], lines[2], lines[3:]
    assert re.fullmatch(rf"- Multi beats single \(success\): fixed 0\.46 -> 0\.82, \+0\.36 {BOUNDS} \(holds\); "
                        rf"progress 0\.70 -> 0\.87, \+0\.17 {BOUNDS} \(holds\): \*\*holds\*\*\.", multi)
    assert re.fullmatch(r"- Progress beats fixed \(success\): single .* \(holds\); multi 0\.82 -> 0\.87, \+0\.05 \[-0\.\d\d, "
                        r"\+0\.\d\d\] \(a tie\): \*\*a tie\*\*\.", progress)
    assert best.endswith("**does not hold**.")
    assert len(parts) == 9 and all(re.search(rf", {CI} \((holds|does not hold|a tie)\)$", p) for p in parts)
    assert parts[3] == "  - distance to goal against single/fixed/random: 0.100 -> 0.200, +0.100 [+0.100, +0.100] (does not hold)"


def test_the_ablation_arms_are_found_whatever_their_selector(tmp_path):
    """An ablation run with a selector of one's own (``single/fixed/first_plan``...) gets the same claims."""
    rows = _sweep(tmp_path, [({"method": f"{arm}/first_plan"}, {"success": successes((0, 50 + 10 * i))})
                             for i, arm in enumerate(("single/fixed", "single/progress", "multi/fixed", "multi/progress"))])
    lines = ablation_claims(rows)
    assert lines[0].startswith("- Multi beats single (success): fixed 0.50 -> 0.70") and len(lines) == 3 + 9
    assert lines[3].startswith("  - success against single/fixed/first_plan: 0.50 -> 0.80")


def test_meta_and_image_claims_carry_intervals(tmp_path):
    at10 = {"RandNoProgress": successes((0, 40)), "RandProgress": successes((0, 45)), "LearnedF1": successes((0, 78)),
            "LearnedF2": successes((0, 80)), "LearnedF3": np.ones(100)}
    rows = _sweep(tmp_path, [({"method": m, "uncertainty": 0.1}, {"success": s}) for m, s in at10.items()])
    lines = meta_claims(rows, ["LearnedF1", "LearnedF2"], ["RandNoProgress", "RandProgress"], 0.1, AXIS)
    assert re.fullmatch(rf"- LearnedF2 beats RandNoProgress \(success\): at ±10 cm 0\.40 -> 0\.80, \+0\.40 {BOUNDS} \(holds\); "
                        rf"mean gain over 1 uncertainties {CI} \(holds\): \*\*holds\*\*\.", lines[1])
    forty = next(line for line in lines if "40% higher" in line)
    assert re.search(r"0\.40 -> 0\.80, \+100% \[\+\d+%, \+\d+%\]: \*\*holds\*\*\.$", forty)
    best = next(i for i, line in enumerate(lines) if line.startswith("- Best method"))
    assert lines[best] == "- Best method at ±10 cm: LearnedF3 (1.00), against each other method: **holds**."
    assert re.fullmatch(rf"  - LearnedF2: 0\.80 -> 1\.00, {CI} \(holds\)", lines[best + 4])
    f3 = image_claims(rows, "LearnedF3", "LearnedF2", {0.1: 0.99, 0.15: 0.95}, AXIS)
    assert re.fullmatch(rf"- LearnedF3 beats LearnedF2 at ±10 cm: 0\.80 -> 1\.00, {CI}: \*\*holds\*\*\.", f3[0])
    assert f3[1] == "- LearnedF3 reaches the goal 0.99 at ±10 cm: 1.00 [1.00, 1.00]: **holds**."


def test_the_best_method_claim_leaves_the_ceilings_out(tmp_path):
    """A ceiling reads the true world (paper.ceilings): the best *method* is never one."""
    at10 = {"Hindsight (ceiling)": np.ones(100), "RandProgress": successes((0, 45)), "LearnedF2": successes((0, 80))}
    rows = _sweep(tmp_path, [({"method": m, "uncertainty": 0.1}, {"success": s}) for m, s in at10.items()])
    lines = meta_claims(rows, ["LearnedF2"], ["RandProgress"], 0.1, AXIS, ceilings=["Hindsight (ceiling)"])
    best = [line for line in lines if line.startswith("- Best method")]
    assert len(best) == 1 and best[0].startswith("- Best method at ±10 cm: LearnedF2 (0.80), against each other method: "
                                                 "RandProgress: 0.45 -> 0.80")
    assert not any("Hindsight" in line for line in lines)


def test_transfer_claims_carry_intervals(tmp_path):
    sims = ("sapien", "mujoco", "pybullet")
    arms = [({"method": f"LearnedF2-{a}", "simulator": s}, {"success": successes((0, 90 if a == s else 85))}) for a in sims for s in sims]
    rows = _sweep(tmp_path, arms + [({"method": "RandProgress", "simulator": s}, {"success": successes((0, 50))}) for s in sims])
    cell = {(r["method"], r["simulator"]): r for r in rows}
    summary, gaps, against = transfer_claims(cell, list(sims), "LearnedF2", "F2", "RandProgress")
    assert re.fullmatch(rf"- Trained and tested in the same simulator, F2 succeeds 0\.90 on average; tested in another, 0\.85; "
                        rf"the same simulator is better: \+0\.05 {BOUNDS}: \*\*holds\*\*\.", summary[0])
    assert len(gaps) == 6 and all(re.fullmatch(rf"- In \w+, trained there beats trained in \w+: gap 0\.85 -> 0\.90, {CI}: "
                                               r"\*\*holds\*\*\.", g) for g in gaps)
    assert against[0] == "- In sapien, each LearnedF2 beats RandProgress: **holds**." and len(against) == 12
