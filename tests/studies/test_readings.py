"""The readings study's scoring and report, on synthetic run records with known verdicts."""

import json

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, analysis_settings
from omegaconf import OmegaConf
from synthetic import task_table

from neuroarm.config.validation import validate
from neuroarm.recording.build import run_dir_of
from neuroarm.recording.records import CONFIG_FILE, METADATA_FILE, TASKS_TABLE
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.reading_names import (
    SPEC_LEVELS,
    factor_levels,
    input_map_of,
    load_level,
    map_of_reading,
    reading_of,
    under_reading,
)
from neuroarm.studies.common.transitions import consecutive_distance
from neuroarm.studies.common.verdicts import NOT_RUN, REPRODUCED
from neuroarm.studies.readings.grouping import assign_studies
from neuroarm.studies.readings.measure import (
    Reading,
    collect_readings,
    is_measured,
    ranking,
    score,
    tie_break,
)
from neuroarm.studies.readings.report import write
from neuroarm.studies.registry import build

N_RESAMPLES = 999
FIT = [
    "fig5a_all_timeouts",
    "fig5b_test_timeouts",
    "fig5c_test_mean",
    "fig5d_train_mean",
    "fig5d_test_mean",
    "fig5d_p",
    "lr_1e-3_steps",
    "lr_1e-5_timeouts",
    "lr_5e-5_under_1000",
]
# condition -> (task name, learning rate)
CONDITIONS = {
    "fig5a_no_learning": ("no_learning", 5e-5),
    "fig5b_frozen_test": ("frozen_test", 5e-5),
    "fig5c_test_only": ("test_only", 5e-5),
    "fig3d_lr5e-5": ("paper", 5e-5),
    "fig3b_lr1e-5": ("paper", 1e-5),
    "fig3a_lr1e-3": ("paper", 1e-3),
}
# the hold-out's conditions -> (n_neurons, n_targets), all training then test at 5e-5
HOLDOUT = {"fig2_n2500": (2500, 3), "table1_t5": (5000, 5), "table1_t9": (5000, 9)}


def config(
    task: str, lr: float, seed: int, factor: float, perturbation: float, size=(5000, 3)
) -> dict:
    return {
        "learning_rate": lr,
        "seed": seed,
        "profile": "quick",
        "n_neurons": size[0],
        "n_targets": size[1],
        "load": {"name": "extra_gravity", "factor": factor},
        "arm": {
            "targets": {"perturbation": perturbation, "min_separation": 0.15},
            "input_scaling": {"mode": "joint_range", "calibration_load": "run"},
        },
        "controller": {"kv": None, "vmax": 0.5},
        "adaptation": {"n_ensembles": 5, "radius": None, "input_map": "sct"},
        "task": {
            "name": task,
            "threshold": 0.02,
            "max_steps": 2000,
            "train_phase": task != "test_only",
            "train_cycles": 5,
            "n_test_tasks": 50,
        },
    }


def write_reading(
    root, name, outcomes, *, factor=4.0, perturbation=0.6, seeds=(0, 1), stage="readings_screen"
):
    """Runs of one reading: ``outcomes[condition] = (train steps, test steps)``."""
    for condition, (train, test) in outcomes.items():
        task, lr = CONDITIONS.get(condition, ("paper", 5e-5))
        size = HOLDOUT.get(condition, (5000, 3))
        for seed in seeds:
            run_dir = root / stage / f"{name}_{condition}_s{seed}"
            run_dir.mkdir(parents=True)
            task_table(train, test).to_parquet(run_dir / TASKS_TABLE)
            cfg = config(task, lr, seed, factor, perturbation, size)
            (run_dir / CONFIG_FILE).write_text(OmegaConf.to_yaml(OmegaConf.create(cfg)))
            metadata = {
                "experiment_name": stage,
                "seed": seed,
                "profile": "quick",
                "status": "complete",
                "learning_rate": lr,
                "n_neurons": size[0],
                "n_targets": size[1],
                "task_name": task,
                "targets_xyz": [[0.3, 0.0, 0.5], [0.0, 0.3, 0.5], [0.3, 0.3, 0.5]],
            }
            (run_dir / METADATA_FILE).write_text(json.dumps(metadata))


