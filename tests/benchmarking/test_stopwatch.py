"""The stopwatch's parts are exclusive and add up to the outermost call: hand-worked
timings on a clock that moves only when the timed code says so."""

import types

import pytest

from neuroarm.benchmarking.stopwatch import Stopwatch


class Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now

    def spend(self, seconds: float) -> None:
        self.now += seconds


def work(clock: Clock) -> types.SimpleNamespace:
    """outer spends 1 s itself and calls inner (2 s) twice; calibrate spends 0.5 s and
    calls inner once."""
    code = types.SimpleNamespace()
    code.inner = lambda: clock.spend(2.0)

    def outer() -> str:
        clock.spend(1.0)
        code.inner()
        code.inner()
        return "done"

    def calibrate() -> None:
        clock.spend(0.5)
        code.inner()

    code.outer, code.calibrate = outer, calibrate
    return code


def parts(code: types.SimpleNamespace) -> dict:
    return {"outer": (code, "outer"), "inner": (code, "inner"), "calibrate": (code, "calibrate")}


def test_each_part_is_exclusive_of_the_timed_parts_it_calls():
    clock = Clock()
    code = work(clock)
    stopwatch = Stopwatch(parts(code), clock=clock)
    with stopwatch.running():
        assert code.outer() == "done"
    assert dict(stopwatch.seconds) == {"outer": 1.0, "inner": 4.0}
    assert dict(stopwatch.calls) == {"outer": 1, "inner": 2}
    assert sum(stopwatch.seconds.values()) == clock.now  # the outermost call, all of it


def test_a_whole_part_keeps_the_timed_calls_it_makes():
    clock = Clock()
    code = work(clock)
    stopwatch = Stopwatch(parts(code), whole=("calibrate",), clock=clock)
    with stopwatch.running():
        code.calibrate()
        code.inner()
    assert dict(stopwatch.seconds) == {"calibrate": 2.5, "inner": 2.0}
    assert dict(stopwatch.calls) == {"calibrate": 1, "inner": 1}


def test_the_functions_are_restored_after_the_block_even_on_an_error():
    clock = Clock()
    code = work(clock)
    original = code.outer
    with pytest.raises(RuntimeError), Stopwatch(parts(code), clock=clock).running():
        assert code.outer is not original
        raise RuntimeError("stop")
    assert code.outer is original


def test_a_whole_part_that_is_not_timed_is_refused():
    with pytest.raises(ValueError, match="calibration"):
        Stopwatch({"outer": (types.SimpleNamespace(outer=None), "outer")}, whole=("calibration",))
