"""default_reading.md and default_reading.csv: the default reading decided again on seeds
3-9, with its rule as committed before their runs
(``default_reading_rule.md``), once under each input scaling."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.inputs import SCALING_TITLES
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.default_reading.measure import (
    EXPECTED_RUNS,
    SCALINGS,
    Judged,
    decision,
    judge,
    readings,
)


def numbers_table(judged: list[Judged]) -> pd.DataFrame:
    """One row per hold-out number: the published value, then each reading's value and
    verdict over seeds 3-9 pooled, and its seeds' verdicts."""
    first = judged[0].rows
    frame = pd.DataFrame(
        {"number": [f"{r.where}: {r.quantity}" for r in first],
         "published": [r.published for r in first]}
    )  # fmt: skip
    for j in judged:
        frame[j.key] = [f"{r.ours} ({r.verdict})" for r in j.rows]
        frame[f"{j.key}: seeds"] = [r.seeds for r in j.rows]
    return frame


def summary(judged: list[Judged]) -> pd.DataFrame:
    """One row per reading of one scaling: its score, runs finished and the decision."""
    scores = {j.key: j.score for j in judged}
    finished = sum(j.finished for j in judged)
    outcome = decision(scores, len(judged[0].rows), finished)
    return pd.DataFrame(
        [{"scaling": j.scaling, "reading": j.key, "score": j.score, "numbers": len(j.rows),
          "finished": j.finished, "runs": EXPECTED_RUNS // len(judged), "decision": outcome}
         for j in judged]
    )  # fmt: skip


def section(judged: list[Judged], table: pd.DataFrame) -> list[str]:
    """One scaling's scores, decision and 13 numbers, in markdown."""
    scaling = judged[0].scaling
    names = readings(scaling)
    lines = []
    for j in judged:
        lines.append(f"- `{j.key}` (`{names[j.key]}`): {j.score} of {len(j.rows)} reproduced; "
                     f"{j.finished} of {EXPECTED_RUNS // len(judged)} runs finished.")  # fmt: skip
        if j.diverged:
            lines.append(f"  Diverged (their numbers count as not reproduced): "
                         f"{', '.join(j.diverged)}.")  # fmt: skip
    return [
        f"\n## {SCALING_TITLES[scaling]}\n",
        "\n".join(lines) + "\n",
        f"**Decision** (`arm.input_scaling.mode={scaling}`): {table.decision.iloc[0]}.\n",
        "\n### The 13 numbers, seeds 3-9 pooled\n",
        markdown(numbers_table(judged)),
    ]


def write(settings: Any, out: Path) -> list[Path]:
    parts, tables = (
        [
            "# The default reading on unseen seeds\n",
            rule_text("default_reading", "default_reading_rule.md"),
        ],
        [],
    )
    for scaling in SCALINGS:
        judged = judge(
            settings.results_root, published(), settings.n_resamples, settings.seed,
            settings.margin, scaling,
        )  # fmt: skip
        table = summary(judged)
        parts += section(judged, table)
        tables.append(table)
    return [
        write_text(out / "default_reading.md", "\n".join(parts) + "\n"),
        write_text(out / "default_reading.csv", pd.concat(tables).to_csv(index=False)),
    ]
