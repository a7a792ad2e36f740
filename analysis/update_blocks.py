"""Rewrite every generated block of README.md and docs/ from the generated files.

python analysis/update_blocks.py            # rewrite (make figures runs it)
python analysis/update_blocks.py --check    # exit 1 naming the stale blocks, change nothing
"""

import argparse
import sys

from neuroarm.startup import interrupt_at_ctrl_c, leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

from neuroarm.studies.blocks import documents, refresh, stale


def main() -> int:
    interrupt_at_ctrl_c()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only say which blocks are stale")
    args = parser.parse_args()
    if args.check:
        found = {str(p): stale(p) for p in documents()}
        found = {p: names for p, names in found.items() if names}
        for path, names in found.items():
            print(
                f"neuroarm: stale generated blocks in {path}: {', '.join(names)}", file=sys.stderr
            )
        return 1 if found else 0
    for path in refresh():
        print(f"rewrote the generated blocks of {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
