"""The target-set study's models and criterion on a synthetic study whose answer is known:
one feature drives the outcome, the others are noise."""

import numpy as np
import pandas as pd
import pytest

from neuroarm.studies.target_sets.features import FEATURES
from neuroarm.studies.target_sets.measure import (
    N_SETS,
    all_in,
    effects,
    halves,
    held_out_scores,
    matters,
)


@pytest.fixture(scope="module")
def study():
    rng = np.random.default_rng(5)
    frame = pd.DataFrame(rng.normal(size=(N_SETS, len(FEATURES))), columns=list(FEATURES))
    frame.insert(0, "target_seed", np.arange(N_SETS))
    frame["test_mean"] = 800 + 200 * frame.cycle_distance + rng.normal(0, 40, N_SETS)
    frame["late_mean"] = 700 + rng.normal(0, 40, N_SETS)  # nothing drives it
    frame["paper_speedup"] = rng.normal(0, 5, N_SETS)
    frame["matched_speedup"] = rng.normal(0, 5, N_SETS)
    return frame


def test_the_split_is_the_rules_fixed_half(study):
    fit, judge = halves(study)
    order = np.random.default_rng(2026).permutation(N_SETS)
    assert set(fit.target_seed) == set(order[:75]) and set(judge.target_seed) == set(order[75:])


def test_only_the_driving_feature_matters(study):
    scores = held_out_scores(study, permutations={"linear": 200, "forest": 20})
    linear = {s.outcome: s for s in scores if s.model == "linear"}
    assert linear["test_mean"].r2 > 0.8 and linear["test_mean"].p < 0.01
    assert linear["late_mean"].p > 0.05
    chosen = matters(scores, effects(study))
    assert chosen["test_mean"] == ["cycle_distance"]
    assert chosen["late_mean"] == []


def test_the_effects_are_standardized_coefficients_with_holm(study):
    rows = effects(study)
    mine = rows[(rows.outcome == "test_mean")].set_index("feature")
    sd = study.cycle_distance.std(ddof=0)
    assert mine.loc["cycle_distance", "coefficient"] == pytest.approx(200 * sd, rel=0.1)
    assert (mine["p (Holm)"] >= mine["p"]).all()


@pytest.mark.parametrize(
    ("complete", "diverged", "expected"),
    [(150, 0, True), (149, 0, False), (148, 2, True), (147, 2, False), (0, 0, False)],
)
def test_the_study_judges_once_every_run_has_finished_diverged_ones_included(
    complete, diverged, expected
):
    frame = pd.DataFrame({"target_seed": range(complete)})
    assert all_in(frame, [f"run {i}" for i in range(diverged)]) is expected


def test_the_sweep_runs_the_rules_150_target_sets(sweep_overrides, compose_config):
    """Each run as target_sets_rule.md's "Runs" paragraph defines it, read key by key: the
    150 points differ in the target seed alone, so the first and the last point composed
    stand for every one."""
    points = sweep_overrides("+experiment=target_sets")
    seeds = [[o for o in point if o.startswith("task.target_seed=")] for point in points]
    assert sorted(int(s.split("=")[1]) for (s,) in seeds) == list(range(150))
    rest = {tuple(o for o in point if not o.startswith("task.target_seed=")) for point in points}
    assert len(rest) == 1
    configs = [compose_config(*points[0]), compose_config(*points[-1])]
    designs = {
        (
            int(cfg.seed), int(cfg.n_targets), cfg.load.name, float(cfg.load.factor),
            float(cfg.arm.targets.perturbation), float(cfg.arm.targets.min_separation),
            int(cfg.n_neurons), int(cfg.adaptation.n_ensembles), float(cfg.learning_rate),
            cfg.adaptation.input_map, int(cfg.adaptation.precision), bool(cfg.task.train_phase),
            int(cfg.task.train_cycles), cfg.task.train_order, cfg.task.test_targets,
            int(cfg.task.n_test_tasks),
        )
        for cfg in configs
    }  # fmt: skip
    assert designs == {
        (0, 5, "extra_gravity", 4.0, 0.4, 0.1, 5000, 5, 5e-5, "sct", 32, True, 20, "cyclic",
         None, 200)
    }  # fmt: skip


