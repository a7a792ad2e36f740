"""readings.md's hold-out section: the hold-out's numbers per reading, their scores and
whether stage 3's choice replaces the spec reading as the default (the hold-out rule,
``readings_holdout_rule.md``)."""

from __future__ import annotations

import pandas as pd

from neuroarm.studies.common.reading_names import spec_reading
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.common.verdicts import REPRODUCED
from neuroarm.studies.readings.holdout import CONFIRM
from neuroarm.studies.readings.measure import HOLDOUT_STAGE, is_measured


def holdout_section(frame: pd.DataFrame, table: pd.DataFrame) -> list[str]:
    """The hold-out's numbers per reading, its scores, and the default's decision."""
    lines = [
        f"\n## {HOLDOUT_STAGE} (paper scale)\n",
        rule_text("readings", "readings_holdout_rule.md"),
    ]
    if table.empty:
        return [*lines, "Not run yet.\n"]
    names = [c for c in table.columns if c not in ("number", "published") and ": " not in c]
    shown = table[["number", "published"]].copy()
    for name in names:
        shown[name] = table[name] + " (" + table[f"{name}: verdict"] + ")"
    lines += [markdown(shown), ""]
    scores = {name: int((table[f"{name}: verdict"] == REPRODUCED).sum()) for name in names}
    unmeasured = {n for n in names if not table[f"{n}: verdict"].map(is_measured).all()}
    lines.append(
        "Hold-out score: "
        + ", ".join(f"{n} {scores[n]} of {len(table)}" for n in names)
        + (f" (not complete: {', '.join(sorted(unmeasured))})" if unmeasured else "")
        + "."
    )
    confirm = frame[frame.stage == CONFIRM]
    lines.append(default_decision(confirm, scores, unmeasured))
    lines.append(
        "\nThis decision rests on one seed: the hold-out's runs are seed 0 alone. "
        "`comparison.md` judges the same 13 numbers over every seed of the grid (its `set` "
        "column says which numbers they are; each reading's report is in `reading_<key>/`), "
        "where the comparison may fall the other way; "
        "`src/neuroarm/studies/default_reading/default_reading_rule.md` "
        "decides the default again on seeds no choice has seen."
    )
    return lines


def default_decision(confirm: pd.DataFrame, holdout: dict[str, int], unmeasured: set) -> str:
    """Whether stage 3's choice replaces the spec reading as the default (the hold-out rule)."""
    # stage 3 under the input map the hold-out's readings ran with
    confirm = confirm[confirm["map"].isin(confirm[confirm.reading.isin(holdout)]["map"])]
    if confirm.empty:
        return "Default: not decided yet (stage 3 is not complete)."
    spec_name = spec_reading(str(confirm["map"].iloc[0]))
    spec = confirm[confirm.reading == spec_name]
    if spec.empty or (confirm["claims measured"] < confirm["claims measured"].max()).any():
        return "Default: not decided yet (stage 3 is not complete)."
    chosen = confirm.iloc[0]
    if chosen.reading == spec_name:
        return "Default: the spec reading stays (stage 3 chooses it)."
    pair = {chosen.reading, spec_name}
    if pair - set(holdout) or pair & unmeasured:
        both = " and ".join(sorted(pair))
        return f"Default: not decided yet (the hold-out of {both} is not complete)."
    beats = chosen.score > spec.score.iloc[0]
    not_worse = holdout[chosen.reading] >= holdout[spec_name]
    outcome = "replaces" if beats and not_worse else "does not replace"
    return (
        f"Default: {chosen.reading} {outcome} the spec reading: fit set {chosen.score} against "
        f"{spec.score.iloc[0]} ({'beats' if beats else 'does not beat'} it), hold-out "
        f"{holdout[chosen.reading]} against {holdout[spec_name]} "
        f"({'not worse' if not_worse else 'worse'})."
    )
