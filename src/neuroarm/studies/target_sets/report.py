"""target_sets.md, target_sets.csv and target_sets.png: the target-set study, with its rule
as committed before its runs (``src/neuroarm/data/target_sets_rule.md``); and for the
README's block, target_sets_summary.csv (the scores and what matters per outcome) and
target_sets_effects.csv (the standardized effects)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns

from neuroarm.runs.atomic_files import write_text
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.readings.labels import runs_label
from neuroarm.studies.target_sets.features import FEATURE_LABELS
from neuroarm.studies.target_sets.measure import (
    N_SETS,
    NOTHING_MATTERS,
    OUTCOME_LABELS,
    OUTCOMES,
    all_in,
    effects,
    held_out_scores,
    importances,
    matters,
    study_frame,
)
from neuroarm.viz.figures import wrapped

PROTOCOL = {"reading": "reading", "precision": "precision", "n_targets": "targets per set",
            "network_seed": "network seed", "train_cycles": "training cycles",
            "test_tasks": "test tasks"}  # fmt: skip


def protocol_label(frame: pd.DataFrame) -> str:
    """What the runs of ``frame`` (:func:`~neuroarm.studies.target_sets.measure.study_frame`) ran
    under, read from their records (:data:`PROTOCOL`)."""
    return runs_label(frame, PROTOCOL)


def shown_feature(mine: pd.DataFrame, kept: list[str]) -> tuple[str, str]:
    """The feature an outcome's panel plots, and why: of the features the rule keeps, the
    one with the largest |standardized coefficient|; where it keeps none, the largest of
    all, said to be shown to matter by nothing."""
    pool = mine[mine.feature.isin(kept)] if kept else mine
    row = pool.loc[pool.coefficient.abs().idxmax()]
    if kept:
        return row.feature, "kept by the rule: " + ", ".join(kept)
    return (
        row.feature,
        f"nothing shown to matter (largest |coefficient|, Holm p = {row['p (Holm)']:.2g})",
    )


def figure(
    frame: pd.DataFrame, effect_rows: pd.DataFrame, chosen: dict[str, list[str]]
) -> plt.Figure:
    """Each outcome against the feature :func:`shown_feature` picks, in words and units,
    with a least-squares line; the title says what the runs ran under
    (:func:`protocol_label`)."""
    fig, axes = plt.subplots(1, len(OUTCOMES), figsize=(4 * len(OUTCOMES), 3.8))
    for axis, outcome in zip(axes, OUTCOMES, strict=True):
        mine = effect_rows[effect_rows.outcome == outcome] if not effect_rows.empty else effect_rows
        axis.set_ylabel(OUTCOME_LABELS[outcome])
        if mine.empty or outcome not in chosen:
            axis.text(
                0.5, 0.5, "not judged yet", ha="center", va="center", transform=axis.transAxes
            )
            continue
        feature, why = shown_feature(mine, chosen[outcome])
        sns.regplot(x=frame[feature], y=frame[outcome], ax=axis, ci=None,
                    scatter_kws={"s": 10}, line_kws={"color": "black", "linewidth": 1})  # fmt: skip
        axis.set(xlabel=FEATURE_LABELS[feature], ylabel=OUTCOME_LABELS[outcome])
        axis.set_title(wrapped(why, 40), fontsize=8)
    fig.suptitle(
        wrapped(f"Target sets ({len(frame)} of {N_SETS}): each outcome against the feature "
                f"the rule keeps (else the strongest); {protocol_label(frame)}", 150),
        fontsize=9,
    )  # fmt: skip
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
    summary, chosen = pd.DataFrame(columns=SUMMARY_COLUMNS), {}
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
    fig = figure(frame, effect_rows, chosen)
    fig.savefig(out / "target_sets.png", dpi=120)
    plt.close(fig)
    return [*written, out / "target_sets.png"]
