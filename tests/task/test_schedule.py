"""Targets and the task schedule of REPRODUCTION.md §6."""

import itertools
import math

import numpy as np
import pytest

from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import NoLoad
from neuroarm.task.loop import ClosedLoop
from neuroarm.task.schedule import TEST, TRAIN, schedule
from neuroarm.task.targets import TargetRegion, sample_targets

# the spec's region (the-paper.md): +-0.6 rad, as a hand-made region states it whole
SPEC = {"perturbation": 0.6, "limit_margin": 0.2, "z_min": 0.25, "radius_min": 0.25,
        "min_separation": 0.15, "max_draws": 100_000, "box_half_width": None}  # fmt: skip
JACO2_REGION = TargetRegion(perturbed_joints=(0, 1, 2, 3, 4), **SPEC)


def test_targets_satisfy_every_rule_of_the_region():
    arm = Arm.load("jaco2")
    targets = sample_targets(arm, 9, JACO2_REGION, np.random.default_rng(0))
    assert targets.shape == (9, 3)
    assert np.all(targets[:, 2] > 0.25)
    assert np.all(np.hypot(targets[:, 0], targets[:, 1]) > 0.25)
    assert np.all(np.linalg.norm(np.diff(targets, axis=0), axis=1) >= 0.15)


def test_targets_depend_only_on_the_seed():
    arm = Arm.load("jaco2")
    a = sample_targets(arm, 4, JACO2_REGION, np.random.default_rng(3))
    b = sample_targets(arm, 4, JACO2_REGION, np.random.default_rng(3))
    c = sample_targets(arm, 4, JACO2_REGION, np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_an_impossible_region_says_so():
    region = TargetRegion(perturbed_joints=(0,), **{**SPEC, "z_min": 10.0, "max_draws": 50})
    with pytest.raises(RuntimeError, match="found only 0 of 2 targets in 50 draws"):
        sample_targets(Arm.load("jaco2"), 2, region, np.random.default_rng(0))


def test_schedule_is_training_cycles_then_test_tasks_without_repeats():
    tasks = schedule(3, train_cycles=2, n_test_tasks=500, rng=np.random.default_rng(0))
    train = [t for t in tasks if t.phase == TRAIN]
    test = [t for t in tasks if t.phase == TEST]
    assert [t.target for t in train] == [0, 1, 2, 0, 1, 2]
    assert [t.cycle for t in train] == [0, 0, 0, 1, 1, 1]
    assert [t.task for t in train] == list(range(6))
    assert [t.task for t in test] == list(range(500))
    sequence = [t.target for t in tasks]
    assert all(a != b for a, b in itertools.pairwise(sequence[5:]))
    counts = np.bincount([t.target for t in test], minlength=3)
    assert np.all(counts > 120), "test targets are drawn from all training targets"


def test_schedule_without_training_is_test_only():
    tasks = schedule(3, train_cycles=0, n_test_tasks=4, rng=np.random.default_rng(0))
    assert [t.phase for t in tasks] == [TEST] * 4


def test_a_test_phase_needs_two_targets():
    with pytest.raises(ValueError, match="a test phase needs >= 2 targets"):
        schedule(1, train_cycles=1, n_test_tasks=1, rng=np.random.default_rng(0))


def test_random_order_training_keeps_the_count_and_never_repeats_the_current_target():
    from neuroarm.task.schedule import RANDOM

    tasks = schedule(4, 5, 10, np.random.default_rng(0), train_order=RANDOM)
    train = [t for t in tasks if t.phase == "train"]
    assert len(train) == 20 and [t.cycle for t in train] == [i // 4 for i in range(20)]
    targets = [t.target for t in tasks]
    assert all(a != b for a, b in itertools.pairwise(targets))
    assert set(t.target for t in train) == {0, 1, 2, 3}
    cyclic = [t.target for t in schedule(4, 5, 0, np.random.default_rng(0)) if t.phase == "train"]
    assert [t.target for t in train] != cyclic


def test_the_test_phase_can_visit_the_first_targets_only():
    tasks = schedule(6, 2, 200, np.random.default_rng(1), test_targets=3)
    assert {t.target for t in tasks if t.phase == "train"} == set(range(6))
    assert {t.target for t in tasks if t.phase == "test"} == {0, 1, 2}


def test_the_cyclic_default_is_the_schedule_it_always_was():
    """The test draws of the default are those of the earlier schedule, computed here by
    its own recipe: from the last training target, uniformly among the others."""
    rng = np.random.default_rng(7)
    expected, current = [], 2
    for _ in range(30):
        current = int(rng.choice([t for t in range(3) if t != current]))
        expected.append(current)
    got = [t.target for t in schedule(3, 4, 30, np.random.default_rng(7)) if t.phase == "test"]
    assert got == expected


def test_the_first_targets_of_a_larger_draw_are_the_smaller_draw(tiny_config):
    from neuroarm.config.arm_checks import checked_arm

    three = checked_arm(tiny_config("n_targets=3")).targets
    six = checked_arm(tiny_config("n_targets=6")).targets
    np.testing.assert_array_equal(six[:3], three)


def test_a_dwell_counts_the_reach_only_after_that_many_consecutive_steps_inside():
    """With a dwell the reach is the step that completes the consecutive steps within the
    threshold; leaving the threshold starts the count again (the observer kicks the arm
    back to its start 20 steps after it first enters); 0 and 1 are the first step."""

    def reach(dwell, kick=False):
        arm = Arm.load("twolink")
        arm.reset()
        loop = ClosedLoop(arm, OSC(arm), NoLoad(), max_joint_speed=math.inf)
        target = arm.ee_position + np.array([0.05, 0.0, 0.0])
        errors = []

        def observe(state):
            if kick and len(errors) > 20 and errors[-20] < 0.02 and not observe.kicked:
                state.set_state(state.home_q, np.zeros(state.n_joints))
                observe.kicked = True
            errors.append(float(np.linalg.norm(state.ee_position - target)))

        observe.kicked = False
        return loop.reach(target, 3000, 0.02, observe, dwell), np.array(errors)

    first, errors = reach(0)
    assert first.reached and first.steps == int(np.argmax(errors < 0.02)) + 1
    assert reach(1)[0].steps == first.steps
    for kick in (False, True):
        dwelled, errors = reach(50, kick)
        # by hand: the first step that ends a run of 50 consecutive steps inside
        runs = np.convolve(errors < 0.02, np.ones(50, dtype=int), mode="valid")
        assert dwelled.reached and dwelled.steps == int(np.argmax(runs == 50)) + 50
        assert dwelled.steps >= first.steps + 49 + (40 if kick else 0)


def test_a_box_keeps_every_target_within_its_half_width_of_the_start():
    arm = Arm.load("jaco2")
    region = TargetRegion(
        perturbed_joints=(0, 1, 2, 3, 4), **{**SPEC, "perturbation": 1.0, "box_half_width": 0.2}
    )
    targets = sample_targets(arm, 9, region, np.random.default_rng(0))
    start = arm.forward_kinematics(arm.home_q)
    assert np.all(np.abs(targets - start) <= 0.2)
    wide = TargetRegion(perturbed_joints=(0, 1, 2, 3, 4), **{**SPEC, "perturbation": 1.0})
    unboxed = sample_targets(arm, 9, wide, np.random.default_rng(0))
    assert np.any(np.abs(unboxed - start) > 0.2)  # the box, not the perturbation, bounds it
