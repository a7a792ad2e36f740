"""Print a per-run, per-phase summary of the stored runs.

python analysis/summarize.py [results_root] [experiment]
"""

import sys
from pathlib import Path

from neuroarm.analysis.summary import summarize_runs

if __name__ == "__main__":
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results")
    experiment = sys.argv[2] if len(sys.argv) > 2 else None
    table = summarize_runs(root, experiment)
    if table.empty:
        sys.exit(f"no runs under {root}" + (f" for experiment {experiment}" if experiment else ""))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
