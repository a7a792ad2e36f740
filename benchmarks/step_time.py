"""Time the network step and the closed-loop step on both backends (by hand, never in CI).

    python benchmarks/step_time.py                         # 5x2500 5x5000 5x10000 1x5000
    python benchmarks/step_time.py --sizes 5x5000 --aged   # also after 6 s of activity
    python benchmarks/step_time.py --sizes 5x5000 --precisions 64 32   # both precisions

Each size builds the same network for the ``nengo`` reference simulator and the
``fused`` backend in this one process, drives both with the same input stream (a random
walk of the joint state, scaled before timing starts), excludes a warm-up, and reports
the median over repeats of the mean time per 1 ms step, and the ratio nengo / fused.
The closed loop is the default run's reach (OSC + scaling + network + load + MuJoCo,
and the reach checks) from ``build()``, as a run steps it: with the fused backend one
compiled call per step (``neuroarm.task.compiled_step``), with nengo's the Python step.
With ``--precisions 64 32`` each size is timed at each precision
(``adaptation.precision``), nengo's reference built at the same precision, and a second
table gives the fused 32-bit network's ratio to nengo at 64 and 32 bits.
Each cell is the median over ``--processes`` fresh processes (5 by default), and the
tables are written to ``benchmarks/results/step_time.md`` with the machine's facts.

``--scaling calibrate`` times the closed loop under another input scaling
(``arm.input_scaling.mode``; the network alone is fed the same stream either way) and
writes ``step_time_<mode>.md``, so a scaling's cost is measured beside the default's.
``--scalings joint_range calibrate`` times several in turns: process 1 of each scaling,
then process 2 of each, and so on, so that a drift of the machine falls on all of them
alike; it writes ``step_time_scalings.md``, one row per scaling. The network alone is
fed the same stream under every scaling, so its column is the measurement's own spread.

``--aged`` first runs 6000 steps whose input jumps halfway, so that many neurons fall
silent and nengo's filter states decay into subnormals, as inside a real run.
Run it on an otherwise idle machine: two processes on two cores share caches.
"""

import argparse
import json
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.adaptation.scaling import InputScaling
from neuroarm.benchmarking.closed_loop import closed_loop_ms

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

SCALING = InputScaling(np.zeros(10), np.ones(10))


def input_stream(seed: int = 0, jump_at: int | None = None) -> Iterator[tuple]:
    rng = np.random.default_rng(seed)
    q = rng.normal(size=5)
    step = 0
    while True:
        q = q + 0.02 * rng.normal(size=5)
        if step == jump_at:
            q = q + 2.5
        yield SCALING(np.sin(q), np.cos(q)), 2.0 * np.sin(0.004 * step + np.arange(5))
        step += 1