def spread(mean: float, n: int) -> np.ndarray:
    half = (np.arange(n // 2) % 50) + 1.0
    return np.r_[mean - half, mean + half]


TIMEOUTS = np.full(50, 2000.0)
# every fit claim reproduced: the paper's numbers
PAPER_LIKE = {
    "fig5a_no_learning": (np.full(16, 2000.0), TIMEOUTS),
    "fig5b_frozen_test": (spread(600, 16), TIMEOUTS),
    "fig5c_test_only": (np.array([]), spread(559.529, 50)),
    "fig3d_lr5e-5": (spread(560.63, 16), spread(650.85, 50) + 0.0),
    "fig3b_lr1e-5": (np.full(16, 2000.0), np.r_[np.full(40, 2000.0), spread(900, 10)]),
    "fig3a_lr1e-3": (spread(1400, 16), spread(1400, 50)),
}
# the controller alone reaches everything, fast: the timeout claims fail
NO_TIMEOUTS = {
    **PAPER_LIKE,
    "fig5a_no_learning": (spread(700, 16), spread(700, 50)),
    "fig5b_frozen_test": (spread(700, 16), spread(700, 50)),
    "fig3b_lr1e-5": (spread(700, 16), spread(700, 50)),
}
# the scaling of the records made before joint_range became the default
CALIBRATED = "arm.input_scaling.mode=calibrate"


def test_known_verdicts_give_a_known_score_and_ranking(tmp_path):
    write_reading(tmp_path, "paper_like", PAPER_LIKE, factor=2.0)
    write_reading(tmp_path, "no_timeouts", NO_TIMEOUTS, factor=1.0)
    frame = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    assert list(frame.reading) == ["gravity x2 / spec", "gravity x1 / spec"]
    best, worst = frame.iloc[0], frame.iloc[1]
    assert best.score == 9 and best["claims measured"] == 9
    assert worst.score == 6, "the three timeout claims fail"
    assert worst["fig5a_all_timeouts: verdict"] != REPRODUCED
    assert best["seeds"] == 2 and best["fig5c_test_mean: seeds"].startswith("2/2 reproduced")
    assert best["tie-break"] < 0.01
    assert best["target distance [m]"] == pytest.approx((0.6 + 0.3 * np.sqrt(2)) / 3)


def test_ties_are_broken_by_the_distance_of_the_means(tmp_path):
    closer = {**PAPER_LIKE, "fig3a_lr1e-3": (spread(1420, 16), spread(1420, 50))}
    farther = {**PAPER_LIKE, "fig3a_lr1e-3": (spread(1550, 16), spread(1550, 50))}
    write_reading(tmp_path, "farther", farther, factor=3.0)
    write_reading(tmp_path, "closer", closer, factor=2.0)
    readings = collect_readings(tmp_path)
    for order in (readings, readings[::-1]):  # dropping the tie-break fails one of them
        frame = ranking(order, published(), FIT, n_resamples=N_RESAMPLES, seed=0)
        assert list(frame.score) == [9, 9]
        assert frame.reading.iloc[0] == "gravity x2 / spec"


def test_a_hold_out_claim_never_changes_the_choice(tmp_path):
    """Table 1 and Fig 2 runs beside the readings: the ranking is the same without them."""
    write_reading(tmp_path, "paper_like", PAPER_LIKE, factor=2.0)
    write_reading(tmp_path, "no_timeouts", NO_TIMEOUTS, factor=1.0)
    before = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    holdout = tmp_path / "fig4_target_count" / "t4"
    holdout.mkdir(parents=True)
    pd.DataFrame({"phase": ["test"], "steps": [757.0]}).to_parquet(holdout / TASKS_TABLE)
    (holdout / METADATA_FILE).write_text(json.dumps({"seed": 0, "status": "complete"}))
    after = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    pd.testing.assert_frame_equal(before, after)
    with pytest.raises(KeyError):
        ranking(collect_readings(tmp_path), published(), ["table1"], n_resamples=200, seed=0)


def test_the_report_and_its_figures_are_written(tmp_path):
    write_reading(tmp_path / "runs", "paper_like", PAPER_LIKE, factor=2.0)
    write_reading(tmp_path / "runs", "no_timeouts", NO_TIMEOUTS, factor=1.0)
    settings = analysis_settings(
        tmp_path / "results", tmp_path / "out", n_resamples=N_RESAMPLES,
        readings={"results_root": tmp_path / "runs", "fit": FIT},
    )  # fmt: skip
    names = {p.name for p in write(settings, tmp_path / "out")}
    assert names == {"readings.md", "readings.csv", "readings.png", "sensitivity.png"}
    report = (tmp_path / "out" / "readings.md").read_text()
    assert "fixed before any run of the study was read" in report
    assert "Chosen by the rule: **gravity x2 / spec**, score 9 of 9 claims" in report
    assert "| load (lines: geometry) |" in report


def test_consecutive_distance_closes_the_cycle():
    square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    assert consecutive_distance(square) == pytest.approx(1.0)


def test_a_readings_target_distance_is_its_fig3d_runs_alone(tmp_path):
    """The targets of write_reading's runs, (0.3, 0, 0.5), (0, 0.3, 0.5), (0.3, 0.3, 0.5):
    closed-cycle distances sqrt(0.18), 0.3 and 0.3, mean 0.34142. Fig 5 A's run is given
    targets 1 m apart; it must not enter."""
    outcomes = {k: PAPER_LIKE[k] for k in ("fig3d_lr5e-5", "fig5a_no_learning")}
    write_reading(tmp_path, "r", outcomes, seeds=(0,))
    other = tmp_path / "readings_screen" / "r_fig5a_no_learning_s0" / METADATA_FILE
    metadata = json.loads(other.read_text())
    metadata["targets_xyz"] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]
    other.write_text(json.dumps(metadata))
    (reading,) = collect_readings(tmp_path)
    assert reading.distances == [pytest.approx((np.sqrt(0.18) + 0.6) / 3)]


READINGS = [
    "spec", "kv10", "vmax1", "one_ensemble", "radius1", "fixed_scaling", "threshold5cm",
    "gravity4_mid", "gravity3_tight", "gravity4_mid_radius1", "best_fit",
]  # fmt: skip


@pytest.mark.parametrize("reading", READINGS)
def test_every_reading_composes_and_validates(compose_config, reading):
    cfg = compose_config(f"reading={reading}")
    validate(cfg)
    spec = compose_config("reading=spec")
    assert (cfg.run_name == spec.run_name) == (reading == "spec")
    if reading in ("best_fit", "gravity4_mid"):
        assert cfg == compose_config(), "best_fit (gravity x4 / mid) is the default"


@pytest.mark.parametrize(
    ("stage", "condition"),
    [("readings_confirm", "fig3d_lr5e-5"), ("readings_holdout", "table1_t9")],
)
@pytest.mark.parametrize("reading", ["spec", "best_fit"])
def test_the_committed_records_stay_reachable(compose_config, stage, condition, reading):
    """Changing the default reading keeps every committed run's digest (made, as every
    record of the readings study, with the tfww input map and the calibrated scaling)."""
    cfg = compose_config(
        f"+experiment={stage}", f"reading={reading}", f"+condition={condition}",
        f"results_root={ROOT / 'runs'}", "adaptation.input_map=tfww",
        "arm.input_scaling.mode=calibrate",
    )  # fmt: skip
    assert (run_dir_of(cfg) / TASKS_TABLE).exists(), run_dir_of(cfg)


def test_best_fit_is_the_chosen_reading_with_its_digests(compose_config):
    for condition in ("fig3d_lr5e-5", "fig5a_no_learning"):
        chosen = compose_config("reading=gravity4_mid", f"+condition={condition}")
        assert compose_config("reading=best_fit", f"+condition={condition}") == chosen


@pytest.mark.parametrize("condition", list(CONDITIONS))
def test_every_screen_point_composes_and_validates(compose_config, condition):
    cfg = compose_config(
        "+experiment=readings_screen", "load=extra_gravity_x2", "geometry=tight",
        f"+condition={condition}",
    )  # fmt: skip
    validate(cfg)
    task, lr = CONDITIONS[condition]
    assert (cfg.task.name, cfg.task.train_cycles, cfg.task.n_test_tasks) == (task, 5, 50)
    assert cfg.learning_rate == lr and cfg.load.factor == 2.0
    assert cfg.arm.targets.perturbation == 0.25


def test_a_stage_with_unmeasured_claims_chooses_nothing(tmp_path):
    partial = {k: PAPER_LIKE[k] for k in ("fig5a_no_learning", "fig3d_lr5e-5")}
    write_reading(tmp_path / "runs", "partial", partial, factor=2.0)
    settings = analysis_settings(
        tmp_path / "results", tmp_path / "out", n_resamples=N_RESAMPLES,
        readings={"results_root": tmp_path / "runs", "fit": FIT},
    )  # fmt: skip
    write(settings, tmp_path / "out")
    report = (tmp_path / "out" / "readings.md").read_text()
    assert "Not complete: the rule chooses once every reading has all 9" in report
    assert "Chosen by the rule" not in report


def holdout_outcomes(train5, test5, train9, test9, test2500) -> dict:
    return {
        "table1_t5": (train5, test5),
        "table1_t9": (train9, test9),
        "fig2_n2500": (spread(560.63, 16), test2500),
    }


# Table 1 at 5 and 9 targets as published, and 2500 neurons reaching 6 of 66 fewer tasks
PAPER_HOLDOUT = holdout_outcomes(
    spread(1390.44, 30), spread(1207.44, 50), spread(870.433, 54), spread(749.965, 50),
    np.r_[spread(650.85, 44), np.full(6, 2000.0)],
)  # fmt: skip
# every hold-out number missed: no speed-up, no deficit
FLAT_HOLDOUT = holdout_outcomes(
    spread(700, 30), spread(700, 50), spread(700, 54), spread(700, 50), spread(700, 50)
)


def holdout_report(tmp_path, spec_holdout: dict) -> str:
    runs = tmp_path / "runs"
    confirm = {"seeds": (0,), "stage": "readings_confirm"}
    write_reading(runs, "better", PAPER_LIKE, factor=2.0, **confirm)
    write_reading(runs, "spec", NO_TIMEOUTS, factor=4.0, **confirm)
    holdout = {"seeds": (0,), "stage": "readings_holdout"}
    write_reading(runs, "better", PAPER_HOLDOUT, factor=2.0, **holdout)
    write_reading(runs, "spec", spec_holdout, factor=4.0, **holdout)
    settings = analysis_settings(
        tmp_path / "results", tmp_path / "out", n_resamples=N_RESAMPLES,
        readings={"results_root": runs, "fit": FIT},
    )  # fmt: skip
    names = {p.name for p in write(settings, tmp_path / "out")}
    assert "readings_holdout.csv" in names
    return (tmp_path / "out" / "readings.md").read_text()


def test_hold_out_runs_join_their_reading_and_never_change_the_ranking(tmp_path):
    confirm = {"seeds": (0,), "stage": "readings_confirm"}
    write_reading(tmp_path, "better", PAPER_LIKE, factor=2.0, **confirm)
    write_reading(tmp_path, "spec", NO_TIMEOUTS, factor=4.0, **confirm)
    before = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    write_reading(
        tmp_path, "better", FLAT_HOLDOUT, factor=2.0, seeds=(0,), stage="readings_holdout"
    )
    readings = collect_readings(tmp_path)
    assert len(readings) == 2, "hold-out runs join the stage 3 reading of the same levels"
    joined = next(r for r in readings if r.name == "gravity x2 / spec")
    assert {"table1_t5", "table1_t9", "fig2_n2500", "fig3d_lr5e-5"} <= set(joined.conditions)
    after = ranking(readings, published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    pd.testing.assert_frame_equal(before, after)


def test_the_hold_out_decides_the_default_by_its_rule(tmp_path):
    report = holdout_report(tmp_path / "a", FLAT_HOLDOUT)
    assert "fixed before any hold-out run was made" in report
    assert "Hold-out score: gravity x2 / spec 13 of 13, gravity x4 / spec 2 of 13." in report
    assert "Default: gravity x2 / spec replaces the spec reading: fit set 9 against 6" in report
    assert "| Table 1, 9 targets: mean test [steps] | 749.965 | 750.0 [CI " in report


def test_a_hold_out_tie_is_not_worse(tmp_path):
    report = holdout_report(tmp_path, PAPER_HOLDOUT)
    # as good as the spec reading on the hold-out is "not worse": it replaces it
    assert "gravity x2 / spec 13 of 13, gravity x4 / spec 13 of 13" in report
    assert "replaces the spec reading" in report


def test_an_incomplete_hold_out_decides_nothing(tmp_path):
    missing = {k: FLAT_HOLDOUT[k] for k in ("table1_t5", "fig2_n2500")}
    report = holdout_report(tmp_path, missing)
    assert "(not complete: gravity x4 / spec)" in report
    assert "Default: not decided yet (the hold-out of" in report


@pytest.mark.reports
def test_comparison_names_the_reading_of_its_runs(compose_config, tmp_path):
    cfg = compose_config(
        "+experiment=fig3_learning_rate", "learning_rate=5e-5", "reading=spec", CALIBRATED
    )
    run_dir = tmp_path / "runs" / "fig3_learning_rate" / "one"
    run_dir.mkdir(parents=True)
    train, test = PAPER_LIKE["fig3d_lr5e-5"]
    rows = [
        {"phase": phase, "task": i, "cycle": 0 if phase == "train" else -1, "target": i % 3,
         "target_xyz": [0.0, 0.0, 0.5],
         "steps": float(s), "reached": True, "diverged": False, "final_error": 0.01,
         "wall_s": 0.1}
        for phase, steps in (("train", train), ("test", test)) for i, s in enumerate(steps)
    ]  # fmt: skip
    pd.DataFrame(rows).to_parquet(run_dir / TASKS_TABLE)
    (run_dir / CONFIG_FILE).write_text(OmegaConf.to_yaml(cfg, resolve=True))
    metadata = {"seed": 0, "profile": "paper", "status": "complete", "learning_rate": 5e-5,
                "n_neurons": 5000, "n_targets": 3, "task_name": "paper"}  # fmt: skip
    (run_dir / METADATA_FILE).write_text(json.dumps(metadata))
    build(
        analysis_settings(tmp_path / "runs", tmp_path / "out", n_resamples=200, outputs=["paper"])
    )
    report = (tmp_path / "out" / "comparison.md").read_text()
    assert "Runs under the reading(s): **gravity x4 / spec / scaling calibrate** (1 runs)" in report
    assert (
        "Input scaling of these runs: calibrate (fitted to a PD visit, then clipped), 1 runs "
        "(1 unmeasured)." in report
    )
    runs = (tmp_path / "out" / "comparison_runs.md").read_text()
    assert "reading gravity x4 / spec / scaling calibrate]" in runs


def test_the_load_sensitivity_counts_for_the_reading_of_its_other_factors(compose_config):
    """Its point_mass runs sit beside the reading's own load, so they count for the
    reading of everything but the load; a point_mass run of another figure does not."""
    best_fit, spec = under_reading("gravity x4 / mid"), under_reading("gravity x4 / spec")
    sensitivity = compose_config("+experiment=load_sensitivity", "load=point_mass")
    assert best_fit(sensitivity) and not spec(sensitivity)
    assert spec(compose_config("+experiment=load_sensitivity", "load=point_mass", "reading=spec"))
    assert best_fit(compose_config("+experiment=load_sensitivity"))
    assert not best_fit(compose_config("+experiment=fig3_learning_rate", "load=point_mass"))
    # under the calibrated scaling the same configs are another reading, named by it
    calibrated = under_reading("gravity x4 / mid / scaling calibrate")
    point_mass = compose_config("+experiment=load_sensitivity", "load=point_mass", CALIBRATED)
    assert calibrated(point_mass) and not best_fit(point_mass)
    assert not best_fit(compose_config("+experiment=load_sensitivity", CALIBRATED))


def test_an_unreadable_run_is_left_out_of_its_reading(tmp_path):
    """A stage run whose table is damaged is skipped (and named by a warning), the rest of
    its reading kept."""
    write_reading(tmp_path, "kept", PAPER_LIKE, factor=2.0)
    damaged = tmp_path / "readings_screen" / "kept_fig3d_lr5e-5_s1" / TASKS_TABLE
    damaged.write_bytes(damaged.read_bytes()[:50])
    [reading] = collect_readings(tmp_path)
    assert set(reading.conditions["fig3d_lr5e-5"].runs) == {0}
    assert set(reading.conditions["fig5a_no_learning"].runs) == {0, 1}


def test_the_score_counts_reproduced_verdicts_only():
    verdicts = ["reproduced", "direction only", "seeds disagree", "not reproduced",
                "partial: 2 of 3 runs", "not run yet", "diverged", "reproduced"]  # fmt: skip
    assert score(verdicts) == 2
    assert score([]) == 0


def test_a_direction_only_verdict_scores_nothing(tmp_path):
    # lr 0 with 40 of 66 tasks at 2000 steps (61%): "every task at 2000" is direction only
    some_timeouts = (np.r_[np.full(10, 2000.0), spread(700, 6)],
                     np.r_[np.full(30, 2000.0), spread(700, 20)])  # fmt: skip
    write_reading(tmp_path, "some", {**PAPER_LIKE, "fig5a_no_learning": some_timeouts})
    frame = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    row = frame.iloc[0]
    assert row["fig5a_all_timeouts: verdict"] == "direction only"
    assert row.score == 8 and row["claims measured"] == 9


@pytest.mark.parametrize(
    ("verdict", "measured"),
    [("reproduced", True), ("direction only", True), ("not reproduced", True),
     ("seeds disagree", True), ("diverged", True), ("not run yet", False),
     ("partial: 40 of 1060 tasks", False), ("partial: 1 of 2 runs", False)],
)  # fmt: skip
def test_a_verdict_counts_as_measured_only_on_all_its_data(verdict, measured):
    assert is_measured(verdict) is measured


def test_the_tie_break_known_answers():
    # (ln 1.1 + |ln 0.9|) / 2, worked by hand: (0.0953102 + 0.1053605) / 2
    assert tie_break([(110.0, 100.0), (90.0, 100.0)]) == pytest.approx(0.1003353, abs=1e-7)
    assert tie_break([(50.0, 100.0)]) == pytest.approx(np.log(2.0))
    assert tie_break([]) == float("inf")


def test_a_tie_goes_to_the_closer_mean_above_or_below(tmp_path):
    # lr 1e-3 published ~1400 steps: 1450 is closer (|ln| 0.035) than 1300 (|ln| 0.074),
    # though ln(1300 / 1400) is the smaller signed number
    above = {**PAPER_LIKE, "fig3a_lr1e-3": (spread(1450, 16), spread(1450, 50))}
    below = {**PAPER_LIKE, "fig3a_lr1e-3": (spread(1300, 16), spread(1300, 50))}
    write_reading(tmp_path, "above", above, factor=3.0)
    write_reading(tmp_path, "below", below, factor=2.0)
    frame = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
    assert list(frame.score) == [9, 9]
    assert frame.reading.iloc[0] == "gravity x3 / spec"


@pytest.mark.parametrize(
    ("adaptation", "expected"),
    [
        ({"name": "network", "input_map": "sct"}, "sct"),
        ({"name": "network", "input_map": "tfww"}, "tfww"),
        ({"name": "network"}, "tfww"),  # a record from before adaptation.input_map
        ({}, "tfww"),  # from before adaptation.name too: the network
        ({"input_map": "sct"}, "sct"),
        ({"name": "integral"}, "sct"),  # no network, no map: the spec's level
        ({"name": "none", "input_map": "tfww"}, "sct"),
    ],
)
def test_the_input_map_of_a_stored_config(adaptation, expected):
    assert input_map_of(OmegaConf.create({"adaptation": adaptation})) == expected


@pytest.mark.parametrize(
    ("load", "expected"),
    [
        ({"name": "extra_gravity", "factor": 4.0}, "gravity x4"),
        ({"name": "extra_gravity", "factor": 2.5}, "gravity x2.5"),
        ({"name": "point_mass", "mass_kg": 1.0}, "point mass 1 kg"),
        ({"name": "a_new_load"}, "a_new_load"),
    ],
)
def test_load_levels_by_hand(load, expected):
    assert load_level(OmegaConf.create({"load": load})) == expected


def test_levels_off_the_design_are_spelled_out(compose_config):
    cfg = compose_config(
        "arm.targets.perturbation=0.3", "arm.targets.min_separation=0.12",
        "controller.kv=10", "adaptation.radius=1.5",
    )  # fmt: skip
    levels = factor_levels(cfg)
    assert levels["geometry"] == "±0.3 rad, >= 0.12 m"
    assert levels["kv"] == 10.0 and levels["radius"] == 1.5
    assert factor_levels(compose_config())["kv"] == "sqrt(2 kp)"


def test_a_config_without_a_factors_key_is_not_recorded():
    cfg = OmegaConf.create({"load": {"name": "extra_gravity", "factor": 4.0}})
    assert reading_of(cfg) == "not recorded"


def test_a_collected_conditions_runs_name_their_condition_and_profile(tmp_path):
    """Each condition's runs carry the fit-set condition they are and the runs' profile,
    as ``collect_readings`` finds them in the stored configs."""
    write_reading(tmp_path, "paper_like", PAPER_LIKE, factor=2.0)
    (reading,) = collect_readings(tmp_path)
    assert set(reading.conditions) == set(PAPER_LIKE)
    for name, runs in reading.conditions.items():
        assert (runs.value, runs.profile) == (name, reading.profile) and reading.profile


def test_a_reading_without_runs_is_judged_not_run(tmp_path):
    # no condition has a run: no seeds (not an error), no target distance, nothing measured
    empty = Reading("gravity x2 / spec", {}, "readings_screen", "spec", {}, [])
    row = ranking([empty], published(), FIT, n_resamples=N_RESAMPLES, seed=0).iloc[0]
    assert row["seeds"] == 0
    assert np.isnan(row["target distance [m]"])
    assert row.score == 0 and row["claims measured"] == 0
    assert {row[f"{claim}: verdict"] for claim in FIT} == {NOT_RUN}
    assert row["tie-break"] == float("inf")


@pytest.mark.parametrize(
    ("name", "expected"),
    [("gravity x4 / mid / map tfww", "tfww"), ("gravity x4 / spec", "sct"),
     ("gravity x2 / map tfww / radius 1", "tfww"), ("gravity x4 / mapped", "sct")],
)  # fmt: skip
def test_a_readings_name_says_its_input_map(name, expected):
    assert map_of_reading(name) == expected


def test_an_adaptive_term_without_an_input_is_named_without_a_scaling(compose_config):
    """PD only and the integral term scale no input: their reading is the spec's whatever
    their config's (unused) scaling mode says."""
    for term in ("none", "integral"):
        for mode in ("calibrate", "joint_range"):
            cfg = compose_config(f"adaptation={term}", f"arm.input_scaling.mode={mode}")
            assert reading_of(cfg) == "gravity x4 / mid"
    network = compose_config("arm.input_scaling.mode=calibrate")
    assert reading_of(network) == "gravity x4 / mid / scaling calibrate"


def _ranked(*rows: tuple[str, str, dict]) -> pd.DataFrame:
    """A ranking frame by hand: (stage, reading name, levels changed from the spec)."""
    out = []
    for stage, name, changed in rows:
        levels = {"load": "gravity x4", "geometry": "mid", **SPEC_LEVELS, **changed}
        out.append({"reading": name, "stage": f"readings_{stage}", "profile": "quick", **levels})
    return pd.DataFrame(out)


def test_each_reading_joins_the_study_one_factor_from_its_cell():
    """Three studies' screen choices (their first screen rows) and stage-2 readings, by hand:
    the fixed scaling around the joint_range cell (tight) is one factor from that cell and
    two from the calibrate cell (mid), so it joins joint_range; kv 10 around the calibrate
    cell joins calibrate; a reading two factors from every cell keeps its own input."""
    jr, cal = {"geometry": "tight"}, {"scaling": "calibrate"}
    frame = _ranked(
        ("screen", "gravity x4 / tight", jr),
        ("screen", "gravity x4 / mid / scaling calibrate", cal),
        ("screen", "gravity x4 / mid / scaling calibrate / map tfww", {**cal, "map": "tfww"}),
        ("screen", "gravity x2 / mid / scaling calibrate", {**cal, "load": "gravity x2"}),
        ("ofat", "gravity x4 / tight / scaling fixed", {"geometry": "tight", "scaling": "fixed"}),
        ("ofat", "gravity x4 / mid / scaling fixed", {"scaling": "fixed"}),
        ("ofat", "gravity x4 / mid / kv 10.0 / scaling calibrate", {**cal, "kv": 10.0}),
        ("ofat", "gravity x4 / tight / dwell 50", {**jr, "dwell": 50}),
        ("ofat", "gravity x1 / spec / kv 10.0 / scaling calibrate",
         {**cal, "load": "gravity x1", "geometry": "spec", "kv": 10.0}),
        ("confirm", "gravity x4 / tight / scaling fixed", {"geometry": "tight",
                                                           "scaling": "fixed"}),
        ("confirm", "gravity x4 / spec", {"geometry": "spec"}),
    )  # fmt: skip
    assigned = assign_studies(frame)
    studies = list(zip(assigned["study map"], assigned["study scaling"], strict=True))
    assert studies == [
        ("sct", "joint_range"), ("sct", "calibrate"), ("tfww", "calibrate"), ("sct", "calibrate"),
        ("sct", "joint_range"), ("sct", "calibrate"), ("sct", "calibrate"),
        ("sct", "joint_range"), ("sct", "calibrate"),
        ("sct", "joint_range"), ("sct", "joint_range"),
    ]  # fmt: skip
    assert list(assigned.changed) == [
        "",
        "",
        "",
        "",
        "scaling fixed",
        "scaling fixed",
        "kv 10.0",
        "dwell 50",
        "",
        "",
        "",
    ]


def test_a_reading_one_factor_from_two_cells_keeps_its_own_input():
    """gravity x4 / mid / map tfww is one factor from the sct cell (the map) and one from
    the tfww cell (kv): neither study claims it, so it stays in its own input's."""
    frame = _ranked(
        ("screen", "gravity x4 / mid", {}),
        ("screen", "gravity x4 / mid / map tfww / kv 10.0", {"map": "tfww", "kv": 10.0}),
        ("ofat", "gravity x4 / mid / map tfww", {"map": "tfww"}),
    )
    assigned = assign_studies(frame)
    assert assigned.loc[2, "study map"] == "tfww" and assigned.loc[2, "changed"] == ""


def test_a_dwell_is_a_factor_of_the_reading(compose_config):
    assert factor_levels(compose_config())["dwell"] == 0
    dwell = compose_config("reading=dwell50")
    assert factor_levels(dwell)["dwell"] == 50
    assert reading_of(dwell).endswith(" / dwell 50")
    # a record made before the key existed has no dwell: the first step inside counted
    assert factor_levels(OmegaConf.create(
        {**OmegaConf.to_container(compose_config()), "task": {"threshold": 0.02}}
    ))["dwell"] == 0  # fmt: skip


def test_the_sensitivity_bars_stay_in_range_and_levels_are_points():
    """Three seeds at 0, 0, 30% timeouts: the t interval reaches below 0 and is cut there;
    three test means near the timeout reach past it and are cut at 2000 steps; the
    levels (categories) are markers, never joined by a line."""
    from neuroarm.studies.readings.figures import bounded_bar, sensitivity

    assert bounded_bar(10.0, 37.0, 0.0, 100.0) == (10.0, 37.0)  # 10 - 0 below, 47 - 10 above
    assert bounded_bar(98.0, 5.0, 0.0, 100.0) == (5.0, 2.0)
    rows = [
        {"study": "s", "factor": "load", "level": level, "group": "mid", "stage": "screen",
         "profile": "quick", "seed": seed, "timeouts_lr0": timeouts,
         "test_mean_lr5e-5": mean, "max_steps": 2000}
        for level, values in (("gravity x1", [(0, 1900), (0, 1990), (30, 2000)]),
                              ("gravity x4", [(100, 500), (100, 600), (100, 700)]))
        for seed, (timeouts, mean) in enumerate(values)
    ]  # fmt: skip
    fig = sensitivity(pd.DataFrame(rows), 650.0)
    timeouts_ax, steps_ax = fig.axes[:2]
    for ax, (low, high) in ((timeouts_ax, (0, 100)), (steps_ax, (1, 2000))):
        for container in ax.containers:
            (bars,) = container.lines[2]
            ends = np.concatenate([segment[:, 1] for segment in bars.get_segments()])
            assert ends.min() >= low and ends.max() <= high
            assert container.lines[0].get_linestyle() == "None"
    plt.close(fig)


def test_the_conditions_are_read_from_conf_condition():
    """Each condition as its conf/condition/ file composes it, against the study's rule
    (readings_rule.md's fit set and the hold-out's three), by hand."""
    from neuroarm.studies.readings.measure import conditions

    expected = {
        "fig5a_no_learning": ("no_learning", None, 5000, 3),
        "fig5b_frozen_test": ("frozen_test", 5e-5, 5000, 3),
        "fig5c_test_only": ("test_only", 5e-5, 5000, 3),
        "fig3d_lr5e-5": ("paper", 5e-5, 5000, 3),
        "fig3b_lr1e-5": ("paper", 1e-5, 5000, 3),
        "fig3a_lr1e-3": ("paper", 1e-3, 5000, 3),
        "fig2_n2500": ("paper", 5e-5, 2500, 3),
        "table1_t5": ("paper", 5e-5, 5000, 5),
        "table1_t9": ("paper", 5e-5, 5000, 9),
    }
    found = {n: (c.task, c.rate, c.n_neurons, c.n_targets) for n, c in conditions().items()}
    assert found == expected
    assert {p.stem for p in (ROOT / "conf" / "condition").glob("*.yaml")} == set(expected)
