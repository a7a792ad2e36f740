"""The learning study's generated block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.studies.common.reading_names import SPEC_LEVELS, map_of_reading


def learning(root: Path) -> str:
    """Fig 4's paper-style and matched speed-ups and the split's rest, per reading on the
    reference's input map (learning.md has the earlier map's too)."""
    path = root / "paper_figures" / "learning.csv"
    if not path.exists():
        return "Not run yet.\n"
    frame = pd.read_csv(path)
    reference_map = frame.reading.map(map_of_reading) == SPEC_LEVELS["map"]
    fig4 = frame[(frame.experiment == "fig4_target_count") & reference_map]
    lines = ["| reading | runs | paper-style speed-up [%] | matched speed-up [%] | rest [%] |",
             "|---|---|---|---|---|"]  # fmt: skip
    for _, row in fig4.iterrows():
        cells = [
            row["paper-style speed-up [%]"],
            row["matched speed-up [%]"],
            row["split: rest [%]"],
        ]
        lines.append(f"| {row.reading} | {row.runs} | " + " | ".join(map(str, cells)) + " |")
    return "\n".join(lines) + "\n"
