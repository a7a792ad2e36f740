"""Where a closed-loop step's time goes, inside the loop and alone (by hand, never in CI).

    python benchmarks/loop_profile.py                       # the default run, fused
    python benchmarks/loop_profile.py adaptation.backend=nengo n_neurons=10000

Builds the default run (any Hydra overrides apply), lets it reach its first target for
a warm-up, then times one ``ClosedLoop.reach`` of ``--steps`` steps with every part of
the Python step (``ClosedLoop.step``) wrapped in a timer (~0.1 us each): the OSC, the
input scaling, the network, the load and MuJoCo's step. What is left of the step's time
is the loop's own Python (indexing, the reach and divergence checks). Each part is then
timed alone, repeated back to back on the state the loop ended in, so the two columns
show what running beside the others costs each part (caches, branch predictors). Two
more columns time each part alone but with each call after something untimed, to say
which of two causes the loop's column reproduces: *after a pause*, a busy wait as long
as the rest of the loop's step (the step less the part, in the loop; it touches no
memory, so the numba threads' sleep is what it brings back), and *after a sweep*, a
read and write of a buffer as large as the network's streamed arrays (what the
network's traffic does to the other parts' data in the caches). Where
the compiled step applies (``neuroarm.task.compiled_step``, as a run steps), a second
table times two fresh builds of the run taking turns, one with each step. Medians over
``--repeats``; the tables are written to ``benchmarks/results/<--name>.md`` (default
``loop_profile``).
"""

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numba
import numpy as np
from hydra import compose, initialize_config_dir

import neuroarm.config.digest
import neuroarm.config.schema  # noqa: F401  (the schemas, for compose)
from neuroarm.recording.build import build

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder
from roofline import footprint

CONF_DIR = str(Path(__file__).resolve().parents[1] / "conf")
PARTS = ("OSC", "input scaling", "network", "load", "MuJoCo step")


class Timed:
    """Calls ``function`` and adds its time [ns] to ``total``."""

    def __init__(self, function: Callable) -> None:
        self.function = function
        self.total = 0

    def __call__(self, *args):
        started = time.perf_counter_ns()
        result = self.function(*args)
        self.total += time.perf_counter_ns() - started
        return result


def alone_us(function: Callable[[], object], steps: int) -> float:
    started = time.perf_counter_ns()
    for _ in range(steps):
        function()
    return (time.perf_counter_ns() - started) / steps / 1e3


def after_us(function: Callable[[], object], before: Callable[[], object], steps: int) -> float:
    """Microseconds per call of ``function``, each call after an untimed ``before()``."""
    total = 0
    for _ in range(steps):
        before()
        started = time.perf_counter_ns()
        function()
        total += time.perf_counter_ns() - started
    return total / steps / 1e3


def pause(us: float) -> Callable[[], None]:
    """A busy wait of ``us`` microseconds that touches no memory."""

    def wait() -> None:
        until = time.perf_counter_ns() + int(us * 1e3)
        while time.perf_counter_ns() < until:
            pass

    return wait


