"""A real run in a fresh process, timed part by part.

:func:`timed_process` starts ``python`` on :data:`CHILD`, which imports neuroarm,
composes the overrides and runs them with :func:`neuroarm.recording.runner.run` into a scratch
results root, with the functions of :func:`stopwatch_parts` wrapped by a
:class:`~neuroarm.benchmarking.stopwatch.Stopwatch`. Every part is a measured time [s]:

- ``start``: from the parent's spawn to the child's first line (the interpreter);
- ``imports``: ``import neuroarm`` and what the run needs;
- ``compose``: composing and validating the config;
- the stopwatch's parts, each exclusive of the timed parts it calls (``reaches`` is the
  closed loop's stepping; ``run (other)`` is what ``runner.run`` and ``execute`` do
  around the named parts: validation, the run lock, the task loop's own body);
- ``exit``: from the child's last line to the parent seeing it end.

With ``per_step=True`` the calls a reach makes every step are timed too
(:func:`per_step_parts`: MuJoCo's four calls, the compiled control step, the thread
chooser), so ``reaches`` keeps only the Python loop around them. That costs two clock
reads and a Python call per timed call (a few microseconds per step), so its
``ms_per_step`` is not the run's own: it says where a step's time goes, not how long.

They add up to ``whole`` (the parent's wall time of the process) but for the child's
few untimed lines; :func:`unaccounted` is that gap. The record's own ``ms_per_step``
(the tasks' wall time over their steps, compile excluded) is returned beside them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import mujoco
import numba
from numba.core.dispatcher import Dispatcher

from neuroarm.adaptation.threads import ThreadChooser
from neuroarm.benchmarking.stopwatch import Stopwatch
from neuroarm.config.compose import compose
from neuroarm.recording import build, checkpoint, execute, provenance, runner
from neuroarm.recording.progress import RunProgress
from neuroarm.recording.recorder import RunRecorder
from neuroarm.recording.records import read_metadata
from neuroarm.task import compiled_step
from neuroarm.task.compiled_step import CompiledStep
from neuroarm.task.loop import ClosedLoop

# run as ``python -c CHILD overrides... results_root``: nothing of neuroarm is imported
# before the clock starts, so this module's imports count as ``imports``
CHILD = (
    "import sys, time\n"
    "first = time.time(); started = time.perf_counter()\n"
    "from neuroarm.benchmarking.run_parts import child_main\n"
    "child_main(first, time.perf_counter() - started, sys.argv[1:-1], sys.argv[-1])\n"
)


def stopwatch_parts() -> dict[str, tuple[Any, str]]:
    """Part name -> (owner, function name) as the run's callers find each function."""
    return {
        "run (other)": (runner, "run"),
        "build": (runner, "build"),
        "calibration": (build, "scaling_of"),
        "network build": (build, "network_of"),
        "execute (other)": (runner, "execute"),
        "resume point": (execute, "resume_point"),
        "record start": (RunRecorder, "__init__"),
        "provenance": (provenance, "segment"),
        "lock check": (execute, "lock_line"),
        "compile": (CompiledStep, "compile"),
        "reaches": (ClosedLoop, "reach"),
        "task work": (execute, "perform"),
        "record append": (RunRecorder, "append"),
        "checkpoints": (checkpoint, "save"),
        "progress": (RunProgress, "update"),
        "finish": (execute, "_finish"),
    }


def per_step_parts() -> dict[str, tuple[Any, str]]:
    """The calls a compiled reach makes every step, as ``reach_steps`` finds them."""
    return {
        "MuJoCo mj_jac": (mujoco, "mj_jac"),
        "MuJoCo mj_fullM": (mujoco, "mj_fullM"),
        "MuJoCo mj_step2": (mujoco, "mj_step2"),
        "MuJoCo mj_step1": (mujoco, "mj_step1"),
        "control step (compiled)": (compiled_step, "control_step"),
        "thread chooser": (ThreadChooser, "record"),
    }


