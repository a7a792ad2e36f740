"""The distance law: reach distances, the fit, the held-out prediction, the records it names."""

import numpy as np
import pandas as pd
import pytest
from synthetic import stored_config

from neuroarm.studies.distance import measure


def test_reach_distances_are_from_the_previous_target():
    tasks = pd.DataFrame({"target_xyz": [[0, 0, 0], [3, 4, 0], [3, 4, 1]]})
    d = measure.reach_distances(tasks)
    assert np.isnan(d[0])
    np.testing.assert_allclose(d[1:], [5.0, 1.0])


def synthetic(a=40.0, b=2000.0, seeds=(0, 1, 2, 3)):
    """Tasks exactly on steps = a + b d, three runs a seed with different spacings."""
    rows = []
    for seed in seeds:
        for run, spacing in enumerate((0.2, 0.3, 0.4)):
            for d in spacing + np.linspace(-0.05, 0.05, 5):
                rows.append({"run_name": f"s{seed}r{run}", "seed": seed, "region": "mid",
                             "n_targets": 3, "experiment": "fig4_target_count",
                             "distance_m": d, "steps": a + b * d, "reached": True})  # fmt: skip
    return pd.DataFrame(rows)


def test_the_law_recovers_a_line_and_predicts_held_out_seeds_exactly():
    tasks = synthetic()
    law = measure.fit_law(tasks)
    assert law.intercept == pytest.approx(40.0) and law.slope == pytest.approx(2000.0)
    held = measure.held_out_predictions(tasks)
    np.testing.assert_allclose(held.predicted, held.test_mean)
    assert measure.r_squared(held.test_mean, held.predicted) == pytest.approx(1.0)
    assert measure.implied_spacing(law, 40.0 + 2000.0 * 0.35) == pytest.approx(0.35)


def test_r_squared_of_the_mean_is_zero():
    observed = np.array([1.0, 2.0, 3.0])
    assert measure.r_squared(observed, np.full(3, 2.0)) == pytest.approx(0.0)


def config(**changes):
    base = {
        "profile": "paper", "seed": 9, "learning_rate": 5e-5, "n_targets": 3,
        "task": {"name": "paper", "threshold": 0.02, "dwell_steps": 0},
        "adaptation": {"name": "network", "precision": 64, "input_map": "sct",
                       "n_ensembles": 5, "radius": None},
        "load": {"name": "extra_gravity", "factor": 4.0},
        "controller": {"kv": None, "vmax": 0.5},
        "arm": {"model": "jaco2", "targets": {"perturbation": 0.4, "min_separation": 0.1},
                "input_scaling": {"mode": "joint_range"}},
    }  # fmt: skip
    return stored_config(base, **changes)


@pytest.mark.parametrize(
    "experiment, changes, expected",
    [
        ("fig4_target_count", {}, "joint_range"),
        ("fig4_target_count", {"arm.input_scaling.mode": "calibrate"}, "calibrate"),
        ("fig4_target_count", {"seed": 10}, None),
        ("fig3_learning_rate", {"learning_rate": 1e-3}, "joint_range"),
        ("fig3_learning_rate", {"learning_rate": 1e-5}, None),
        ("fig5_training_variants", {"task.name": "test_only"}, None),
        ("fig4_target_count", {"task.dwell_steps": 50}, None),
        ("fig4_target_count", {"profile": "quick"}, None),
        (
            "fig4_target_count",
            {"arm.targets.perturbation": 0.25, "arm.targets.min_separation": 0.05},
            None,
        ),
        ("causes", {}, None),
    ],
)
def test_the_law_takes_the_records_the_rule_names(experiment, changes, expected):
    law = measure.law_reading(experiment, config(**changes))
    assert (None if law is None else law[0]) == expected


def test_a_record_enters_the_law_of_its_region():
    assert measure.law_reading("fig4_target_count", config()) == ("joint_range", "mid")


def test_travel_at_half_a_metre_a_second_in_millisecond_steps_is_2000_steps_a_metre():
    assert measure.travel_steps_per_metre(config()) == pytest.approx(1.0 / (0.5 * 0.001))