def test_the_readme_sentence_per_outcome():
    """Each feature that matters with its effect and CI, from the effects table by name
    (not by row order); none that matters said as such; both models' scores."""
    from neuroarm.studies.target_sets.blocks import target_set_sentence

    effects = pd.DataFrame(
        {"outcome": ["test_mean", "test_mean", "test_mean", "late_mean"],
         "feature": ["spread", "cycle_distance", "height_range", "cycle_distance"],
         "coefficient": [-3.0, 25.04, -12.0, 99.0], "low": [-9.0, 10.0, -20.0, 50.0],
         "high": [3.0, 40.0, -4.0, 150.0]}
    )  # fmt: skip
    row = pd.Series({"outcome": "test_mean", "held_out_r2": 0.214, "baseline_p": 0.0009,
                     "forest_r2": -0.05, "forest_p": 0.61,
                     "matters": "cycle_distance, height_range"})  # fmt: skip
    assert target_set_sentence(row, effects, "on input A") == (
        "- Target sets, on input A, test mean [steps]: held-out R^2 0.21 (linear, "
        "permutation p 0.001), "
        "-0.05 (forest, p 0.610); by the rule, what matters (per sd of the feature): "
        "cycle_distance +25.0 [+10.0, +40.0]; height_range -12.0 [-20.0, -4.0]."
    )
    nothing = row.copy()
    nothing["outcome"], nothing["matters"] = "late_mean", "nothing measured was shown to matter"
    assert target_set_sentence(nothing, effects, "on input A").endswith(
        "late-training mean [steps]: held-out R^2 0.21 (linear, permutation p 0.001), -0.05 "
        "(forest, p 0.610); by the rule, no measured feature was shown to matter."
    )


def _summary(rows):
    columns = ["outcome", "held_out_r2", "baseline_p", "forest_r2", "forest_p", "matters"]
    return pd.DataFrame(rows, columns=columns)


def test_the_readme_lead_sentence_worked_by_hand():
    """Predicted out of sample: held-out R^2 above 0 and permutation p below 0.05 (R^2
    0.73 and 0.52); not: R^2 -0.01 (p 0.017) and -0.29; the features kept for the
    predicted outcomes, each once in their order; then the pre-training verdicts."""
    from neuroarm.studies.target_sets.blocks import in_short

    summary = _summary([
        ("test_mean", 0.731, 0.001, 0.6, 0.01, "a, b"),
        ("late_mean", 0.52, 0.001, 0.5, 0.01, "c, b"),
        ("paper_speedup", -0.01, 0.017, -0.1, 0.07, "a"),
        ("matched_speedup", -0.29, 0.8, -0.2, 0.9, "nothing measured was shown to matter"),
    ])  # fmt: skip
    none = pd.DataFrame({"outcome": ["test_mean"] * 2, "strategy": ["random", "double"],
                         "verdict": ["no difference detected"] * 2})  # fmt: skip
    assert in_short(summary, none, "on input A") == (
        "- In short, on input A: the test mean and late-training mean are predicted out of "
        "sample by a "
        "set's features (held-out R^2 0.73 and 0.52), the rule keeping a, b and c; the "
        "paper-style speed-up and matched speed-up are not (held-out R^2 -0.01 and -0.29). "
        "No pre-training strategy differs from cyclic training on either outcome."
    )
    helps = none.assign(verdict=["helps", "no difference detected"], seeds=10, low=-70.0,
                        high=-10.0, **{"mean difference": -40.04})  # fmt: skip
    assert in_short(summary, helps, "on input A").endswith(
        " Against cyclic training: random helps (test mean [steps] -40.0 [-70.0, -10.0], 10 "
        "seeds); the others show no difference."
    )
    one_machine = none.assign(machines="AMD EPYC (x86-64-v3)")
    assert in_short(summary, one_machine, "on input A").endswith(
        "on either outcome. Every pre-training run was made on one machine (AMD EPYC (x86-64-v3))."
    )
    two = none.assign(machines="AMD EPYC | Intel Xeon")
    assert in_short(summary, two, "on input A").endswith("on either outcome.")
    nothing_kept = summary.assign(matters="nothing measured was shown to matter")
    assert (
        "(held-out R^2 0.73 and 0.52), though by the rule no measured feature was shown to "
        "matter; the paper-style"
    ) in in_short(nothing_kept, none, "on input A")
    assert in_short(summary, none.assign(verdict="not judged yet"), "on input A").endswith(
        "Pre-training: not judged yet."
    )


@pytest.mark.parametrize(
    ("r2", "p", "predicted"),
    [(0.0, 0.01, False), (0.001, 0.01, True), (0.3, 0.049, True), (0.3, 0.05, False)],
)
def test_predicted_out_of_sample_at_its_thresholds(r2, p, predicted):
    from neuroarm.studies.target_sets.blocks import in_short

    text = in_short(_summary([("test_mean", r2, p, 0.0, 1.0, "a")]), pd.DataFrame(), "on A")
    assert text.startswith("- In short, on A: the test mean is predicted") == predicted
    assert ("the test mean is not" in text) == (not predicted)


