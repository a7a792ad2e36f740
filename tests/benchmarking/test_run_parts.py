"""A real run timed part by part: the parts add up to the process's wall time, and a
second process on the same numba cache compiles nothing."""

import pytest

from neuroarm.benchmarking.closed_loop import closed_loop_parts
from neuroarm.benchmarking.run_parts import timed_process, unaccounted

TINY = [
    *("n_neurons=100", "adaptation.n_ensembles=2", "task.train_cycles=1"),
    *("task.n_test_tasks=5", "task.max_steps=500", "record.plots=false", "progress=off"),
]


@pytest.mark.learning
def test_the_parts_add_up_and_a_warm_process_compiles_nothing(tmp_path):
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "numba")}  # empty: the first process compiles
    cold = timed_process(TINY, tmp_path / "cold", env)
    warm = timed_process(TINY, tmp_path / "warm", env)
    for timed in (cold, warm):
        assert 0.0 <= unaccounted(timed) < 0.03
        assert all(seconds >= 0.0 for seconds in timed["parts"].values())
        assert timed["calls"]["reaches"] == 3 + 5  # 1 training cycle of 3 targets, 5 tests
        assert timed["record"]["total_steps"] > 0
    assert cold["record"]["cache_misses"] > 0 and cold["record"]["cache_hits"] == 0
    assert warm["record"]["cache_misses"] == 0
    assert warm["record"]["cache_hits"] == cold["record"]["cache_misses"]
    assert warm["parts"]["compile"] < cold["parts"]["compile"]


def test_a_failed_run_is_an_error_with_its_message(tmp_path):
    with pytest.raises(RuntimeError, match="n_neurons"):
        timed_process(["n_neurons=0"], tmp_path)


@pytest.mark.learning
def test_each_step_is_split_into_its_calls(tmp_path):
    """With per_step, MuJoCo's four calls and the compiled step are timed once per step
    (no trajectory is stored: a stored task takes the Python step), and the run still
    adds up."""
    unstored = ["record.trajectories.first=0", "record.trajectories.last=0"]
    overrides = [*TINY, *unstored, "adaptation.threads=1"]
    # the usual compile cache (what the split is about is not the compile: the cold
    # and warm test above owns that)
    timed = timed_process(overrides, tmp_path / "split", per_step=True)
    steps = timed["record"]["total_steps"]
    for part in ("MuJoCo mj_jac", "MuJoCo mj_fullM", "MuJoCo mj_step2", "control step (compiled)"):
        assert timed["calls"][part] >= steps
    assert 0.0 <= unaccounted(timed) < 0.03


def test_the_closed_loop_alone_is_split_per_step():
    parts = closed_loop_parts(["n_neurons=100", "adaptation.n_ensembles=2"], 50, 2, 10)
    assert {"reaches", "MuJoCo mj_step2", "control step (compiled)"} <= set(parts)
    assert all(us > 0.0 for us in parts.values())
