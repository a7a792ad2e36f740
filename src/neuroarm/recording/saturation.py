"""How often a run's network saw a saturated input, and whether that makes the run
"input saturated".

Each task records the fraction of its steps whose scaled input had any unit-cube
coordinate clipped (``input_clipped_fraction``) and a joint angle's coordinate clipped
(``angle_clipped_fraction``; :mod:`neuroarm.adaptation.scaling`). Over a run, each is
weighted by the tasks' steps:

    run fraction = sum_k fraction_k * steps_k / sum_k steps_k

A run is input saturated when its ``input_clipped_fraction`` is above
:data:`SATURATION_THRESHOLD`, the threshold fixed by the input-scaling rule
(``src/neuroarm/studies/input_scaling/input_scaling_rule.md``) before any of its runs. A record made
before the columns existed is "unmeasured".
"""

from __future__ import annotations

import math
from collections import Counter

import pandas as pd

SATURATION_THRESHOLD = 0.05  # of a run's network steps, with any coordinate clipped
# the task columns (tasks.parquet): any coordinate clipped, a joint angle's clipped
SATURATION_COLUMNS = ("input_clipped_fraction", "angle_clipped_fraction")
SATURATED, NOT_SATURATED, UNMEASURED = "input saturated", "not saturated", "unmeasured"


def run_saturation(tasks: pd.DataFrame) -> dict[str, float | str]:
    """The run's step-weighted clipped fractions and its label (SATURATED,
    NOT_SATURATED or UNMEASURED, the last for a table without the columns or a run
    without a scaled input)."""
    fractions = {}
    for column in SATURATION_COLUMNS:
        if column not in tasks.columns or tasks[column].isna().all() or not len(tasks):
            return {"label": UNMEASURED}
        fractions[column] = float((tasks[column] * tasks.steps).sum() / tasks.steps.sum())
    return {**fractions, "label": saturation_label(fractions["input_clipped_fraction"])}


def saturation_label(input_clipped_fraction: float | None) -> str:
    """SATURATED above :data:`SATURATION_THRESHOLD`, NOT_SATURATED at or below it,
    UNMEASURED for None or NaN."""
    if input_clipped_fraction is None or math.isnan(input_clipped_fraction):
        return UNMEASURED
    return SATURATED if input_clipped_fraction > SATURATION_THRESHOLD else NOT_SATURATED


def saturation_words(saturation: dict[str, float | str]) -> str:
    """The ``done:`` line's clause of :func:`run_saturation`'s result: empty without a
    scaled input, else e.g. ``; input clipped on 0.3% of steps (angles 0.0%): not
    saturated``."""
    if saturation["label"] == UNMEASURED:
        return ""
    return (
        f"; input clipped on {100 * saturation['input_clipped_fraction']:.1f}% of steps "
        f"(angles {100 * saturation['angle_clipped_fraction']:.1f}%): {saturation['label']}"
    )


SCALING_WORDS = {
    "joint_range": "joint_range",
    "calibrate": "calibrate (fitted to a PD visit, then clipped)",
    "fixed": "fixed (the reference example's values, clipped)",
}


def input_line(runs: list[tuple[str, str]]) -> str:
    """One line saying which input scaling and saturation a report's runs had, from
    (scaling mode, saturation label) per run: e.g. ``Input scaling of these runs:
    calibrate (fitted to a PD visit, then clipped), 44 runs (44 unmeasured).``"""
    if not runs:
        return ""
    counts = Counter(runs)
    parts = []
    for mode in sorted({mode for mode, _ in runs}):
        labels = {label: k for (m, label), k in counts.items() if m == mode}
        n = sum(labels.values())
        kinds = ", ".join(f"{k} {label}" for label, k in sorted(labels.items()))
        parts.append(f"{SCALING_WORDS.get(mode, mode)}, {n} runs ({kinds})")
    return f"Input scaling of these runs: {'; '.join(parts)}.\n"
