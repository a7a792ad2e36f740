"""The README's generated block on the follow-on study: what the target-set study found,
which pre-training helps, and the machines' part of the pre-training comparison (from
paper_figures/target_sets_summary.csv, pretraining.csv and machine_check.csv)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.analysis import pretraining

MACHINE_RULE = "src/neuroarm/data/machine_check_rule.md"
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
    for row in frame.itertuples():
        lines.append(f"- Target sets, {row.outcome}: held-out R^2 {row.held_out_r2:.2f} "
                     f"(permutation p {row.baseline_p:.3f}); matters: {row.matters}.")  # fmt: skip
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
