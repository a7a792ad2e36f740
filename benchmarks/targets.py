"""The speed targets against the committed benchmark results (by hand, after them).

    python benchmarks/targets.py               # this machine's files
    python benchmarks/targets.py --host xeon   # the files another machine wrote

Measures nothing: it reads the tables the benchmarks wrote to ``benchmarks/results/`` and
writes ``targets[.<host>].md`` (:mod:`neuroarm.benchmarking.targets` has the targets and
how each is judged).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from neuroarm.benchmarking.result_tables import load
from neuroarm.benchmarking.targets import markdown

RESULTS_DIR = Path(__file__).resolve().parent / "results"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host", help="the machine suffix of the results files")
    args = parser.parse_args()
    found = load(RESULTS_DIR, args.host)
    if "step_time" not in found:
        suffix = f".{args.host}" if args.host else ""
        raise SystemExit(f"targets: no step_time{suffix}.md in {RESULTS_DIR}")
    path = RESULTS_DIR / (f"targets.{args.host}.md" if args.host else "targets.md")
    path.write_text(markdown(found))
    print(path.read_text())


if __name__ == "__main__":
    main()
