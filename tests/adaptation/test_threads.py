"""The fused kernel's thread count follows the machine (fake step times) and never a number."""

import numba
import numpy as np
import pytest
from stand_ins import StepLog, inputs, twins

from neuroarm.adaptation.threads import ThreadChooser

BLOCK = 10


def run_blocks(chooser: ThreadChooser, step_ms, n_blocks: int) -> list[int]:
    """Feed ``step_ms(block, threads)`` per step for ``n_blocks`` x ``block_steps`` steps;
    return the thread count of each ``block_steps`` steps."""
    used = []
    for block in range(n_blocks):
        counts = []
        for _ in range(chooser.block_steps):
            counts.append(chooser.current)
            chooser.record(step_ms(block, chooser.current) / 1000)
        used.append(max(set(counts), key=counts.count))
    return used


@pytest.fixture
def restore_threads():
    before = numba.get_num_threads()
    yield
    numba.set_num_threads(before)


# measured here: 2 threads 0.175 ms idle, 1.138 ms beside a busy loop; 1 thread 0.32 ms
IDLE = {2: 0.175, 1: 0.32}
BUSY = {2: 1.138, 1: 0.32}


@pytest.mark.parametrize(("machine", "best"), [(IDLE, 2), (BUSY, 1)], ids=["idle", "busy"])
def test_it_settles_on_the_faster_count_and_probes_rarely(restore_threads, machine, best):
    chooser = ThreadChooser((2, 1), block_steps=BLOCK, probe_steps=BLOCK // 5)
    run_blocks(chooser, lambda block, threads: machine[threads], 2600)  # a default run
    total = sum(chooser.steps_at.values())
    assert chooser.steps_at[best] / total > 0.99, "probes take under 1% of the steps"
    mean_ms = sum(machine[t] * n for t, n in chooser.steps_at.items()) / total
    assert mean_ms < 1.02 * machine[best], "within 2% of always using the faster count"


def test_it_follows_a_machine_that_gets_busy_and_idle_again(restore_threads):
    def machine(block, threads):
        return (BUSY if 100 <= block < 200 else IDLE)[threads]

    chooser = ThreadChooser((2, 1), block_steps=BLOCK, probe_steps=BLOCK // 5, max_interval=128)
    used = run_blocks(chooser, machine, 500)
    assert used[105:200].count(1) > 0.9 * 95, "busy: one thread within 5 blocks"
    # idle again: found at the next probe, at most max_interval blocks later
    settled = used[200 + chooser.max_interval + 5 :]
    assert settled.count(2) > 0.9 * len(settled)


# measured here at full length (0.91 M steps): 2 threads 1.961 ms beside a busy loop,
# 1 thread 0.307 ms; and the busy loop sometimes leaves both cores to the run for a while
FULL_LENGTH_BLOCKS = 1820


def test_lucky_probes_beside_a_busy_loop_cost_under_one_percent(restore_threads):
    """Adversarial: every probe of two threads is fast (the busy loop happens to wait),
    every full block at two threads slow. A win must be confirmed by a full block."""
    chooser = ThreadChooser((2, 1))  # the defaults a run uses
    since_switch = {"steps": 0, "threads": chooser.current}

    def step_ms(block, threads):
        if threads != since_switch["threads"]:
            since_switch.update(steps=0, threads=threads)
        since_switch["steps"] += 1
        if threads == 1:
            return 0.307
        return 0.2 if since_switch["steps"] <= chooser.probe_steps else 1.961

    run_blocks(chooser, step_ms, FULL_LENGTH_BLOCKS)
    total = sum(chooser.steps_at.values())
    assert chooser.steps_at[2] / total < 0.003, chooser.steps_at
    mean_ms = (chooser.steps_at[1] * 0.307 + chooser.steps_at[2] * 1.961) / total
    assert mean_ms < 1.015 * 0.307, "within 1.5% of one thread fixed"


def test_switching_threads_every_block_changes_no_number(restore_threads):
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has one thread here: one thread against one proves nothing")
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    _, fixed = twins(learning_rate=1e-3)
    _, adaptive = twins(learning_rate=1e-3)
    chooser = ThreadChooser((numba.config.NUMBA_NUM_THREADS, 1), block_steps=7)
    chooser.step_s = {}  # as built: measures both counts first, then probes
    adaptive.simulator.chooser = chooser
    steps = list(inputs(600))
    expected = np.array([fixed.step(x, t) for x, t in steps])
    got = np.array([adaptive.step(x, t) for x, t in steps])
    np.testing.assert_array_equal(got, expected)
    assert len(chooser.step_s) == 2, "both counts were used"


def test_an_untimed_step_is_counted_and_leaves_the_choice_alone():
    chooser = ThreadChooser((2, 1), block_steps=BLOCK, probe_steps=BLOCK // 5)
    for _ in range(3 * BLOCK):
        chooser.count_untimed()
    assert chooser.steps_at == {2: 3 * BLOCK, 1: 0}
    assert chooser.step_s == {} and chooser.current == 2, "no block ended, nothing measured"
    # the first block still ends after probe_steps timed steps
    for _ in range(BLOCK // 5 - 1):
        chooser.record(1.0)
    assert chooser.step_s == {}
    chooser.record(1.0)
    assert chooser.step_s == {2: 1.0}


def test_the_fused_networks_first_step_is_not_timed():
    """Its first call loads the kernel from numba's cache or compiles it: seconds that a
    block's mean would charge to the thread count it started at."""
    _, network = twins()
    log = StepLog()
    network.simulator.chooser = log
    for x, t in inputs(4):
        network.step(x, t)
    assert log.calls == ["untimed", "timed", "timed", "timed"]
