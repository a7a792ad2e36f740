"""The fused kernel's thread count follows the machine (fake step times) and never a number."""

import numba
import numpy as np
import pytest
from test_fused import inputs, twins

from neuroarm.adaptation.threads import ThreadChooser

BLOCK = 10


def run_blocks(chooser: ThreadChooser, step_ms, n_blocks: int) -> list[int]:
    """Feed ``step_ms(block, threads)`` per step; return each block's thread count."""
    used = []
    for block in range(n_blocks):
        threads = chooser.current
        used.append(threads)
        for _ in range(chooser.block_steps):
            chooser.record(step_ms(block, threads) / 1000)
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
    chooser = ThreadChooser((2, 1), block_steps=BLOCK)
    used = run_blocks(chooser, lambda block, threads: machine[threads], 400)
    settled = used[20:]
    assert settled.count(best) / len(settled) > 0.97, "probes take under 3% of the blocks"
    mean_ms = np.mean([machine[t] for t in settled])
    assert mean_ms < 1.05 * machine[best], "within 5% of always using the faster count"


def test_it_follows_a_machine_that_gets_busy_and_idle_again(restore_threads):
    def machine(block, threads):
        return (BUSY if 100 <= block < 200 else IDLE)[threads]

    used = run_blocks(ThreadChooser((2, 1), block_steps=BLOCK), machine, 300)
    assert used[105:200].count(1) > 0.9 * 95, "busy: one thread within 5 blocks"
    # idle again: found at the next probe, at most max_interval blocks later
    assert used[200 + 64 + 5 :].count(2) > 0.9 * len(used[200 + 64 + 5 :])


def test_switching_threads_every_block_changes_no_number(restore_threads):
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
    if numba.config.NUMBA_NUM_THREADS > 1:
        assert len(chooser.step_s) == 2, "both counts were used"
