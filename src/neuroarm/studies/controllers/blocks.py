"""The controller comparison's generated block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.studies.common.inputs import DEFAULT_SCALING
from neuroarm.studies.controllers.measure import CONTROLLERS, comparison_words, seeds_label

CALIBRATE = "calibrate"


def controllers(root: Path) -> str:
    """What the SNN buys, one line per reading and scale on the default input, from
    controllers.csv: each controller's reach rate (each seed's beside where there were
    several) and test mean, :func:`comparison_words`' sentence, and the SNN of the clipped
    input at the same reading and scale, where it was run, with the sentence it gave."""
    path = root / "paper_figures" / "controllers.csv"
    frame = (
        pd.read_csv(path, dtype={"seeds": str, "reached_pct_by_seed": str})
        if path.exists() and path.stat().st_size > 1
        else pd.DataFrame()
    )
    if frame.empty:
        return "The controller comparison: not run yet.\n"
    snn = frame[frame.controller == CONTROLLERS["network"]]
    lines = []
    for row in snn[snn.input_scaling == DEFAULT_SCALING].itertuples():
        same = frame[(frame.reading == row.reading) & (frame.scale == row.scale)]
        by = {r.controller: r for r in same.itertuples()}
        integral, pd_only = by.get(CONTROLLERS["integral"]), by.get(CONTROLLERS["none"])
        parts = [f"the SNN {_outcome(row)}"]
        if integral is not None:
            parts.append(f"the integral term {_outcome(integral)}")
        if pd_only is not None:
            parts.append(f"PD only {pd_only.reached_pct:.1f}%")
        line = f"- {row.reading}, {row.scale} ({seeds_label(row.seeds)}): " + "; ".join(parts)
        line += "; " + comparison_words(integral, row) if integral is not None else "."
        clipped = _clipped(snn, row)
        if clipped is not None:
            line += f" On the clipped input the SNN had {_outcome(clipped)}"
            line += (": " + comparison_words(integral, clipped)) if integral is not None else "."
        lines.append(line)
    return "\n".join(lines) + "\n" if lines else "The controller comparison: not run yet.\n"


def _outcome(row) -> str:
    """'98.1% reached (by seed ...), test mean 409 steps'."""
    by_seed = f" (by seed {row.reached_pct_by_seed})" if "," in str(row.seeds) else ""
    return f"{row.reached_pct:.1f}% reached{by_seed}, test mean {row.test_mean:.0f} steps"


def _clipped(snn: pd.DataFrame, row):
    """The SNN row of the calibrated, clipped input whose reading is ``row``'s plus its
    scaling (and map) marks, at the same scale and seeds; None where it was not run."""
    found = snn[
        (snn.input_scaling == CALIBRATE)
        & (snn.scale == row.scale)
        & (snn.seeds == row.seeds)
        & snn.reading.str.startswith(f"{row.reading} / scaling {CALIBRATE}")
    ]
    return next(found.itertuples(), None)
