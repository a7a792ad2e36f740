"""The rare-neuron pass of the fused step, split: its gathering, its two functions, the rest.

    python benchmarks/rare_pass.py               # writes benchmarks/results/rare_pass.md
    python benchmarks/rare_pass.py --host mybox  # writes rare_pass.mybox.md beside it

What is timed and how: :mod:`neuroarm.benchmarking.rare_pass`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder
from roofline import network_step_time

from neuroarm.benchmarking.rare_pass import ROWS, rare_pass_times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="5x5000")
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder("rare_pass", "python benchmarks/rare_pass.py " + " ".join(sys.argv[1:]))
    for bits in (64, 32):
        _, _, simulator, _, _ = network_step_time(args.size, bits, 10, 1, 500)
        found = rare_pass_times(simulator, args.calls, args.repeats)
        lines = [
            f"### {args.size.replace('x', ' x ')} at {bits} bits, 1 thread: the rare pass split "
            f"({found['flags']:.0f} of {simulator.voltage.size} neurons flagged; "
            f"{found['expm1 calls']:.0f} expm1 and {found['log1p calls']:.0f} log1p calls; "
            f"medians of {args.repeats} x {args.calls} calls)",
            "",
            "| part | time [us] | share |",
            "|---|---|---|",
            *(f"| {row} | {found[row]:.1f} | {found[row] / found['rare pass']:.2f} |"
              for row in ROWS),
            f"| fork and join, not in the rows above | {found['fork and join']:.1f} | |",
        ]  # fmt: skip
        recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
