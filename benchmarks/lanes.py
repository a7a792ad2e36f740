"""Runs per hour: two one-thread runs side by side against one run at a time (by hand).

    python benchmarks/lanes.py                     # 2 blocks per mode, 4 default runs each
    python benchmarks/lanes.py --blocks 3 --runs 2 task.n_test_tasks=200   # shorter runs

Each block is ``--runs`` whole runs of the default config (``reproduce/run.py``; any
extra arguments are overrides), seeds ``k * runs ...``, in a new scratch results root;
the two modes take turns (in both orders), each block's seeds run once per mode
(:mod:`neuroarm.benchmarking.lanes`). Writes ``benchmarks/results/lanes.md``
(``--host`` for another machine). Run it on an otherwise idle machine: the header's
share of other processes' CPU is the check.
"""

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import REPOSITORY, Recorder

from neuroarm.benchmarking.lanes import MODES, lanes_table, run_block


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=2, help="blocks per mode")
    parser.add_argument("--runs", type=int, default=4, help="runs per block")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    parser.add_argument("overrides", nargs="*", help="overrides of every run")
    args = parser.parse_args()
    recorder = Recorder("lanes", "python benchmarks/lanes.py " + " ".join(sys.argv[1:]))
    script = REPOSITORY / "reproduce" / "run.py"
    blocks = []
    with tempfile.TemporaryDirectory() as scratch:
        # one run first, not counted: the numba cache is warm for every counted run
        run_block(script, MODES[1], (10_000,), Path(scratch) / "warm", args.overrides)
        for k in range(args.blocks):
            seeds = tuple(range(k * args.runs, (k + 1) * args.runs))
            # the modes take turns in both orders, so a drift in the machine's speed
            # does not favour the mode that always runs first
            for mode in MODES if k % 2 == 0 else MODES[::-1]:
                m = MODES.index(mode)
                root = Path(scratch) / f"block{k}_mode{m}"
                blocks.append(run_block(script, mode, seeds, root, args.overrides))
                print(f"block {k}, {mode}: {blocks[-1].span_s / 60:.2f} min", flush=True)
    overrides = " ".join(args.overrides) or "none"
    recorder.add(
        f"### Runs per hour of the default config (overrides: {overrides}), "
        f"{args.runs} runs per block\n\n" + lanes_table(blocks)
    )
    recorder.write(args.host)


if __name__ == "__main__":
    main()
