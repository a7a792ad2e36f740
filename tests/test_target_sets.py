"""The target-set study's models and criterion on a synthetic study whose answer is known:
one feature drives the outcome, the others are noise."""

import numpy as np
import pandas as pd
import pytest

from neuroarm.analysis.target_features import FEATURES
from neuroarm.analysis.target_sets import (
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


def test_the_sweep_runs_the_rules_150_target_sets(sweep_configs):
    """Each run as target_sets_rule.md's "Runs" paragraph defines it, read key by key."""
    configs = sweep_configs("+experiment=target_sets")
    assert sorted(int(cfg.task.target_seed) for cfg in configs) == list(range(150))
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
    from neuroarm.analysis.follow_on_blocks import target_set_sentence

    effects = pd.DataFrame(
        {"outcome": ["test_mean", "test_mean", "test_mean", "late_mean"],
         "feature": ["spread", "cycle_distance", "height_range", "cycle_distance"],
         "coefficient": [-3.0, 25.04, -12.0, 99.0], "low": [-9.0, 10.0, -20.0, 50.0],
         "high": [3.0, 40.0, -4.0, 150.0]}
    )  # fmt: skip
    row = pd.Series({"outcome": "test_mean", "held_out_r2": 0.214, "baseline_p": 0.0009,
                     "forest_r2": -0.05, "forest_p": 0.61,
                     "matters": "cycle_distance, height_range"})  # fmt: skip
    assert target_set_sentence(row, effects) == (
        "- Target sets, test mean [steps]: held-out R^2 0.21 (linear, permutation p 0.001), "
        "-0.05 (forest, p 0.610); by the rule, what matters (per sd of the feature): "
        "cycle_distance +25.0 [+10.0, +40.0]; height_range -12.0 [-20.0, -4.0]."
    )
    nothing = row.copy()
    nothing["outcome"], nothing["matters"] = "late_mean", "nothing measured"
    assert target_set_sentence(nothing, effects).endswith(
        "late-training mean [steps]: held-out R^2 0.21 (linear, permutation p 0.001), -0.05 "
        "(forest, p 0.610); by the rule, no measured feature was shown to matter."
    )
