"""The default-reading study's generated block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd


def default_reading(root: Path) -> str:
    """The default-reading rule on seeds 3-9 under each input scaling: each reading's
    score and the decision (from default_reading.csv)."""
    path = root / "paper_figures" / "default_reading.csv"
    if not path.exists():
        return "Seeds 3-9: not run yet.\n"
    frame = pd.read_csv(path)
    lines = []
    for scaling, rows in frame.groupby("scaling", sort=False):
        scores = ", ".join(
            f"`{row.reading}` {row.score} of {row.numbers} ({row.finished} of {row.runs} runs)"
            for row in rows.itertuples()
        )
        lines.append(f"- `{scaling}`, seeds 3-9: {scores}; {rows.decision.iloc[0]}.")
    return "\n".join(lines) + "\n"
