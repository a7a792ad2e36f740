"""Say whether every file under paper_figures/ is what make figures would write now.

python analysis/check_figures.py                 # paper_figures/ (make figures-check)
python analysis/check_figures.py elsewhere/ results_root=results   # another output folder

Each study's sources file (paper_figures/sources/<study>.json, written by make figures)
names the records it read, the folders it listed, its code, its outputs and the analysis
settings it was written under, each with a digest; this compares them with the files and
the settings as they are now (conf/analysis.yaml with the overrides given, as make figures
composes it: results_root=runs unless told), without running a study, and exits 1 naming
every stale study and why (a new record, an edited file, changed code, other settings).
"""

import argparse
import sys
from pathlib import Path

from hydra import compose, initialize_config_dir

from neuroarm.startup import leave_at_ctrl_c

leave_at_ctrl_c()

from neuroarm.studies.common.settings import AnalysisSettings
from neuroarm.studies.registry import stale

CONF = Path(__file__).resolve().parents[1] / "conf"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", nargs="?", default="paper_figures", type=Path)
    parser.add_argument("overrides", nargs="*", help="as make figures was given them "
                        "(default: results_root=runs, as make figures' RESULTS)")  # fmt: skip
    args = parser.parse_args()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("analysis", ["results_root=runs", *args.overrides, f"out_dir={args.out_dir}"])
    found = stale(args.out_dir, AnalysisSettings.from_config(cfg))
    for line in found:
        print(f"neuroarm: stale: {line}", file=sys.stderr)
    if found:
        print("neuroarm: run make figures to write them anew", file=sys.stderr)
        return 1
    print(f"{args.out_dir}: every file is what make figures would write now")
    return 0


if __name__ == "__main__":
    sys.exit(main())