def sweep(n_bytes: int) -> Callable[[], None]:
    """A read and write of ``n_bytes`` of float64s: the caches then hold it, not what a
    part left there."""
    buffer = np.zeros(max(n_bytes // 8, 1))

    def touch() -> None:
        np.add(buffer, 1.0, out=buffer)

    return touch


def python_against_compiled(args: argparse.Namespace) -> list[str]:
    """Two fresh builds of the run, one reaching with the Python step and one with the
    compiled step, taking turns ``--repeats`` times; the thread count fixed at numba's
    (``adaptation.threads``), so that neither loop's thread chooser sets the other's."""
    overrides = [*args.overrides, f"adaptation.threads={numba.config.NUMBA_NUM_THREADS}"]
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=overrides)
    runs = {"Python step": build(cfg), "compiled step": build(cfg)}
    runs["Python step"].loop.compiled_step = None
    for run in runs.values():  # warm-up; compiles the compiled step (once per process)
        run.loop.reach(run.targets[0], 300, 0.0)
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(args.repeats):
        for name, run in runs.items():
            started = time.perf_counter_ns()
            reach = run.loop.reach(run.targets[0], args.steps, 0.0)
            times[name].append((time.perf_counter_ns() - started) / reach.steps / 1e3)
    python, compiled = (statistics.median(times[name]) for name in runs)
    return [
        f"Reaches of the same run, taking turns, {numba.config.NUMBA_NUM_THREADS} threads "
        f"fixed (us per step, median of {args.repeats} x {args.steps} steps):",
        "",
        "| reach | us per step |",
        "|---|---|",
        f"| with the Python step | {python:.1f} |",
        f"| with the compiled step | {compiled:.1f} |",
        f"| saved | {python - compiled:.1f} ({100 * (python - compiled) / python:.0f}%) |",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("overrides", nargs="*", help="Hydra overrides of the run config")
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--name", default="loop_profile", help="results file name")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    command = "python benchmarks/loop_profile.py " + " ".join(sys.argv[1:])
    recorder = Recorder(args.name, command)
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=args.overrides)
    run = build(cfg)
    loop, target = run.loop, run.targets[0]
    arm, osc, adapter = loop.arm, loop.controller, loop.adapter
    # the parts are timed in the Python step; the compiled step, where it applies, after
    compiled, loop.compiled_step = loop.compiled_step, None
    loop.reach(target, 300, 0.0)

    scaling, network_step = adapter.scaling, adapter.network.step
    timers = {
        "OSC": Timed(osc.generate),
        "input scaling": Timed(scaling),
        "network": Timed(network_step),
        "load": Timed(loop.load.torque),
        "MuJoCo step": Timed(arm.step),
    }
    osc.generate, adapter.scaling = timers["OSC"], timers["input scaling"]
    adapter.network.step, loop.load.torque = timers["network"], timers["load"]
    arm.step = timers["MuJoCo step"]
    inside: dict[str, list[float]] = {name: [] for name in (*PARTS, "loop's own", "step")}
    for _ in range(args.repeats):
        for timer in timers.values():
            timer.total = 0
        started = time.perf_counter_ns()
        reach = loop.reach(target, args.steps, 0.0)
        total = (time.perf_counter_ns() - started) / reach.steps / 1e3
        for name, timer in timers.items():
            inside[name].append(timer.total / reach.steps / 1e3)
        inside["loop's own"].append(total - sum(inside[name][-1] for name in PARTS))
        inside["step"].append(total)

    q, dq = arm.data.qpos[adapter.joints].copy(), arm.data.qvel[adapter.joints].copy()
    x, training = scaling(q, dq), osc.training_signal[adapter.joints].copy()
    hold = arm.gravity()  # alone, MuJoCo steps the arm held against gravity
    alone = {
        "OSC": lambda: timers["OSC"].function(target),
        "input scaling": lambda: scaling(q, dq),
        "network": lambda: network_step(x, training),
        "load": lambda: timers["load"].function(arm),
        "MuJoCo step": lambda: timers["MuJoCo step"].function(hold),
    }
    streamed = footprint(adapter.network.simulator) if cfg.adaptation.backend == "fused" else 0
    step_us = statistics.median(inside["step"])
    threads = cfg.adaptation.threads or "chosen as it runs"
    touch = sweep(streamed)
    lines = [
        f"### Where a closed-loop step's time goes: {cfg.adaptation.n_ensembles} x "
        f"{cfg.n_neurons} neurons, backend {cfg.adaptation.backend}, "
        f"{cfg.adaptation.precision} bits, threads {threads} (us per step, "
        f"median of {args.repeats} x {args.steps} steps; the sweep: "
        f"{streamed / 2**20:.2f} MiB)",
        "",
        "| part | in the loop | alone | alone, after a pause | alone, after a sweep |",
        "|---|---|---|---|---|",
    ]
    for name in (*PARTS, "loop's own", "step"):
        in_loop = statistics.median(inside[name])
        line = f"| {name} | {in_loop:.1f} |"
        if name in alone:
            wait = pause(step_us - in_loop)
            columns = [
                [alone_us(alone[name], args.steps) for _ in range(args.repeats)],
                [after_us(alone[name], wait, args.steps) for _ in range(args.repeats)],
                [after_us(alone[name], touch, args.steps) for _ in range(args.repeats)],
            ]
            line += "".join(f" {statistics.median(times):.1f} |" for times in columns)
        else:
            line += " | | |"
        lines.append(line)
    if compiled is not None:
        lines += ["", *python_against_compiled(args), ""]
    recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
