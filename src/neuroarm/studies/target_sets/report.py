"""target_sets.md, target_sets.csv and target_sets.png: the target-set study, with its rule
as committed before its runs (``target_sets_rule.md``); and for the
README's block, target_sets_summary.csv (the scores and what matters per outcome) and
target_sets_effects.csv (the standardized effects)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from statsmodels.stats.outliers_influence import variance_inflation_factor

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.inputs import SCALING_TITLES, reported_scalings, rows_on, stacked
from neuroarm.studies.common.labels import runs_label
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.target_sets.features import FEATURE_LABELS, FEATURES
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


def shown_feature(
    mine: pd.DataFrame, kept: list[str], frame: pd.DataFrame, linear_p: float
) -> tuple[str, str]:
    """The feature an outcome's panel plots, and why: of the features the rule keeps, the
    one with the largest |standardized coefficient|; where it keeps none, the largest of
    all, with the part of the rule it fails. Either the nine features together predict
    the held-out half no better than chance (``linear_p``, the linear model's
    permutation p), or the feature's trend is shared with others it moves with: its
    coefficient with them held fixed has a Holm p of at least 0.05, and its variance
    inflation factor over ``frame``'s features says how much it moves with them."""
    pool = mine[mine.feature.isin(kept)] if kept else mine
    row = pool.loc[pool.coefficient.abs().idxmax()]
    if kept:
        return row.feature, "kept by the rule: " + ", ".join(kept)
    if linear_p >= 0.05:
        return row.feature, (
            "nothing shown to matter: the features together predict the held-out sets no "
            f"better than chance (permutation p = {linear_p:.2g})"
        )
    return row.feature, (
        f"nothing shown to matter alone: with the other features held fixed, Holm p = "
        f"{row['p (Holm)']:.2g}; it moves with them (VIF {inflation(frame, row.feature):.0f})"
    )


def inflation(frame: pd.DataFrame, feature: str) -> float:
    """The variance inflation factor of ``feature`` among :data:`FEATURES` in ``frame``:
    1 / (1 - R^2) of it regressed on the others (statsmodels)."""
    data = frame[list(FEATURES)].dropna()
    design = np.column_stack([np.ones(len(data)), data.to_numpy(float)])
    return float(variance_inflation_factor(design, 1 + list(FEATURES).index(feature)))


@dataclass(frozen=True)
class Judged:
    """The rule applied to one input scaling's runs: its rows (:func:`study_frame`), the
    runs left out, and once every run is in, the held-out scores, the effects, what
    matters per outcome and the summary (:data:`SUMMARY_COLUMNS`)."""

    scaling: str
    frame: pd.DataFrame
    left_out: list[str]
    scores: list = field(default_factory=list)
    effects: pd.DataFrame = field(default_factory=pd.DataFrame)
    chosen: dict[str, list[str]] = field(default_factory=dict)
    summary: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(columns=SUMMARY_COLUMNS))


# per outcome: the linear model's held-out R^2 and permutation p, the forest's, and the
# features that matter by the rule (comma-separated, or NOTHING_MATTERS)
SUMMARY_COLUMNS = ["outcome", "held_out_r2", "baseline_p", "forest_r2", "forest_p", "matters"]


def judge(scaling: str, frame: pd.DataFrame, left_out: list[str]) -> Judged:
    """The rule on one input's runs; nothing judged before all ``N_SETS`` are in."""
    effect_rows = effects(frame) if len(frame) > 10 else pd.DataFrame()
    if not all_in(frame, left_out) or frame.empty:
        return Judged(scaling, frame, left_out, effects=effect_rows)
    found = held_out_scores(frame)
    chosen = matters(found, effect_rows)
    forests = {s.outcome: s for s in found if s.model == "forest"}
    summary = pd.DataFrame(
        [{"outcome": s.outcome, "held_out_r2": s.r2, "baseline_p": s.p,
          "forest_r2": forests[s.outcome].r2, "forest_p": forests[s.outcome].p,
          "matters": ", ".join(chosen.get(s.outcome, [])) or NOTHING_MATTERS}
         for s in found if s.model == "linear"],
        columns=SUMMARY_COLUMNS,
    )  # fmt: skip
    return Judged(scaling, frame, left_out, found, effect_rows, chosen, summary)


