"""The closed loop's time per step, as a run steps it, without the run around it.

:func:`closed_loop_ms` builds a run from its config (``neuroarm.recording.build.build``) and
times its reach to the first target with a threshold of 0, so that every step is taken:
OSC + input scaling + network + load + MuJoCo and the reach checks, one compiled call
per step where the loop has one. It excludes ``warmup`` steps, then returns the median
over ``repeats`` reaches of the mean wall time per step [ms]. No task, record or
checkpoint is made: the gap between a real run's ``ms_per_step`` and this is what the
run adds around its steps, plus what a learning network's activity costs.
:func:`closed_loop_parts` splits the same steps into the calls each step makes.
"""

from __future__ import annotations

import statistics
import time

from neuroarm.benchmarking.run_parts import per_step_parts
from neuroarm.benchmarking.stopwatch import Stopwatch
from neuroarm.config.compose import compose
from neuroarm.recording.build import build
from neuroarm.task.loop import ClosedLoop


def warmed_loop(overrides: list[str], warmup: int):
    """The built run's closed loop and its first target, after ``warmup`` steps."""
    prepared = build(compose(*overrides))
    loop, target = prepared.loop, prepared.targets[0]
    loop.reach(target, warmup, 0.0)  # threshold 0: never reached, every step taken
    return loop, target


def closed_loop_ms(overrides: list[str], steps: int, repeats: int, warmup: int) -> float:
    """The median over ``repeats`` reaches of ``steps`` steps, after ``warmup`` steps of
    the run ``overrides`` compose, of the wall time per step [ms]."""
    loop, target = warmed_loop(overrides, warmup)
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        reach = loop.reach(target, steps, 0.0)
        times.append((time.perf_counter() - started) / reach.steps * 1e3)
    return statistics.median(times)


def closed_loop_parts(overrides: list[str], steps: int, repeats: int, warmup: int) -> dict:
    """:func:`closed_loop_ms`'s reaches with each per-step call timed
    (:func:`~neuroarm.benchmarking.run_parts.per_step_parts`, the reach's own loop as
    ``reaches``): microseconds per step of each part, warm-up excluded."""
    loop, target = warmed_loop(overrides, warmup)
    stopwatch = Stopwatch({"reaches": (ClosedLoop, "reach"), **per_step_parts()})
    with stopwatch.running():
        taken = sum(loop.reach(target, steps, 0.0).steps for _ in range(repeats))
    return {part: 1e6 * seconds / taken for part, seconds in stopwatch.seconds.items()}
