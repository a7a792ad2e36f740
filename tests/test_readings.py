"""The readings study's scoring and report, on synthetic run records with known verdicts."""

import json

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from neuroarm.analysis.paper import AnalysisSettings
from neuroarm.analysis.readings import collect_readings, consecutive_distance, ranking
from neuroarm.analysis.readings_report import write
from neuroarm.analysis.study import published
from neuroarm.analysis.verdicts import REPRODUCED
from neuroarm.config.validation import validate
from neuroarm.runs.records import CONFIG_FILE, METADATA_FILE, TASKS_TABLE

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


def config(task: str, lr: float, seed: int, factor: float, perturbation: float) -> dict:
    return {
        "learning_rate": lr,
        "seed": seed,
        "profile": "quick",
        "n_targets": 3,
        "load": {"name": "extra_gravity", "factor": factor},
        "arm": {
            "targets": {"perturbation": perturbation, "min_separation": 0.15},
            "input_scaling": {"mode": "calibrate"},
        },
        "controller": {"kv": None, "vmax": 0.5},
        "adaptation": {"n_ensembles": 5, "radius": None},
        "task": {
            "name": task,
            "threshold": 0.02,
            "max_steps": 2000,
            "train_phase": task != "test_only",
            "train_cycles": 5,
            "n_test_tasks": 50,
        },
    }


def write_reading(root, name, outcomes, *, factor=4.0, perturbation=0.6, seeds=(0, 1)):
    """Runs of one reading: ``outcomes[condition] = (train steps, test steps)``."""
    for condition, (train, test) in outcomes.items():
        task, lr = CONDITIONS[condition]
        for seed in seeds:
            run_dir = root / "readings_screen" / f"{name}_{condition}_s{seed}"
            run_dir.mkdir(parents=True)
            rows = [
                {"phase": phase, "task": i, "cycle": 0, "target": i % 3,
                 "target_xyz": [0.0, 0.0, 0.5], "steps": float(s), "reached": bool(s < 2000),
                 "diverged": False, "final_error": 0.01, "wall_s": 0.1}
                for phase, steps in (("train", train), ("test", test))
                for i, s in enumerate(steps)
            ]  # fmt: skip
            pd.DataFrame(rows).to_parquet(run_dir / TASKS_TABLE)
            cfg = config(task, lr, seed, factor, perturbation)
            (run_dir / CONFIG_FILE).write_text(OmegaConf.to_yaml(OmegaConf.create(cfg)))
            metadata = {
                "experiment_name": "readings_screen",
                "seed": seed,
                "profile": "quick",
                "status": "complete",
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
    frame = ranking(collect_readings(tmp_path), published(), FIT, n_resamples=N_RESAMPLES, seed=0)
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
    settings = AnalysisSettings(
        tmp_path / "results", tmp_path / "out", n_resamples=N_RESAMPLES,
        readings_root=tmp_path / "runs", readings_fit=tuple(FIT),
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


READINGS = [
    "spec", "kv10", "vmax1", "one_ensemble", "radius1", "fixed_scaling", "threshold5cm",
    "gravity4_mid", "gravity3_tight", "gravity4_mid_radius1",
]  # fmt: skip


@pytest.mark.parametrize("reading", READINGS)
def test_every_reading_composes_and_validates(compose_config, reading):
    cfg = compose_config(f"reading={reading}")
    validate(cfg)
    default = compose_config()
    if reading == "spec":
        assert cfg.run_name == default.run_name, "the spec reading keeps every digest"
    else:
        assert cfg.run_name != default.run_name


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
    settings = AnalysisSettings(
        tmp_path / "results", tmp_path / "out", n_resamples=N_RESAMPLES,
        readings_root=tmp_path / "runs", readings_fit=tuple(FIT),
    )  # fmt: skip
    write(settings, tmp_path / "out")
    report = (tmp_path / "out" / "readings.md").read_text()
    assert "Not complete: the rule chooses once every reading has all 9" in report
    assert "Chosen by the rule" not in report
