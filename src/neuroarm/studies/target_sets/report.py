"""target_sets.md, target_sets.csv and target_sets.png: the target-set study, with its rule
as committed before its runs (``src/neuroarm/data/target_sets_rule.md``); and for the
README's block, target_sets_summary.csv (the scores and what matters per outcome) and
target_sets_effects.csv (the standardized effects)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd

from neuroarm.runs.records import write_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.readings.labels import runs_label
from neuroarm.studies.readings.measure import rule_text
from neuroarm.studies.target_sets.measure import (
    N_SETS,
    NOTHING_MATTERS,
    OUTCOMES,
    all_in,
    effects,
    held_out_scores,
    importances,
    matters,
    study_frame,
)

PROTOCOL = {"reading": "reading", "precision": "precision", "n_targets": "targets per set",
            "network_seed": "network seed", "train_cycles": "training cycles",
            "test_tasks": "test tasks"}  # fmt: skip


def protocol_label(frame: pd.DataFrame) -> str:
    """What the runs of ``frame`` (:func:`~neuroarm.studies.target_sets.measure.study_frame`) ran
    under, read from their records (:data:`PROTOCOL`)."""
    return runs_label(frame, PROTOCOL)


def figure(frame: pd.DataFrame, effect_rows: pd.DataFrame) -> plt.Figure:
    """Each outcome against its strongest feature (largest |standardized coefficient|);
    the title says what the runs ran under (:func:`protocol_label`)."""
    fig, axes = plt.subplots(1, len(OUTCOMES), figsize=(4 * len(OUTCOMES), 3.4))
    for axis, outcome in zip(axes, OUTCOMES, strict=True):
        mine = effect_rows[effect_rows.outcome == outcome] if not effect_rows.empty else effect_rows
        if mine.empty:
            axis.text(0.5, 0.5, "not run yet", ha="center", va="center", transform=axis.transAxes)
            continue
        strongest = mine.loc[mine.coefficient.abs().idxmax(), "feature"]
        axis.scatter(frame[strongest], frame[outcome], s=10)
        axis.set(xlabel=strongest, ylabel=outcome)
    fig.suptitle(
        f"Target sets ({len(frame)} of {N_SETS}): each outcome against its "
        f"strongest feature; {protocol_label(frame)}",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


# per outcome: the linear model's held-out R^2 and permutation p, the forest's, and the
# features that matter by the rule (comma-separated, or NOTHING_MATTERS)
SUMMARY_COLUMNS = ["outcome", "held_out_r2", "baseline_p", "forest_r2", "forest_p", "matters"]


def write(settings: Any, out: Path) -> list[Path]:
    frame, left_out = study_frame(settings.results_root)
    parts = ["# What makes a target set learn faster?\n", rule_text("target_sets_rule.md"),
             f"\nRuns: {len(frame) + len(left_out)} of {N_SETS} finished."]  # fmt: skip
    if left_out:
        parts.append("Left out (diverged): " + ", ".join(left_out) + ".")
    effect_rows = effects(frame) if len(frame) > 10 else pd.DataFrame()
    summary = pd.DataFrame(columns=SUMMARY_COLUMNS)
    if not all_in(frame, left_out):
        parts.append(" Not complete: nothing is judged before every run is in.\n")
    elif not frame.empty:
        found = held_out_scores(frame)
        scores = pd.DataFrame([s.__dict__ for s in found])
        chosen = matters(found, effect_rows)
        forests = {s.outcome: s for s in found if s.model == "forest"}
        summary = pd.DataFrame(
            [{"outcome": s.outcome, "held_out_r2": s.r2, "baseline_p": s.p,
              "forest_r2": forests[s.outcome].r2, "forest_p": forests[s.outcome].p,
              "matters": ", ".join(chosen.get(s.outcome, [])) or NOTHING_MATTERS}
             for s in found if s.model == "linear"],
            columns=SUMMARY_COLUMNS,
        )  # fmt: skip
        parts += ["\n## Held-out R^2 against the permutation baseline\n", markdown(scores),
                  "\n## Effects (standardized, all runs, HC3)\n", markdown(effect_rows),
                  "\n## The forest's permutation importance (judging half)\n",
                  markdown(importances(frame)), "\n## What matters, by the rule\n"]  # fmt: skip
        for outcome in OUTCOMES:
            names = chosen.get(outcome, [])
            parts.append(f"- {outcome}: " + (", ".join(names) if names else NOTHING_MATTERS))
    written = [
        write_text(out / "target_sets.md", "\n".join(parts) + "\n"),
        write_text(out / "target_sets.csv", frame.to_csv(index=False)),
        write_text(out / "target_sets_summary.csv", summary.to_csv(index=False)),
        write_text(out / "target_sets_effects.csv", effect_rows.to_csv(index=False)),
    ]
    fig = figure(frame, effect_rows)
    fig.savefig(out / "target_sets.png", dpi=120)
    plt.close(fig)
    return [*written, out / "target_sets.png"]
