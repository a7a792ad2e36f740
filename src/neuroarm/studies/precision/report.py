"""precision.md and precision.csv: 32 bits against 64, one section per reading, the
default reading's first (:mod:`neuroarm.studies.precision.measure`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.labels import with_map
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.precision.measure import (
    PAPER_SCALE,
    equivalence,
    paired,
    runs_by_precision,
)
from neuroarm.viz.figures import seeds_label

PAPER_SCALE_NOTE = (
    "`python reproduce/run.py -m experiment_name=precision_paper adaptation.precision=64,32 "
    "seed=0,1,2`. One run per precision and seed: the tasks of a run are not independent "
    "(they share one learning network), so the KS p here overstates the evidence; set the "
    "difference beside the seed-to-seed spread of the same condition (`table1.md`, "
    "`comparison.md`)."
)


def paper_scale_heading(runs: dict[int, dict[int, pd.DataFrame]]) -> str:
    """The paper-scale section's heading, naming the seeds both precisions have:
    "(the default run, seed 0)" or "(the default run, seeds 0-2)"."""
    seeds = sorted(set(runs.get(64, {})) & set(runs.get(32, {})))
    return f"### At the paper's scale (the default run, {seeds_label(seeds)})"


def ordered(readings: list[str], default: str | None) -> list[str]:
    """The readings in report order: the default reading first, then by name."""
    return sorted(readings, key=lambda name: (name != default, name))


def write(settings: Any, out: Path) -> list[Path]:
    """precision.md and precision.csv from the runs under ``settings.results_root``."""
    quick = runs_by_precision(settings.results_root)
    at_scale = runs_by_precision(settings.results_root, PAPER_SCALE)
    default = next(iter(settings.paper_readings.values()), None)
    lines = [
        "# 32 bits against 64: the same science? (`+experiment=precision`)",
        "",
        "The default run's conditions at quick scale, the same seeds at both precisions "
        "(`adaptation.precision`), seeds pooled; a timeout counts as 2000 steps. Each "
        "reading (its input map and input scaling among its factors) is compared apart.",
        "",
    ]
    tables = []
    for reading in ordered([r for r in quick if paired(quick[r])], default):
        shown = with_map(reading) + (" (the default reading)" if reading == default else "")
        table = equivalence(quick[reading], settings.n_resamples, settings.seed)
        lines += [f"## {shown}", "", markdown(table), ""]
        tables.append(table.assign(reading=reading, scale="quick"))
        if reading in at_scale and paired(at_scale[reading]):
            paper = equivalence(at_scale[reading], settings.n_resamples, settings.seed)
            lines += [paper_scale_heading(at_scale[reading]), "",
                      PAPER_SCALE_NOTE, "", markdown(paper), ""]  # fmt: skip
            tables.append(paper.assign(reading=reading, scale="paper"))
    if not tables:
        lines.append("Not run yet: `python reproduce/run.py -m +experiment=precision`.")
        return [write_text(out / "precision.md", "\n".join(lines) + "\n")]
    return [
        write_text(out / "precision.md", "\n".join(lines) + "\n"),
        write_text(out / "precision.csv", pd.concat(tables).to_csv(index=False)),
    ]
