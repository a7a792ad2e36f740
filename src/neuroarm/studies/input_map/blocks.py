"""The input-map study's generated block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.studies.input_map.measure import judgements


def input_map(root: Path) -> str:
    """The input-map rule's pooled verdicts (paper_figures/input_map.csv)."""
    path = root / "paper_figures" / "input_map.csv"
    frame = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if frame.empty:
        return "The input-map comparison has no complete pair yet.\n"
    pooled = judgements(frame)
    pooled = pooled[pooled.scope == "all pairs"].set_index("number")
    parts = []
    for number, label in (
        ("test_mean", "test mean"),
        ("train_mean", "training mean"),
        ("test_reach", "test reach rate"),
        ("train_reach", "training reach rate"),
    ):
        row = pooled.loc[number]
        scale, unit = (100, "%") if number.endswith("mean") else (1, " points")
        parts.append(f"{label} {scale * row['mean']:+.1f}{unit} (95% CI {scale * row.low:+.1f} "
                     f"to {scale * row.high:+.1f}; {row.verdict})")  # fmt: skip
    n = int(pooled.loc["test_mean"].n)
    return f"Over {n} pairs (of 18), sct against tfww: " + ", ".join(parts) + ".\n"
