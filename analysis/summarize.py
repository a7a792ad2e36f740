"""Print a per-run, per-phase summary of the stored runs.

python analysis/summarize.py [results_root] [experiment]
"""

import argparse
import sys
from pathlib import Path

from neuroarm.startup import interrupt_at_ctrl_c, leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

from neuroarm.studies.common.summary import summarize_runs


def main() -> int:
    interrupt_at_ctrl_c()  # the work begins: Ctrl-C stops it as Python's default does
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results_root", nargs="?", type=Path, default=Path("results"))
    parser.add_argument("experiment", nargs="?", default=None, help="only this experiment")
    args = parser.parse_args()
    table = summarize_runs(args.results_root, args.experiment)
    if table.empty:
        where = f" for experiment {args.experiment}" if args.experiment else ""
        print(f"neuroarm: no runs under {args.results_root}{where}", file=sys.stderr)
        return 1
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