def median_ms(step: Callable[[], None], steps: int, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(steps):
            step()
        times.append((time.perf_counter() - started) / steps * 1e3)
    return statistics.median(times)


def network_times(size: str, args: argparse.Namespace, precision: int = 64) -> dict[str, float]:
    n_ensembles, n_neurons = (int(v) for v in size.split("x"))
    result = {}
    for backend in ("nengo", "fused"):
        network = DynamicsAdaptation(
            10, 5, n_neurons, n_ensembles, learning_rate=5e-5, seed=0, backend=backend,
            precision=precision,
        )  # fmt: skip
        stream = input_stream(jump_at=args.aged_steps // 2 if args.aged else None)
        for _ in range(args.aged_steps if args.aged else args.warmup):
            network.step(*next(stream))
        # the inputs are computed before the clock starts: scaling them onto the
        # sphere is the closed loop's work, not the network's
        timed = iter([next(stream) for _ in range(args.steps * args.repeats)])
        result[backend] = median_ms(
            lambda network=network, timed=timed: network.step(*next(timed)),
            args.steps,
            args.repeats,
        )
    return result


def closed_loop_times(
    size: str,
    args: argparse.Namespace,
    precision: int = 64,
    backends: tuple[str, ...] = ("nengo", "fused"),
) -> dict[str, float]:
    """The default run's reach as a run steps it [ms per step], per backend
    (:func:`neuroarm.benchmarking.closed_loop.closed_loop_ms`)."""
    n_ensembles, n_neurons = (int(v) for v in size.split("x"))
    scaling = [f"arm.input_scaling.mode={args.scaling}"] if args.scaling else []
    return {
        backend: closed_loop_ms(
            [
                f"n_neurons={n_neurons}",
                f"adaptation.n_ensembles={n_ensembles}",
                f"adaptation.backend={backend}",
                f"adaptation.precision={precision}",
                *scaling,
            ],
            args.steps,
            args.repeats,
            args.warmup,
        )
        for backend in backends
    }


def measure(args: argparse.Namespace) -> dict[str, dict[str, float]]:
    """Every cell of the table in this process: ``"<size> <bits>"`` -> times [ms]."""
    cells = {}
    for size in args.sizes:
        for bits in args.precisions:
            net = network_times(size, args, bits)
            cell = {"network nengo": net["nengo"], "network fused": net["fused"]}
            if not args.no_closed_loop:
                loop = closed_loop_times(size, args, bits)
                cell |= {"loop nengo": loop["nengo"], "loop fused": loop["fused"]}
            cells[f"{size} {bits}"] = cell
    return cells


def in_processes(args: argparse.Namespace) -> list[dict[str, dict[str, float]]]:
    """:func:`measure` in ``args.processes`` fresh processes, one after another."""
    child = [sys.executable, __file__, "--child", "--sizes", *args.sizes, "--precisions"]
    child += [str(bits) for bits in args.precisions]
    child += ["--steps", str(args.steps), "--repeats", str(args.repeats)]
    child += ["--warmup", str(args.warmup), "--aged-steps", str(args.aged_steps)]
    child += ["--aged"] * args.aged + ["--no-closed-loop"] * args.no_closed_loop
    child += ["--scaling", args.scaling] if args.scaling else []
    results = []
    for _ in range(args.processes):
        done = subprocess.run(child, capture_output=True, text=True, check=True)
        results.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return results


def scalings_table(args: argparse.Namespace) -> None:
    """``--scalings``: each scaling's cells, their processes taken in turns."""
    recorder = Recorder(
        "step_time_scalings", "python benchmarks/step_time.py " + " ".join(sys.argv[1:])
    )
    processes, args.processes = args.processes, 1
    runs: dict[str, list] = {scaling: [] for scaling in args.scalings}
    for _ in range(processes):
        for scaling in args.scalings:
            args.scaling = scaling
            runs[scaling] += in_processes(args)
    lines = [
        f"### Time per 1 ms step [ms] under each input scaling (medians of {processes} "
        f"processes each, taken in turns, each the median of {args.repeats} x {args.steps} "
        "steps)",
        "",
        "| size | precision | scaling | network: nengo | fused | closed loop: nengo | fused |",
        "|---|---|---|---|---|---|---|",
    ]
    keys = ("network nengo", "network fused", "loop nengo", "loop fused")
    for cell in runs[args.scalings[0]][0]:
        size, bits = cell.split()
        for scaling, measured in runs.items():
            medians = [statistics.median(run[cell][key] for run in measured) for key in keys]
            cells = " | ".join(f"{value:.4f}" for value in medians)
            lines.append(f"| {size} | {bits} bits | {scaling} | {cells} |")
    recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=["5x2500", "5x5000", "5x10000", "1x5000"])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--warmup", type=int, default=300)
    parser.add_argument("--aged", action="store_true", help="time after 6 s of activity")
    parser.add_argument("--aged-steps", type=int, default=6000)
    parser.add_argument("--no-closed-loop", action="store_true")
    parser.add_argument("--precisions", nargs="+", type=int, default=[64], choices=[64, 32])
    parser.add_argument("--processes", type=int, default=5, help="medians over processes")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    parser.add_argument("--scaling", help="the closed loop's input scaling, if not the default")
    parser.add_argument("--scalings", nargs="+", help="several input scalings, timed in turns")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(measure(args)))
        return
    if args.scalings:
        scalings_table(args)
        return
    name = f"step_time_{args.scaling}" if args.scaling else "step_time"
    recorder = Recorder(name, "python benchmarks/step_time.py " + " ".join(sys.argv[1:]))
    runs = in_processes(args)
    median = {
        cell: {key: statistics.median(run[cell][key] for run in runs) for key in runs[0][cell]}
        for cell in runs[0]
    }
    columns = ["network nengo", "network fused"]
    columns += [] if args.no_closed_loop else ["loop nengo", "loop fused"]
    lines = [
        f"### Time per 1 ms step [ms] (medians of {args.processes} processes, each the "
        f"median of {args.repeats} x {args.steps} steps"
        + (f", after {args.aged_steps} aged steps" if args.aged else "")
        + ")",
        "",
        "| size | precision | network: nengo | fused | ratio |"
        + ("" if args.no_closed_loop else " closed loop: nengo | fused | ratio |"),
        "|---|---|---|---|---|" + ("" if args.no_closed_loop else "---|---|---|"),
    ]
    for cell, times in median.items():
        size, bits = cell.split()
        line = f"| {size} | {bits} bits | {times['network nengo']:.4f} | "
        line += f"{times['network fused']:.4f} | "
        line += f"{times['network nengo'] / times['network fused']:.1f}x |"
        if not args.no_closed_loop:
            line += f" {times['loop nengo']:.4f} | {times['loop fused']:.4f} | "
            line += f"{times['loop nengo'] / times['loop fused']:.1f}x |"
        lines.append(line)
    recorder.add("\n".join(lines) + "\n")
    if {64, 32} <= set(args.precisions):
        lines = [
            "### The fused 32-bit network against nengo's reference",
            "",
            "| size | vs nengo at 64 bits | vs nengo at 32 bits | vs fused at 64 bits |",
            "|---|---|---|---|",
        ]
        for size in args.sizes:
            at64, at32 = median[f"{size} 64"], median[f"{size} 32"]
            fused32 = at32["network fused"]
            lines.append(
                f"| {size} | {at64['network nengo'] / fused32:.1f}x | "
                f"{at32['network nengo'] / fused32:.1f}x | "
                f"{at64['network fused'] / fused32:.2f}x |"
            )
        recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
