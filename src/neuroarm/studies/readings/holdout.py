"""The readings study's hold-out (``readings_holdout_rule.md``): the 13
published numbers judged only after stage 3 chose its reading: Table 1's five numbers
and the test speed-up at 5 and 9 targets, and Fig 2's completion deficit.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from neuroarm.studies.common.comparison import Comparison, Row
from neuroarm.studies.common.experiments import published
from neuroarm.studies.readings.measure import Reading

CONFIRM = "readings_confirm"
HOLDOUT_CONDITIONS = ("fig2_n2500", "table1_t5", "table1_t9")


def holdout_rows(
    reading: Reading, published: dict, target_counts: tuple[int, ...], **args: Any
) -> list[Row]:
    """The hold-out's numbers of one reading (readings_holdout_rule.md), judged on its
    pooled verdict alone, as that rule says."""
    comparison = Comparison(reading.study(), published, **args, seeds_must_agree=False)
    return holdout_numbers(comparison, published, target_counts)


def holdout_numbers(
    comparison: Comparison, published: dict, target_counts: tuple[int, ...]
) -> list[Row]:
    """The hold-out's numbers as ``comparison`` judges them: Table 1's five numbers and
    the test speed-up at each of ``target_counts``, and Fig 2's deficit."""
    rows = [row for row in comparison.table1_rows() if int(row.id.split("_")[1]) in target_counts]
    claims = {claim["id"]: claim for claim in published["claims"]}
    rows += [comparison.speedup_row(claims["speedup_5_6_9"], n) for n in target_counts]
    rows.append(comparison.completion_deficit_row(claims["fewer_tasks_2500"]))
    return rows


def holdout_frame(readings: list[Reading], settings: Any) -> pd.DataFrame:
    """One row per hold-out number, one ``<reading>`` / ``<reading>: verdict`` column pair
    per stage 3 reading with hold-out runs."""
    table: pd.DataFrame | None = None
    for reading in readings:
        if reading.stage != CONFIRM or not set(HOLDOUT_CONDITIONS) & set(reading.conditions):
            continue
        rows = holdout_rows(
            reading, published(), settings.readings.holdout_targets,
            n_resamples=settings.n_resamples, seed=settings.seed, margin=settings.margin,
        )  # fmt: skip
        mine = pd.DataFrame(
            {
                "number": [f"{r.where}: {r.quantity}" for r in rows],
                "published": [r.published for r in rows],
                reading.name: [r.ours + (f" [CI {r.ci}]" if r.ci else "") for r in rows],
                f"{reading.name}: verdict": [r.verdict for r in rows],
            }
        )
        table = mine if table is None else table.merge(mine, on=["number", "published"])
    return pd.DataFrame() if table is None else table
