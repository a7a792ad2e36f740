"""The prediction column's generated block (:mod:`neuroarm.studies.blocks`)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.studies.common.prediction import NOT_PLAUSIBLE, PLAUSIBLE, UNINFORMATIVE
from neuroarm.studies.common.reading_names import SPEC_LEVELS, map_of_reading
from neuroarm.studies.common.settings import reading_folders


def prediction(root: Path) -> str:
    """The prediction column of each comparison of a reading on the reference's input map
    (bounded_prediction_rule.md) in a line: of the published values with an interval, how
    many are a plausible draw of the method, how many are not (named, with the interval)
    and how many intervals are uninformative, with the seeds they rest on; then Fig 2's
    deficit from unpaired draws (prediction_unpaired_rule.md), where run."""
    figures = root / "paper_figures"
    names = OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings
    lines = []
    for key, folder in reading_folders(root).items():
        path = figures / folder / "comparison.csv"
        if map_of_reading(names[key]) != SPEC_LEVELS["map"] or not path.exists():
            continue
        rows = pd.read_csv(path)
        column = rows.prediction.fillna("")
        words = rf"({PLAUSIBLE}|{NOT_PLAUSIBLE}|{UNINFORMATIVE} \(\d+ seeds\)) \("
        judged = rows[column.str.match(words)]
        if judged.empty:
            lines.append(f"- `{key}`: no number has a prediction interval yet.")
            continue
        seeds = judged.prediction.str.extract(r"n=(\d+)")[0].astype(int)
        outside = judged[judged.prediction.str.startswith(NOT_PLAUSIBLE)]
        vague = judged.prediction.str.startswith(UNINFORMATIVE).sum()
        named = "; ".join(
            f"{r.where}: {r.quantity}, published {r.published}, "
            f"interval {r.prediction.removeprefix(NOT_PLAUSIBLE + ' (').removesuffix(')')}"
            for r in outside.itertuples()
        )
        plausible = len(judged) - len(outside) - vague
        lines.append(
            f"- `{key}`: of the {len(judged)} numbers with an interval "
            f"({seeds.min()}-{seeds.max()} seeds), {plausible} a plausible draw, "
            f"{vague} uninformative"
            + (f"; not a plausible draw: {named}." if named else "; none not a plausible draw.")
            + unpaired_clause(rows)
        )
    return "\n".join(lines) + "\n" if lines else "No comparison yet.\n"


def unpaired_clause(rows: pd.DataFrame) -> str:
    """' Fig 2's deficit from unpaired draws: <cell>.' where the comparison has the cell."""
    if "prediction_unpaired" not in rows:
        return ""
    cells = rows.prediction_unpaired.dropna().astype(str)
    cells = cells[cells != ""]
    if cells.empty:
        return ""
    return f" Fig 2's deficit from unpaired draws (targets apart): {cells.iloc[0]}."
