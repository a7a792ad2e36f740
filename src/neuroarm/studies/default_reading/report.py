"""default_reading.md and default_reading.csv: the default reading decided again on seeds
3-9, with its rule as committed before their runs
(``src/neuroarm/data/default_reading_rule.md``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.runs.records import write_text
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.default_reading.measure import EXPECTED_RUNS, Judged, decision, judge
from neuroarm.studies.readings.measure import rule_text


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
    """One row per reading: its score, runs finished and the decision (README's block)."""
    scores = {j.key: j.score for j in judged}
    finished = sum(j.finished for j in judged)
    outcome = decision(scores, len(judged[0].rows), finished)
    return pd.DataFrame(
        [{"reading": j.key, "score": j.score, "numbers": len(j.rows), "finished": j.finished,
          "runs": EXPECTED_RUNS // len(judged), "decision": outcome} for j in judged]
    )  # fmt: skip


def write(settings: Any, out: Path) -> list[Path]:
    judged = judge(
        settings.results_root, published(), settings.n_resamples, settings.seed, settings.margin
    )
    table, lines = summary(judged), []
    for j in judged:
        lines.append(f"- `{j.key}`: {j.score} of {len(j.rows)} reproduced; "
                     f"{j.finished} of {EXPECTED_RUNS // len(judged)} runs finished.")  # fmt: skip
        if j.diverged:
            lines.append(f"  Diverged (their numbers count as not reproduced): "
                         f"{', '.join(j.diverged)}.")  # fmt: skip
    parts = [
        "# The default reading on unseen seeds\n",
        rule_text("default_reading_rule.md"),
        "\n## Scores on seeds 3-9\n",
        "\n".join(lines) + "\n",
        f"**Decision**: {table.decision.iloc[0]}.\n",
        "\n## The 13 numbers, seeds 3-9 pooled\n",
        markdown(numbers_table(judged)),
    ]
    return [
        write_text(out / "default_reading.md", "\n".join(parts) + "\n"),
        write_text(out / "default_reading.csv", table.to_csv(index=False)),
    ]
