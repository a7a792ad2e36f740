"""Say whether every file under paper_figures/ is what make figures would write now.

python analysis/check_figures.py                 # paper_figures/ (make figures-check)
python analysis/check_figures.py elsewhere/      # another output folder

Each study's sources file (paper_figures/sources/<study>.json, written by make figures)
names the records it read, the folders it listed, its code and its outputs, each with a
digest; this compares them with the files as they are now, without running a study, and
exits 1 naming every stale study and why (a new record, an edited file, changed code).
"""

import argparse
import sys
from pathlib import Path

from neuroarm.startup import leave_at_ctrl_c

leave_at_ctrl_c()

from neuroarm.studies.registry import stale


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", nargs="?", default="paper_figures", type=Path)
    args = parser.parse_args()
    found = stale(args.out_dir)
    for line in found:
        print(f"neuroarm: stale: {line}", file=sys.stderr)
    if found:
        print("neuroarm: run make figures to write them anew", file=sys.stderr)
        return 1
    print(f"{args.out_dir}: every file is what make figures would write now")
    return 0


if __name__ == "__main__":
    sys.exit(main())
