"""The closed loop's step time by OpenBLAS's kernels and threads (by hand, never in CI).

    python benchmarks/blas_threads.py

The compiled OSC inverts and multiplies matrices of a few rows through scipy's OpenBLAS
every step. OpenBLAS starts its own threads (one per core unless
``OPENBLAS_NUM_THREADS`` says otherwise), which can wait busy on the core the network's
threads need; joblib's workers set it to one thread, a run started alone does not. This
times the closed loop (:func:`neuroarm.benchmarking.closed_loop.closed_loop_ms`, each
cell the median of ``--processes`` fresh processes) at 1 and 2 network threads, under
OpenBLAS's own kernels and the pinned ones (``neuroarm.blas``), with OpenBLAS's threads
left alone and limited to one. Writes ``benchmarks/results/blas_threads.md``. Run it on
an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

from neuroarm.benchmarking.run_parts import last_line

KERNELS = {"OpenBLAS's own": {"NEUROARM_BLAS_PIN": "0"}, "pinned (Haswell)": {}}
BLAS_THREADS = {"left alone": {}, "one": {"OPENBLAS_NUM_THREADS": "1"}}
LOOP = (
    "import json, sys\n"
    "from neuroarm.benchmarking.closed_loop import closed_loop_ms\n"
    "print(json.dumps(closed_loop_ms(sys.argv[1:], 1000, 5, 300)))\n"
)


def loop_ms(network_threads: int, env: dict[str, str]) -> float:
    """The closed loop's ms per step in a fresh process under ``env``."""
    cleared = dict.fromkeys(("OPENBLAS_CORETYPE", "OPENBLAS_NUM_THREADS", "NEUROARM_BLAS_PIN"))
    return json.loads(last_line(LOOP, [f"adaptation.threads={network_threads}"], cleared | env))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--processes", type=int, default=3)
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder(
        "blas_threads", "python benchmarks/blas_threads.py " + " ".join(sys.argv[1:])
    )
    cells = {(k, b, n): [] for k in KERNELS for b in BLAS_THREADS for n in (1, 2)}
    for _ in range(args.processes):  # in turns, so a drift falls on every cell alike
        for kernels, blas, network in cells:
            env = {**KERNELS[kernels], **BLAS_THREADS[blas]}
            cells[(kernels, blas, network)].append(loop_ms(network, env))
    lines = [
        f"### The closed loop [ms per step] (medians of {args.processes} processes, in turns)",
        "",
        "| OpenBLAS kernels | OpenBLAS threads | network: 1 thread | 2 threads |",
        "|---|---|---|---|",
    ]
    for kernels in KERNELS:
        for blas in BLAS_THREADS:
            one, two = (statistics.median(cells[(kernels, blas, n)]) for n in (1, 2))
            lines.append(f"| {kernels} | {blas} | {one:.4f} | {two:.4f} |")
    recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
