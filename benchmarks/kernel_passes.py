"""Each pass of the fused network step timed against its own share of the bound.

    python benchmarks/kernel_passes.py               # writes benchmarks/results/kernel_passes.md
    python benchmarks/kernel_passes.py --host mybox  # writes kernel_passes.mybox.md beside it

What is timed and how: :mod:`neuroarm.benchmarking.kernel_passes`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numba

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder
from roofline import footprint, network_parts, network_step_time, triad_bandwidth

from neuroarm.benchmarking.kernel_passes import PARTS_OF, PASSES, pass_times, split


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="5x5000")
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder(
        "kernel_passes", "python benchmarks/kernel_passes.py " + " ".join(sys.argv[1:])
    )
    threads_max = numba.config.NUMBA_NUM_THREADS
    thread_counts = sorted({1, threads_max})
    for bits in (64, 32):
        _, spikes, simulator, _, _ = network_step_time(args.size, bits, 10, 1, 500)
        parts = {part.name: part for part in network_parts(simulator, spikes)}
        measured = {t: split(pass_times(simulator, t, args.calls, args.repeats))
                    for t in thread_counts}  # fmt: skip
        bandwidth = {t: triad_bandwidth(footprint(simulator), bits, t) for t in thread_counts}
        heads = " | ".join(
            f"{t} thread{'s' if t > 1 else ''}: time [us] | bound [us] | fraction"
            for t in thread_counts
        )
        lines = [
            f"### {args.size.replace('x', ' x ')} at {bits} bits, per pass "
            f"({spikes:.0f} spikes per step; medians of {args.repeats} x {args.calls} calls)",
            "",
            f"| pass | bytes per step [kB] | {heads} |",
            "|---|---|" + "---|---|---|" * len(thread_counts),
        ]
        # bytes per step of each pass's parts and of the whole kernel; none for the rest
        moved_by = {name: sum(parts[p].bytes for p in of) for name, of in PARTS_OF.items()}
        moved_by["whole kernel"] = sum(p.bytes for p in parts.values())
        for name in (*PASSES, "serial head and tail", "whole kernel"):
            moved = moved_by.get(name)
            cells = []
            for t in thread_counts:
                took = measured[t][name]
                if moved is None:
                    cells.append(f"{took:.1f} | | ")
                else:
                    bound = moved / bandwidth[t] * 1e6
                    cells.append(f"{took:.1f} | {bound:.1f} | {bound / took:.2f}")
            shown = f"{moved / 1e3:.1f}" if moved is not None else ""
            lines.append(f"| {name} | {shown} | " + " | ".join(cells) + " |")
        recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
