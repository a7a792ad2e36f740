"""The README's generated block on the follow-on study: what the target-set study found,
which pre-training helps, and the machines' part of the pre-training comparison, per input
scaling (from paper_figures/target_sets_summary.csv, pretraining.csv and
machine_check.csv)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.studies.common.inputs import (
    DEFAULT_SCALING,
    SCALING_PHRASES,
    reported_scalings,
    rows_on,
)
from neuroarm.studies.pretraining import measure as pretraining
from neuroarm.studies.target_sets.measure import NOTHING_MATTERS
from neuroarm.studies.target_sets.measure import OUTCOME_LABELS as TARGET_SET_OUTCOMES

MACHINE_RULE = "src/neuroarm/studies/pretraining/machine_check_rule.md"
PRETRAINING_OUTCOMES = {"test_mean": "test mean [steps]", "test_reach": "test reach rate [points]"}


def _csv(path: Path) -> pd.DataFrame:
    return pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()


def follow_on(root: Path) -> str:
    """The follow-on study's answers, per input scaling: on the default input its
    summary, a line per outcome for which features matter, and the machines' part where
    its runs were made on more than one machine; on an earlier input (its records are the
    calibrated, clipped input's) the one-line summary, whose detail is in the reports
    (from target_sets_summary.csv, pretraining.csv and machine_check.csv)."""
    figures = root / "paper_figures"
    summary = _csv(figures / "target_sets_summary.csv")
    effects = _csv(figures / "target_sets_effects.csv")
    pre, check = _csv(figures / "pretraining.csv"), _csv(figures / "machine_check.csv")
    scalings = reported_scalings(
        pd.Series([*summary.get("scaling", []), *pre.get("scaling", []), *check.get("scaling", [])])
    )
    lines = []
    for scaling in scalings:
        mine = [rows_on(frame, scaling) for frame in (summary, effects, pre, check)]
        lines += answers(scaling, *mine) if scaling == DEFAULT_SCALING else earlier(scaling, *mine)
    return "\n".join(lines) + "\n"


def answers(
    scaling: str, summary: pd.DataFrame, effects: pd.DataFrame, pre: pd.DataFrame,
    check: pd.DataFrame,
) -> list[str]:  # fmt: skip
    """One input scaling's lines of :func:`follow_on`, each saying which input it is on."""
    on = SCALING_PHRASES[scaling]
    if summary.empty and pre.empty:
        return [f"- Target sets and pre-training, {on}: not judged yet (each study judges "
                "once all its runs are in)."]  # fmt: skip
    lines = []
    if summary.empty:
        lines.append(f"- Target sets, {on}: not judged yet (the study judges once all its "
                     "runs are in).")  # fmt: skip
    else:
        lines.append(in_short(summary, pre, on))
        kept = summary[summary.matters != NOTHING_MATTERS]
        lines += [target_set_sentence(row, effects, on) for _, row in kept.iterrows()]
    if pre.empty:
        lines.append(f"- Pre-training, {on}: not run yet.")
    elif (pre.verdict == pretraining.NOT_JUDGED).any():
        lines += [
            pretraining_sentence(o, rows, on) for o, rows in pre.groupby("outcome", sort=False)
        ]
    if not check.empty:
        lines.append(machine_check_sentence(check, on))
    elif not pre.empty and len(machines_in(pre)) != 1:
        lines.append(f"- The machines' part (`{MACHINE_RULE}`), {on}: not run yet.")
    return lines


def machines_in(pre: pd.DataFrame) -> list[str]:
    """The machines of pretraining.csv's rows (its ``machines`` column), each once."""
    cells = pre.get("machines", pd.Series(dtype=str)).dropna()
    return sorted({name.strip() for cell in cells for name in str(cell).split("|")})


def earlier(
    scaling: str, summary: pd.DataFrame, effects: pd.DataFrame, pre: pd.DataFrame,
    check: pd.DataFrame,
) -> list[str]:  # fmt: skip
    """An earlier input's line of :func:`follow_on`: its one-line summary, pointing to the
    reports for each outcome's numbers."""
    if summary.empty:
        return []
    where = "`paper_figures/target_sets.md`, `pretraining.md`"
    return [in_short(summary, pre, SCALING_PHRASES[scaling]) + f" Each outcome: {where}."]


def features_named(matters: str) -> list[str]:
    """The features of a ``matters`` cell of target_sets_summary.csv (comma-separated, or
    ``NOTHING_MATTERS``)."""
    return [] if matters == NOTHING_MATTERS else [name.strip() for name in matters.split(",")]


def _short(outcome: str) -> str:
    return TARGET_SET_OUTCOMES.get(outcome, outcome).split(" [")[0]


def _and(words: list[str]) -> str:
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def in_short(summary: pd.DataFrame, pre: pd.DataFrame, on: str) -> str:
    """The two answers in a sentence each: which outcomes a set's features predict out of
    sample (held-out R^2 above 0 and above the permutation baseline) and the features
    the rule keeps for them (or that it keeps none); which do not; then what the
    pre-training rule found, each strategy that differs with its paired difference and
    95% CI, and the machine where every run was made on one."""
    predicted = summary[(summary.held_out_r2 > 0) & (summary.baseline_p < 0.05)]
    others = summary.drop(predicted.index)
    kept = list(dict.fromkeys(name for m in predicted.matters for name in features_named(m)))
    parts = []
    none_kept = ", though by the rule no measured feature was shown to matter"
    if not predicted.empty:
        r2 = _and([f"{r:.2f}" for r in predicted.held_out_r2])
        parts.append(f"the {_and([_short(o) for o in predicted.outcome])} "
                     f"{'is' if len(predicted) == 1 else 'are'} predicted out of sample by a "
                     f"set's features (held-out R^2 {r2})"
                     + (f", the rule keeping {_and(kept)}" if kept else none_kept))  # fmt: skip
    if not others.empty:
        r2 = _and([f"{r:.2f}" for r in others.held_out_r2])
        parts.append(f"the {_and([_short(o) for o in others.outcome])} "
                     f"{'is' if len(others) == 1 else 'are'} not (held-out R^2 {r2})")  # fmt: skip
    text = f"- In short, {on}: " + "; ".join(parts) + "."
    if pre.empty or (pre.verdict == pretraining.NOT_JUDGED).any():
        return text + " Pre-training: not judged yet."
    machines = machines_in(pre)
    one = machines[0] if len(machines) == 1 else None
    where = f" Every pre-training run was made on one machine ({one})." if one else ""
    found = pre[pre.verdict != pretraining.NONE]
    if found.empty:
        return (text + " No pre-training strategy differs from cyclic training on either "
                "outcome." + where)  # fmt: skip
    said = _and([f"{r.strategy} {r.verdict} ({PRETRAINING_OUTCOMES.get(r.outcome, r.outcome)} "
                 f"{r['mean difference']:+.1f} [{r.low:+.1f}, {r.high:+.1f}], {r.seeds} seeds)"
                 for _, r in found.iterrows()])  # fmt: skip
    return text + f" Against cyclic training: {said}; the others show no difference." + where


def target_set_sentence(row: pd.Series, effects: pd.DataFrame, on: str) -> str:
    """One outcome of target_sets_summary.csv in a sentence: both models' held-out R^2
    with their permutation p, then the features that matter by the rule, each with its
    standardized effect (the outcome's change per sd of the feature) and 95% CI."""
    label = TARGET_SET_OUTCOMES.get(row.outcome, row.outcome)
    scores = (f"held-out R^2 {row.held_out_r2:.2f} (linear, permutation p {row.baseline_p:.3f}), "
              f"{row.forest_r2:.2f} (forest, p {row.forest_p:.3f})")  # fmt: skip
    names = features_named(row.matters)
    start = f"- Target sets, {on}, {label}: {scores}; by the rule,"
    if not names:
        return f"{start} no measured feature was shown to matter."
    mine = effects[effects.outcome == row.outcome].set_index("feature")
    found = "; ".join(
        f"{name} {mine.coefficient[name]:+.1f} [{mine.low[name]:+.1f}, {mine.high[name]:+.1f}]"
        for name in names
    )
    caveat = ("; its held-out R^2 is not above 0 (the model predicts the judging half no "
              "better than its mean): the rule keeps these by the permutation baseline alone"
              if row.held_out_r2 <= 0 else "")  # fmt: skip
    return f"{start} what matters (per sd of the feature): {found}{caveat}."


def machine_check_sentence(check: pd.DataFrame, on: str) -> str:
    """machine_check.csv in a sentence: the cyclic reruns against the records per outcome."""
    reruns, records = check["reruns' CPU"].iloc[0], check["records' CPU"].iloc[0]
    parts = "; ".join(
        f"{PRETRAINING_OUTCOMES.get(r.outcome, r.outcome)} {r['mean difference']:+.1f} "
        f"[{r.low:+.1f}, {r.high:+.1f}], sd {r.sd:.1f} ({r.seeds} seeds, {r.verdict})"
        for _, r in check.iterrows()
    )
    return (f"- The machines' part (`{MACHINE_RULE}`), {on}: cyclic "
            f"training again on {reruns} against its records on {records}: {parts}.")  # fmt: skip


def pretraining_sentence(outcome: str, rows: pd.DataFrame, on: str) -> str:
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
    return (f"- Pre-training against cyclic training, {on}, {label}: {differences}. "
            f"By the rule, {judged}.")  # fmt: skip