PER_STEP = "NEUROARM_TIME_EACH_STEP"  # set to 1: child_main times per_step_parts too

# a calibration's PD-only reaches belong to the calibration, not to the run's reaches
WHOLE_PARTS = ("calibration",)


def child_main(first: float, imports_s: float, overrides: list[str], results_root: str) -> None:
    """The child's work: compose, run under the stopwatch, print one JSON line."""
    started = time.perf_counter()
    cfg = compose(*overrides, results_root=results_root)
    compose_s = time.perf_counter() - started
    timed = stopwatch_parts()
    if os.environ.get(PER_STEP) == "1":
        timed |= per_step_parts()
    stopwatch = Stopwatch(timed, whole=WHOLE_PARTS)
    with stopwatch.running():
        run_dir = runner.run(cfg)
    metadata = read_metadata(run_dir)
    facts = {
        key: metadata.get(key)
        for key in ("ms_per_step", "total_steps", "wall_s", "network_steps_at_threads")
    }
    facts["compile_s"] = metadata["segments"][-1]["compile_s"]
    facts |= kernel_cache_counts()
    parts = {"imports": imports_s, "compose": compose_s, **stopwatch.seconds}
    line = {"first": first, "parts": parts, "calls": dict(stopwatch.calls), "record": facts}
    print(json.dumps({**line, "last": time.time()}), flush=True)


def kernel_cache_counts() -> dict[str, int]:
    """How many of neuroarm's compiled functions this process loaded from numba's
    on-disk cache (``cache_hits``) and how many it compiled (``cache_misses``), one per
    function and signature."""
    dispatchers = {
        id(value): value
        for name, module in list(sys.modules.items())
        if name.startswith("neuroarm")
        for value in vars(module).values()
        if isinstance(value, Dispatcher)
    }
    stats = [d.stats for d in dispatchers.values()]
    return {
        "cache_hits": sum(sum(s.cache_hits.values()) for s in stats),
        "cache_misses": sum(sum(s.cache_misses.values()) for s in stats),
        "numba_threads": numba.get_num_threads(),
    }


def timed_process(
    overrides: list[str],
    results_root: Path,
    env: dict[str, str] | None = None,
    per_step: bool = False,
) -> dict[str, Any]:
    """One real run in a fresh process: ``parts`` [s] (with ``start`` and ``exit``),
    ``whole`` [s], ``calls`` per part, and the record's ``record`` facts; ``per_step``:
    the per-step calls timed too (:func:`per_step_parts`)."""
    environment = {**os.environ, **(env or {}), PER_STEP: "1" if per_step else "0"}
    spawned = time.time()
    done = subprocess.run(
        [sys.executable, "-c", CHILD, *overrides, str(results_root)],
        capture_output=True,
        text=True,
        env=environment,
        check=False,
    )
    ended = time.time()
    if done.returncode != 0:
        raise RuntimeError(f"the timed run failed ({done.returncode}): {done.stderr[-2000:]}")
    child = json.loads(done.stdout.strip().splitlines()[-1])
    parts = {"start": child["first"] - spawned, **child["parts"], "exit": ended - child["last"]}
    return {
        "parts": parts,
        "whole": ended - spawned,
        "calls": child["calls"],
        "record": child["record"],
    }


def last_line(code: str, args: list[str], env: dict[str, str | None]) -> str:
    """The last line ``python -c code args`` prints in a fresh process, under this
    process's environment changed by ``env`` (a value of None unsets its variable);
    RuntimeError with the process's last error lines if it fails."""
    environment = {**os.environ, **env}
    environment = {key: value for key, value in environment.items() if value is not None}
    done = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, env=environment
    )
    if done.returncode != 0:
        raise RuntimeError(f"{code.splitlines()[-1]} failed: {done.stderr[-2000:]}")
    return done.stdout.strip().splitlines()[-1]


def unaccounted(timed: dict[str, Any]) -> float:
    """The fraction of the whole that no part holds."""
    return 1.0 - sum(timed["parts"].values()) / timed["whole"]
