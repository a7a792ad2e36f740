"""input_map.md and input_map.csv: the input-map rule, its pairs and its verdicts.

The report opens with the rule as committed before its runs
(``input_map_rule.md``), then gives the verdict of each number over all
pairs and within each reading, and every pair's numbers.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.input_map.measure import NUMBERS, RULE_SEEDS, judgements, pairs

EXPECTED_PAIRS = 2 * 3 * len(RULE_SEEDS)  # readings x conditions x seeds


def shown_judgement(row: pd.Series, new: str = "sct", old: str = "tfww") -> dict[str, Any]:
    """One judgement as the report's table shows it, ``new`` against ``old``: means in %,
    reach rates in points."""
    kind, _ = NUMBERS[row.number]
    scale, unit = (100.0, "%") if kind == "relative" else (1.0, " points")
    interval = f"{scale * row.low:+.1f} to {scale * row.high:+.1f}{unit}" if row.n >= 2 else "n < 2"
    return {
        "scope": row.scope,
        "number": row.number,
        "pairs": row.n,
        f"mean {new} - {old}": f"{scale * row['mean']:+.1f}{unit}" if row.n else "",
        "95% CI": interval,
        f"{new} lower in": f"{row.lower} of {row.n}",
        "verdict": row.verdict,
    }


def report(frame: pd.DataFrame, left_out: list[str]) -> str:
    provisional = "" if len(frame) >= EXPECTED_PAIRS else " Not complete: verdicts provisional."
    parts = [
        "# The input map: sct (the reference's) against tfww (the earlier records)\n",
        rule_text("input_map", "input_map_rule.md"),
        f"\nComplete pairs: {len(frame)} of {EXPECTED_PAIRS}.{provisional}\n",
    ]
    if left_out:
        parts.append("Left out: " + "; ".join(left_out) + ".\n")
    if frame.empty:
        return "\n".join([*parts, "Not run yet.\n"])
    verdicts = judgements(frame)
    parts += [
        "## Verdicts\n",
        markdown(pd.DataFrame([shown_judgement(r) for _, r in verdicts.iterrows()])),
    ]
    columns = ["reading", "condition", "seed",
               *[f"{n}: {side}" for n in NUMBERS for side in ("sct", "tfww")]]  # fmt: skip
    shown = frame[columns].round(1)
    parts += ["\n## Every pair\n", markdown(shown), "",
              "Run directories: `sct_run` and `tfww_run` in `input_map.csv`."]  # fmt: skip
    return "\n".join(parts) + "\n"


def write(settings: Any, out: Path) -> list[Path]:
    frame, left_out = pairs(settings.results_root)
    return [
        write_text(out / "input_map.md", report(frame, left_out)),
        write_text(out / "input_map.csv", frame.to_csv(index=False)),
    ]
