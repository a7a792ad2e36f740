"""The variance study's generated block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.studies.variance.measure import NETWORK, TARGETS, components, paper_half_width
from neuroarm.studies.variance.report import EXPECTED, complete_readings, design_counts

VARIANCE_NUMBERS = {"test_mean": "test mean", "train_mean": "training mean"}


def variance(root: Path) -> str:
    """The variance components (variance_rule.md) per reading, from variance.csv's runs:
    for each number the ratio s2_targets / s2_network with its 95% F interval, the
    targets' share and the rule's verdict, and one new draw's sd against the paper's mean
    Table 1 CI half-width; a reading whose designs are not complete is counted, not judged."""
    path = root / "paper_figures" / "variance.csv"
    frame = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if frame.empty:
        return "Variance components: not run yet.\n"
    keys = {name: key for key, name in OmegaConf.load(root / "conf" / "analysis.yaml")
            .paper_readings.items()}  # fmt: skip
    counts, half = design_counts(frame), paper_half_width()
    complete, found = complete_readings(counts), components(frame)
    lines = []
    for name in sorted({reading for reading, _ in counts}):
        label = f"`{keys.get(name, name)}`"
        runs = ", ".join(f"{design} {counts[name, design]} of {EXPECTED}"
                         for design in (NETWORK, TARGETS))  # fmt: skip
        if name not in complete:
            lines.append(f"- {label}: {runs}; judged once both designs are complete.")
            continue
        parts = [
            f"{VARIANCE_NUMBERS[c.number]}: s2 targets / s2 network {c.ratio.value:.2f} "
            f"[{c.ratio.low:.2f}, {c.ratio.high:.2f}], targets' share {c.share_targets:.2f}, "
            f"{c.verdict}; one new draw's sd {c.draw_sd:.0f} steps, "
            f"{c.draw_sd / half:.1f} x the paper's mean CI half-width ({half:.1f} steps)"
            for c in found
            if c.reading == name
        ]
        lines.append(f"- {label} ({runs}): " + "; ".join(parts) + ".")
    return "\n".join(lines) + "\n"
