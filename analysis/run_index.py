"""Write runs/index.csv: one row per committed run record, saying what it is.

python analysis/run_index.py [RESULTS_ROOT]     # default: runs
"""

import sys
from pathlib import Path

from neuroarm.startup import interrupt_at_ctrl_c, leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

from neuroarm.studies.common.catalogue import write_index


def main() -> int:
    interrupt_at_ctrl_c()
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("runs")
    print(f"wrote {write_index(root)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
