"""Diverging tasks are caught, recorded with their step and shown apart; guards act."""

import math

import numpy as np
import pytest
from synthetic import task_table

from neuroarm.adaptation.scaling import InputScaling
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import NoLoad
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.recording.runner import run
from neuroarm.studies.common.stats import compare_phases
from neuroarm.studies.common.summary import summarize_runs
from neuroarm.studies.common.verdicts import DIVERGED
from neuroarm.studies.common.verdicts import diverged as _diverged
from neuroarm.task.loop import Adapter, ClosedLoop
from neuroarm.viz.curves import learning_curves

# learning rate 0.1 with 2 x 50 neurons diverges in the second training task (with the
# sct input map and the calibrated scaling; the third with tfww)
UNSTABLE = ["reading=spec", "learning_rate=0.1", "record.plots=false",
            "arm.input_scaling.mode=calibrate"]  # fmt: skip


class Torque:
    """A load adding a fixed torque [N m], to drive the arm into each failure."""

    name = "torque"

    def __init__(self, value: float) -> None:
        self.value = value

    def attach(self, arm: Arm) -> None:
        return None

    def torque(self, arm: Arm) -> np.ndarray:
        return np.full(arm.n_joints, self.value)


def reach_under(value: float, **loop_options):
    arm = Arm.load("jaco2")
    loop = ClosedLoop(arm, OSC(arm), Torque(value), **{"max_joint_speed": math.inf, **loop_options})
    return loop.reach(arm.ee_position + 0.1, 500, 0.001)


@pytest.mark.parametrize(
    ("torque", "options", "why"),
    [
        (np.nan, {}, "a non-finite torque"),
        (1e12, {}, "MuJoCo resetting a huge acceleration"),
        (5.0, {"max_joint_speed": 0.5}, "a joint faster than max_joint_speed"),
    ],
)
def test_each_kind_of_divergence_ends_the_task_at_its_step(torque, options, why):
    reach = reach_under(torque, **options)
    assert reach.diverged and not reach.reached, why
    assert 1 <= reach.steps < 500


def test_a_healthy_reach_does_not_diverge():
    reach = reach_under(0.0)
    assert not reach.diverged


def test_the_reach_error_is_numpys_norm_bit_for_bit():
    arm = Arm.load("jaco2")
    loop = ClosedLoop(arm, OSC(arm), NoLoad(), max_joint_speed=math.inf)
    target = arm.ee_position + np.array([0.1, -0.05, 0.02])
    for steps in (1, 7, 40):
        reach = loop.reach(target, steps, 1e-9)
        assert reach.steps == steps
        assert reach.final_error == float(np.linalg.norm(arm.ee_position - target))


def test_a_diverged_run_stops_and_keeps_every_task(tiny_config):
    run_dir = run(tiny_config(*UNSTABLE))
    tasks = load_tasks(run_dir)
    assert list(tasks.diverged) == [False, True]
    assert tasks.steps.iloc[-1] < 300, "the step it diverged at, not a timeout"
    meta = read_metadata(run_dir)
    assert meta["status"] == "diverged" and meta["n_diverged"] == 1
    assert run(tiny_config(*UNSTABLE)) == run_dir, "a diverged run is finished, not redone"


def test_reset_on_divergence_runs_every_task(tiny_config):
    tasks = load_tasks(run(tiny_config(*UNSTABLE, "divergence.on_divergence=reset")))
    assert len(tasks) == 5 and tasks.diverged.iloc[1]
    assert read_metadata(run(tiny_config(*UNSTABLE, "divergence.on_divergence=reset")))[
        "status"
    ] == ("complete")


def test_analysis_shows_diverged_tasks_apart_from_timeouts(tiny_config):
    run_dir = run(tiny_config(*UNSTABLE, "divergence.on_divergence=reset"))
    tasks = load_tasks(run_dir)
    comparison = compare_phases(tasks, n_resamples=99, seed=0)
    assert comparison.n_diverged == tasks.diverged.sum() >= 1
    assert comparison.n_train + comparison.n_test == len(tasks) - comparison.n_diverged
    verdict = _diverged(tasks)
    assert verdict.verdict == DIVERGED and "train task 1, step" in verdict.ci
    summary = summarize_runs(run_dir.parents[1])
    assert summary.diverged.sum() == tasks.diverged.sum()
    figure = learning_curves("t", [("run", tasks)], 2000)
    labels = figure.axes[0].get_legend_handles_labels()[1]
    assert "diverged (at its step)" in labels


def test_old_records_without_the_column_read_as_not_diverged(tmp_path):
    task_table([5], []).drop(columns="diverged").to_parquet(tmp_path / "tasks.parquet")
    assert list(load_tasks(tmp_path).diverged) == [False]


def test_training_signal_clip_bounds_what_the_network_learns_from():
    seen = []

    class Recorder:
        n_input = 10

        def step(self, x, training):
            seen.append(training.copy())
            return np.zeros(5)

    arm = Arm.load("jaco2")
    scaling = InputScaling(np.zeros(10), np.ones(10))
    adapter = Adapter(Recorder(), np.arange(5), scaling)
    loop = ClosedLoop(
        arm, OSC(arm), NoLoad(), adapter, max_joint_speed=math.inf, training_signal_clip=0.5
    )
    for _ in range(20):
        loop.step(arm.ee_position + 0.3)
    seen = np.array(seen)
    assert np.abs(seen).max() == pytest.approx(0.5), "the OSC's signal exceeds 0.5 here"
    assert np.abs(loop.controller.training_signal).max() > 0.5, "the OSC itself is not clipped"


def test_torque_limits_clamp_the_motors():
    arm = Arm.load("jaco2")
    limits = np.array([30.5, 30.5, 30.5, 6.8, 6.8, 6.8])
    arm.limit_torques(limits)
    arm.step(np.array([1e3, -1e3, 1e3, -1e3, 1e3, -1e3]))
    np.testing.assert_allclose(np.abs(arm.data.actuator_force), limits)


def test_the_training_signal_clip_guard_keeps_the_unstable_run_finite(tiny_config):
    tasks = load_tasks(run(tiny_config(*UNSTABLE, "guards.training_signal_clip=1.0")))
    assert len(tasks) == 5 and not tasks.diverged.any()
