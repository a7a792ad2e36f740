"""Whether two runs computed the same tasks: their task tables, all but the wall time.

python analysis/same_record.py runs/<experiment>/<run> /tmp/rerun/<experiment>/<run>

Rerun a committed record's config into another results root (``reuse=false``) and
compare: the same code and config on a machine of the same kind give the same tasks bit
for bit. Exit status 0 when they are the same, 1 (one line per differing column) when not,
4 (one line) when either record cannot be read.
"""

import argparse
import sys
from pathlib import Path

from neuroarm.startup import interrupt_at_ctrl_c, leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

from neuroarm.cli import EXIT_DAMAGED_RECORD
from neuroarm.recording.records import DamagedRecord, load_tasks
from neuroarm.recording.same_tasks import task_differences


def main() -> int:
    interrupt_at_ctrl_c()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ours", type=Path)
    parser.add_argument("theirs", type=Path)
    args = parser.parse_args()
    try:
        differences = task_differences(load_tasks(args.ours), load_tasks(args.theirs))
    except DamagedRecord as error:
        print(f"neuroarm: same_record: {error}", file=sys.stderr)
        return EXIT_DAMAGED_RECORD
    for line in differences:
        print(line)
    if not differences:
        print(f"the same tasks: {args.ours} and {args.theirs} (all columns but wall_s)")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
