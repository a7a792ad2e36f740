"""The README's generated block on the follow-on study: what the target-set study found,
which pre-training helps, and the machines' part of the pre-training comparison (from
paper_figures/target_sets_summary.csv, pretraining.csv and machine_check.csv)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.analysis import pretraining
from neuroarm.analysis.target_sets import NOTHING_MATTERS

MACHINE_RULE = "src/neuroarm/data/machine_check_rule.md"
TARGET_SET_OUTCOMES = {"test_mean": "test mean [steps]", "late_mean": "late-training mean [steps]",
                       "paper_speedup": "paper-style speed-up [%]",
                       "matched_speedup": "matched speed-up [%]"}  # fmt: skip
PRETRAINING_OUTCOMES = {"test_mean": "test mean [steps]", "test_reach": "test reach rate [points]"}


def follow_on(root: Path) -> str:
    """The follow-on study's answers: what matters for a target set, which pre-training
    helps (from target_sets_summary.csv and pretraining.csv)."""
    figures = root / "paper_figures"
    lines = []
    summary = figures / "target_sets_summary.csv"
    frame = pd.read_csv(summary) if summary.exists() else pd.DataFrame()
    if frame.empty:
        lines.append("- Target sets: not judged yet (the study judges once all its runs are in).")
    else:
        effects = pd.read_csv(figures / "target_sets_effects.csv")
        lines += [target_set_sentence(row, effects) for _, row in frame.iterrows()]
    path = figures / "pretraining.csv"
    pre = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if pre.empty:
        lines.append("- Pre-training: not run yet.")
    for outcome, rows in pre.groupby("outcome", sort=False) if not pre.empty else ():
        lines.append(pretraining_sentence(outcome, rows))
    path = figures / "machine_check.csv"
    check = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if not check.empty:
        lines.append(machine_check_sentence(check))
    elif not pre.empty:
        lines.append(f"- The machines' part (`{MACHINE_RULE}`): not run yet.")
    return "\n".join(lines) + "\n"


def target_set_sentence(row: pd.Series, effects: pd.DataFrame) -> str:
    """One outcome of target_sets_summary.csv in a sentence: both models' held-out R^2
    with their permutation p, then the features that matter by the rule, each with its
    standardized effect (the outcome's change per sd of the feature) and 95% CI."""
    label = TARGET_SET_OUTCOMES.get(row.outcome, row.outcome)
    scores = (f"held-out R^2 {row.held_out_r2:.2f} (linear, permutation p {row.baseline_p:.3f}), "
              f"{row.forest_r2:.2f} (forest, p {row.forest_p:.3f})")  # fmt: skip
    names = (
        [] if row.matters == NOTHING_MATTERS else [name.strip() for name in row.matters.split(",")]
    )
    start = f"- Target sets, {label}: {scores}; by the rule,"
    if not names:
        return f"{start} no measured feature was shown to matter."
    mine = effects[effects.outcome == row.outcome].set_index("feature")
    found = "; ".join(
        f"{name} {mine.coefficient[name]:+.1f} [{mine.low[name]:+.1f}, {mine.high[name]:+.1f}]"
        for name in names
    )
    return f"{start} what matters (per sd of the feature): {found}."


def machine_check_sentence(check: pd.DataFrame) -> str:
    """machine_check.csv in a sentence: the cyclic reruns against the records per outcome."""
    reruns, records = check["reruns' CPU"].iloc[0], check["records' CPU"].iloc[0]
    parts = "; ".join(
        f"{PRETRAINING_OUTCOMES.get(r.outcome, r.outcome)} {r['mean difference']:+.1f} "
        f"[{r.low:+.1f}, {r.high:+.1f}], sd {r.sd:.1f} ({r.seeds} seeds, {r.verdict})"
        for _, r in check.iterrows()
    )
    return (f"- The machines' part (`{MACHINE_RULE}`): cyclic "
            f"training again on {reruns} against its records on {records}: {parts}.")  # fmt: skip


def pretraining_sentence(outcome: str, rows: pd.DataFrame) -> str:
    """One outcome of pretraining.csv in a sentence: each strategy's paired difference
    from cyclic training with its 95% CI and seeds, then what the rule says of them."""
    differences = "; ".join(
        f"{r.strategy} {r['mean difference']:+.1f} [{r.low:+.1f}, {r.high:+.1f}] ({r.seeds} seeds)"
        for _, r in rows.iterrows()
    )
    if (rows.verdict == pretraining.NOT_JUDGED).all():
        runs = pretraining.EXPECTED_SEEDS * (1 + len(pretraining.STRATEGIES))
        judged = f"{pretraining.NOT_JUDGED} (the rule judges once all {runs} runs are in)"
    else:
        groups = rows.groupby("verdict", sort=True).strategy.agg(", ".join)
        judged = "; ".join(f"{verdict}: {names}" for verdict, names in groups.items())
    label = PRETRAINING_OUTCOMES.get(outcome, outcome)
    return f"- Pre-training against cyclic training, {label}: {differences}. By the rule, {judged}."
