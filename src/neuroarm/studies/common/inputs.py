"""The network inputs a study's records can have, and how a report names them apart.

Every study made before ``joint_range`` became the default ran on the calibrated,
clipped input scaling, whose input became a constant within a few tasks. A study whose
records span both applies its rule to each input's records on their own, and reports
them in :data:`INPUT_SCALINGS`' order, the default first, never pooled.
"""

from __future__ import annotations

import pandas as pd

from neuroarm.studies.common.reading_names import SPEC_LEVELS

DEFAULT_SCALING = SPEC_LEVELS["scaling"]
INPUT_SCALINGS = (DEFAULT_SCALING, "calibrate")
# how a report introduces each input's section
SCALING_TITLES = {
    "joint_range": "Under the joint_range scaling (the default input)",
    "calibrate": "Under the calibrated, clipped scaling (earlier records; the network's "
    "input became a constant within a few tasks)",
}
# the same, inside a sentence
SCALING_PHRASES = {
    "joint_range": "on the default input (joint_range)",
    "calibrate": "on the calibrated, clipped input (earlier records)",
}


def reported_scalings(scalings: pd.Series) -> list[str]:
    """The inputs a report has a section for: the default always (its runs may not be in
    yet), then each other input some record has, in :data:`INPUT_SCALINGS`' order. A
    scaling outside that list (``fixed``) is refused: no rule here names it."""
    found = set(scalings)
    unnamed = found - set(INPUT_SCALINGS)
    if unnamed:
        raise ValueError(f"records on an input no report names: {', '.join(sorted(unnamed))}")
    return [s for s in INPUT_SCALINGS if s == DEFAULT_SCALING or s in found]


def rows_on(frame: pd.DataFrame, scaling: str) -> pd.DataFrame:
    """The rows of ``frame`` (a ``scaling`` column) on the input ``scaling``; an empty
    frame, which may have no columns, as it is."""
    return frame[frame.scaling == scaling] if not frame.empty else frame


def stacked(frames: list[tuple[str, pd.DataFrame]], empty: pd.DataFrame) -> pd.DataFrame:
    """The non-empty frames of ``(scaling, frame)`` pairs, each with a ``scaling`` column,
    one under the other; ``empty`` where every frame is empty."""
    tagged = [frame.assign(scaling=scaling) for scaling, frame in frames if not frame.empty]
    return pd.concat(tagged) if tagged else empty
