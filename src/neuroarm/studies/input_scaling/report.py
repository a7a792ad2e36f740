"""input_scaling.md and input_scaling.csv: the input-scaling rule, its runs and verdicts.

The report opens with the rule as committed before its runs
(``input_scaling_rule.md``), then gives every run's numbers and
saturation, the divergence counts, the paired verdicts over all pairs, per reading and
per condition, and the check of whether the network's size matters.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.recording.records import FINAL_STATUSES
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.input_map.report import shown_judgement
from neuroarm.studies.input_scaling.measure import (
    EXPECTED_RUNS,
    NEW,
    NUMBERS,
    OLD,
    divergence,
    judgements,
    pairs,
    rule_runs,
    runs_table,
    size_pairs,
    size_verdict,
)


def _size_section(sizes: pd.DataFrame) -> list[str]:
    parts = ["\n## Does the network's size matter? (2500 against 5000 neurons, same seed)\n"]
    if sizes.empty:
        return [*parts, "No complete pair yet.\n"]
    lines = []
    for scaling in (NEW, OLD):
        mine = sizes[sizes.scaling == scaling]
        if mine.empty:
            continue
        fractions = ", ".join(f"{f:.3f}" for f in mine.equal)
        lines.append(f"- `{scaling}`: {size_verdict(list(mine.equal))} (equal-step fractions "
                     f"{fractions}; {len(mine)} pairs)")  # fmt: skip
    shown = sizes.assign(equal=sizes.equal.round(3), within=sizes.within.round(3))
    return [*parts, "\n".join(lines) + "\n", markdown(shown)]


def report(results_root: Path) -> tuple[str, pd.DataFrame]:
    runs = rule_runs(results_root)
    table = runs_table(runs)
    frame, left_out = pairs(runs)
    n_new = len(runs)
    unfinished = table.empty or not table.status.isin(FINAL_STATUSES).all()
    provisional = " Verdicts provisional." if n_new < EXPECTED_RUNS or unfinished else ""
    parts = [
        "# The input scaling: joint_range (the new default) against calibrate (the records "
        "made before it)\n",
        rule_text("input_scaling", "input_scaling_rule.md"),
        f"\n`{NEW}` runs found: {n_new} of {EXPECTED_RUNS}; complete pairs: {len(frame)}."
        f"{provisional} Saturation of a record made before it was counted reads "
        "`unmeasured`.\n",
    ]
    if table.empty:
        return "\n".join([*parts, "Not run yet.\n"]), table
    parts += ["## Divergence\n", markdown(divergence(table))]
    if left_out:
        parts.append("\nPairs left out: " + "; ".join(left_out) + ".\n")
    if not frame.empty:
        verdicts = judgements(frame)
        shown = pd.DataFrame([shown_judgement(r, NEW, OLD) for _, r in verdicts.iterrows()])
        parts += ["\n## Verdicts\n", markdown(shown)]
    parts += _size_section(size_pairs(runs))
    columns = ["reading", "condition", "seed", "scaling", "status", *NUMBERS, "clipped_fraction",
               "saturation"]  # fmt: skip
    shown = table.reindex(columns=columns).round({n: 1 for n in NUMBERS} | {"clipped_fraction": 4})
    parts += ["\n## Every run\n", markdown(shown), "",
              "Run directories: the `run` column of `input_scaling.csv`."]  # fmt: skip
    return "\n".join(parts) + "\n", table


SUMMARY = "input_scaling_summary.md"  # the README block's text, written with the report


def write(settings: Any, out: Path) -> list[Path]:
    text, table = report(settings.results_root)
    return [
        write_text(out / "input_scaling.md", text),
        write_text(out / "input_scaling.csv", table.to_csv(index=False)),
        write_text(out / SUMMARY, summary(settings.results_root)),
    ]


LABELS = {"test_mean": "test mean", "train_mean": "training mean",
          "test_reach": "test reach rate", "train_reach": "training reach rate"}  # fmt: skip


def block(root: Path) -> str:
    """The README's block, as ``make figures`` wrote it (:data:`SUMMARY`): read, never
    computed here, so that checking the blocks takes no study's time."""
    path = root / "paper_figures" / SUMMARY
    return path.read_text() if path.exists() else "The input-scaling comparison has no run yet.\n"


def summary(results_root: Path) -> str:
    """The pooled verdicts, the divergence counts and the size check of the rule's
    records under ``results_root``."""
    runs = rule_runs(results_root)
    if not runs:
        return "The input-scaling comparison has no run yet.\n"
    frame, _ = pairs(runs)
    table = runs_table(runs)
    finished = table[table.status.isin(FINAL_STATUSES)]
    state = ("" if len(runs) == EXPECTED_RUNS and len(finished) == 2 * EXPECTED_RUNS
             else " (provisional: not every run has finished)")  # fmt: skip
    parts = []
    if not frame.empty:
        pooled = judgements(frame)
        pooled = pooled[pooled.scope == "all pairs"].set_index("number")
        for number, label in LABELS.items():
            row = pooled.loc[number]
            scale, unit = (100, "%") if NUMBERS[number][0] == "relative" else (1, " points")
            interval = (f"95% CI {scale * row.low:+.1f} to {scale * row.high:+.1f}; "
                        if row.n >= 2 else "")  # fmt: skip
            parts.append(f"{label} {scale * row['mean']:+.1f}{unit} ({interval}{row.verdict})")
    diverged = ", ".join(
        f"{scaling} {int((mine.status == 'diverged').sum())} of {len(mine)}"
        for scaling, mine in ((s, finished[finished.scaling == s]) for s in (NEW, OLD))
    )
    sizes = size_pairs(runs)
    size = "; ".join(
        f"`{s}` {size_verdict(list(sizes[sizes.scaling == s].equal))} "
        f"({int((sizes.scaling == s).sum())} pairs)"
        for s in (NEW, OLD)
    ) if not sizes.empty else "no complete pair yet"  # fmt: skip
    verdicts = (f"Over {len(frame)} complete pairs, {NEW} against {OLD}: " + ", ".join(parts)
                + ". ") if parts else ""  # fmt: skip
    return (
        f"{verdicts}Runs diverged: {diverged} finished. Does the network's size matter "
        f"(2500 against 5000 neurons, same seed, equal steps)? {size}.{state}\n"
    )