def test_a_kept_feature_without_out_of_sample_skill_is_flagged():
    from neuroarm.studies.target_sets.blocks import target_set_sentence

    effects = pd.DataFrame({"outcome": ["paper_speedup"], "feature": ["a"],
                            "coefficient": [4.5], "low": [2.1], "high": [7.0]})  # fmt: skip
    row = pd.Series({"outcome": "paper_speedup", "held_out_r2": 0.0, "baseline_p": 0.017,
                     "forest_r2": -0.09, "forest_p": 0.07, "matters": "a"})  # fmt: skip
    assert target_set_sentence(row, effects, "on A").endswith(
        "a +4.5 [+2.1, +7.0]; its held-out R^2 is not above 0 (the model predicts the judging "
        "half no better than its mean): the rule keeps these by the permutation baseline alone."
    )
    assert "not above 0" not in target_set_sentence(
        row.copy().replace({0.0: 0.01}), effects, "on A"
    )


def test_each_input_is_judged_on_its_own_runs_and_said_apart(tmp_path):
    """The README block has lines per input, the default first even before its runs, and
    reads each input's rows only: a summary row of the calibrated input never enters the
    default input's lines; an earlier input gets its one-line summary."""
    from neuroarm.studies.target_sets.blocks import follow_on

    figures = tmp_path / "paper_figures"
    figures.mkdir()
    summary = _summary(
        [("test_mean", 0.731, 0.001, 0.6, 0.01, "nothing measured was shown to matter")]
    )
    summary.assign(scaling="calibrate").to_csv(figures / "target_sets_summary.csv", index=False)
    pd.DataFrame(columns=["outcome", "feature", "scaling"]).to_csv(
        figures / "target_sets_effects.csv", index=False
    )
    lines = follow_on(tmp_path).splitlines()
    assert lines[0] == (
        "- Target sets and pre-training, on the default input (joint_range): not judged yet "
        "(each study judges once all its runs are in)."
    )
    assert lines[1].startswith(
        "- In short, on the calibrated, clipped input (earlier records): the test mean is "
        "predicted out of sample by a set's features (held-out R^2 0.73)"
    )
    assert len(lines) == 2
    summary.assign(scaling="joint_range").to_csv(figures / "target_sets_summary.csv", index=False)
    lines = follow_on(tmp_path).splitlines()
    assert lines[0].startswith("- In short, on the default input (joint_range): the test mean")
    assert lines[1] == "- Pre-training, on the default input (joint_range): not run yet."
    assert len(lines) == 2  # no feature matters: the summary says so, no outcome line
    summary.assign(scaling="joint_range", matters="a").to_csv(
        figures / "target_sets_summary.csv", index=False
    )
    pd.DataFrame({"outcome": ["test_mean"], "feature": ["a"], "coefficient": [30.0],
                  "low": [10.0], "high": [50.0], "scaling": ["joint_range"]}).to_csv(
        figures / "target_sets_effects.csv", index=False)  # fmt: skip
    lines = follow_on(tmp_path).splitlines()
    assert lines[1].startswith("- Target sets, on the default input (joint_range), test mean")
    assert len(lines) == 3


def test_an_input_no_report_names_is_refused():
    from neuroarm.studies.common.inputs import reported_scalings

    assert reported_scalings(pd.Series([], dtype=str)) == ["joint_range"]
    assert reported_scalings(pd.Series(["calibrate"])) == ["joint_range", "calibrate"]
    with pytest.raises(ValueError, match="records on an input no report names: fixed"):
        reported_scalings(pd.Series(["fixed", "calibrate"]))


def test_a_panel_says_which_part_of_the_rule_its_feature_fails():
    """The variance inflation factor against 1 / (1 - R^2) by numpy's least squares, and
    the three titles: kept, nothing beats chance, or shared with the other features."""
    from neuroarm.studies.target_sets.features import FEATURES
    from neuroarm.studies.target_sets.report import inflation, shown_feature

    rng = np.random.default_rng(0)
    frame = pd.DataFrame(rng.normal(size=(200, len(FEATURES))), columns=list(FEATURES))
    first, second = FEATURES[:2]
    frame[second] = frame[first] + 0.1 * rng.normal(size=200)
    others = np.column_stack([np.ones(200), frame.drop(columns=second).to_numpy()])
    fit, *_ = np.linalg.lstsq(others, frame[second].to_numpy(), rcond=None)
    residual = frame[second].to_numpy() - others @ fit
    r2 = 1 - residual.var() / frame[second].var(ddof=0)
    assert inflation(frame, second) == pytest.approx(1 / (1 - r2), rel=1e-9)
    assert inflation(frame, FEATURES[4]) < 1.2  # independent of the rest
    effects = pd.DataFrame({"feature": [first, second], "coefficient": [0.4, -0.9],
                            "p (Holm)": [1.0, 0.31]})  # fmt: skip
    assert shown_feature(effects, [first], frame, 0.001) == (first, f"kept by the rule: {first}")
    feature, why = shown_feature(effects, [], frame, 0.2)
    assert feature == second and "no better than chance (permutation p = 0.2)" in why
    feature, why = shown_feature(effects, [], frame, 0.001)
    assert "Holm p = 0.31" in why and f"(VIF {inflation(frame, second):.0f})" in why
