"""The readings study's hold-out block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.settings import reading_folders


def holdout(root: Path) -> str:
    """The hold-out's 13 numbers reproduced: on seed 0 (the readings study's hold-out runs,
    which chose the default on the earlier map) and pooled over the grid's seeds, for
    every paper reading (the reference's map and the earlier one)."""
    figures = root / "paper_figures"
    seed0 = pd.read_csv(figures / "readings_holdout.csv")
    names = [c.removesuffix(": verdict") for c in seed0.columns if c.endswith(": verdict")]
    first = ", ".join(
        f"{name} {int((seed0[f'{name}: verdict'] == v.REPRODUCED).sum())} of {len(seed0)}"
        for name in names
    )
    pooled = []
    folders = reading_folders(root)
    for key, folder in folders.items():
        path = figures / folder / "comparison.csv"
        if path.exists():
            rows = pd.read_csv(path)
            held = rows[rows["set"] == "hold-out"]
            seeds = held.seeds.str.extract(r"/(\d+) reproduced")[0].dropna().astype(int).max()
            pooled.append(f"`{key}` {int((held.verdict == v.REPRODUCED).sum())} of {len(held)} "
                          f"({seeds} seeds)")  # fmt: skip
    return (f"Seed 0 alone: {first}. Pooled over the seeds, with the seeds rule: "
            + ", ".join(pooled) + ".\n")  # fmt: skip