def section(judged: Judged) -> list[str]:
    """One input's runs, scores, effects and what matters, in markdown."""
    frame, left_out = judged.frame, judged.left_out
    parts = [f"\n## {SCALING_TITLES[judged.scaling]}\n",
             f"Runs: {len(frame) + len(left_out)} of {N_SETS} finished."]  # fmt: skip
    if left_out:
        parts.append("Left out (diverged): " + ", ".join(left_out) + ".")
    if not judged.scores:
        return [*parts, " Not complete: nothing is judged before every run is in.\n"]
    scores = pd.DataFrame([s.__dict__ for s in judged.scores])
    parts += ["\n### Held-out R^2 against the permutation baseline\n", markdown(scores),
              "\n### Effects (standardized, all runs, HC3)\n", markdown(judged.effects),
              "\n### The forest's permutation importance (judging half)\n",
              markdown(importances(frame)), "\n### What matters, by the rule\n"]  # fmt: skip
    for outcome in OUTCOMES:
        names = judged.chosen.get(outcome, [])
        parts.append(f"- {outcome}: " + (", ".join(names) if names else NOTHING_MATTERS))
    return parts


def figure(sections: list[Judged]) -> plt.Figure:
    """One row per input scaling: each outcome against the feature :func:`shown_feature`
    picks, in words and units, with a least-squares line; each row's title says which
    input and what its runs ran under (:func:`protocol_label`)."""
    fig = plt.figure(figsize=(4 * len(OUTCOMES), 4.2 * len(sections)), layout="constrained")
    rows = fig.subfigures(len(sections), 1, squeeze=False)[:, 0]
    for row, judged in zip(rows, sections, strict=True):
        frame, effect_rows = judged.frame, judged.effects
        row.suptitle(wrapped(f"{SCALING_TITLES[judged.scaling]}: {len(frame)} of {N_SETS} "
                             f"sets; {protocol_label(frame)}", 160), fontsize=9)  # fmt: skip
        for axis, outcome in zip(row.subplots(1, len(OUTCOMES)), OUTCOMES, strict=True):
            mine = effect_rows[effect_rows.outcome == outcome] if len(effect_rows) else effect_rows
            axis.set_ylabel(OUTCOME_LABELS[outcome])
            if mine.empty or outcome not in judged.chosen:
                axis.set(xticks=[], yticks=[])
                axis.text(0.5, 0.5, "not judged yet", ha="center", va="center",
                          transform=axis.transAxes)  # fmt: skip
                continue
            linear = [x.p for x in judged.scores if x.outcome == outcome and x.model == "linear"]
            feature, why = shown_feature(mine, judged.chosen[outcome], frame, linear[0])
            line = {"color": "black", "linewidth": 1}
            sns.regplot(x=frame[feature], y=frame[outcome], ax=axis, ci=None,
                        scatter_kws={"s": 10}, line_kws=line)  # fmt: skip
            axis.set(xlabel=FEATURE_LABELS[feature], ylabel=OUTCOME_LABELS[outcome])
            axis.set_title(wrapped(why, 40), fontsize=8)
    fig.suptitle("Target sets: each outcome against the feature the rule keeps (else the "
                 "strongest), one row per input", fontsize=10)  # fmt: skip
    return fig


def write(settings: Any, out: Path) -> list[Path]:
    frame, left_out = study_frame(settings.results_root)
    scalings = reported_scalings(pd.Series(list(frame.get("scaling", [])) + list(left_out)))
    sections = [judge(s, rows_on(frame, s), left_out.get(s, [])) for s in scalings]
    parts = ["# What makes a target set learn faster?\n",
             rule_text("target_sets", "target_sets_rule.md"),
             "\nThe rule is applied to each input scaling's runs on their own."]  # fmt: skip
    for judged in sections:
        parts += section(judged)
    summary = stacked([(j.scaling, j.summary) for j in sections],
                      pd.DataFrame(columns=["scaling", *SUMMARY_COLUMNS]))  # fmt: skip
    effect_rows = stacked([(j.scaling, j.effects) for j in sections], pd.DataFrame())
    written = [
        write_text(out / "target_sets.md", "\n".join(parts) + "\n"),
        write_text(out / "target_sets.csv", frame.to_csv(index=False)),
        write_text(out / "target_sets_summary.csv", summary.to_csv(index=False)),
        write_text(out / "target_sets_effects.csv", effect_rows.to_csv(index=False)),
    ]
    fig = figure(sections)
    fig.savefig(out / "target_sets.png", dpi=120)
    plt.close(fig)
    return [*written, out / "target_sets.png"]
