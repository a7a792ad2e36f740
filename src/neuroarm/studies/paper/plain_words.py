"""The plain-language summary that opens the README and the docs' index: one line per
claim of the paper, written from ``paper_figures/comparison.csv`` (the comparison of
``conf/analysis.yaml``'s first paper reading, the default) and the claims' own words in
``published.yaml``, never typed.

Each line says what the paper says, what we measure (the seeds' mean ± standard
deviation, and how many seeds), the verdict in words and, where a number is not
reproduced, the clause the records give for it, by the method's 95% prediction interval
(``src/neuroarm/studies/prediction/bounded_prediction_rule.md``):

- the published value is not a plausible draw (outside the interval): :data:`OUTSIDE`;
- a plausible draw (inside it): :data:`INSIDE`;
- the interval covers most of what the quantity can be: :data:`UNINFORMATIVE_WORDS`;
- the runs diverged: :data:`DIVERGES`.

A claim with several numbers (Table 1 at one target count: its means, CIs and p; the
~15% speed-up at 5, 6 and 9 targets) is one line, reproduced only if all its numbers are.

Where the same reading was also judged on the calibrated, clipped input (the paper
reading named like the default plus ``/ scaling calibrate``), a line whose verdict was
different there says what it was (:func:`then_and_now`).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.prediction import NOT_PLAUSIBLE, PLAUSIBLE, UNINFORMATIVE
from neuroarm.studies.common.reading_names import (
    factors_of_reading,
    map_of_reading,
    scaling_of_reading,
)

OUTSIDE = "the paper's value is further from ours than another draw of targets and network goes"
INSIDE = "the paper's value is within what another draw of targets and network gives"
UNINFORMATIVE_WORDS = (
    "too few seeds to say whether another draw of targets and network could give it"
)
DIVERGES = "the network's weights blow up"
IN_WORDS = {
    v.REPRODUCED: "reproduced",
    v.SEEDS_DISAGREE: "reproduced pooled, but not by most seeds alone",
    v.DIRECTION: "not reproduced, though on the paper's side",
    v.NOT_REPRODUCED: "not reproduced",
    v.DIVERGED: "not measurable",
    v.NOT_RUN: "not run yet",
}
SEEDS = re.compile(r"^\d+/(\d+) ")
UNIT = re.compile(r"\[(.+?)\]")


def seed_count(seeds: object) -> int:
    """How many seeds a row pools (``"2/6 reproduced; ..."`` -> 6; empty: one seed)."""
    match = SEEDS.match(seeds) if isinstance(seeds, str) else None
    return int(match[1]) if match else 1


def reason(row: pd.Series) -> str:
    """The clause that says why a number is not reproduced ('' where it is, or where
    the records give no clause)."""
    if row.verdict in (v.REPRODUCED, v.NOT_RUN):
        return ""
    if row.verdict == v.DIVERGED:
        return DIVERGES
    prediction = row.get("prediction")
    prediction = prediction if isinstance(prediction, str) else ""
    if prediction.startswith(NOT_PLAUSIBLE):
        return OUTSIDE
    if prediction.startswith(PLAUSIBLE):
        return INSIDE
    if prediction.startswith(UNINFORMATIVE):
        return UNINFORMATIVE_WORDS
    return ""


def ours(row: pd.Series) -> str:
    """Our number: the seeds' mean ± sd with its unit, or the run's value as recorded."""
    if row.verdict == v.NOT_RUN:
        return IN_WORDS[v.NOT_RUN]
    n = seed_count(row.seeds)
    unit = UNIT.search(row.quantity)
    unit = f" {unit[1]}" if unit and unit[1] != "%" else ("%" if unit else "")
    if row.verdict == v.DIVERGED:
        return f"diverged ({row.ours})"
    if not isinstance(row.spread, str) or row.quantity.endswith(" p"):  # a p: the pooled one
        return f"{row.ours} ({n} seed{'s' * (n > 1)})"
    return f"{row.spread}{unit} ({n} seed{'s' * (n > 1)})"


def _judged(rows: pd.DataFrame) -> str:
    """A claim's verdict in words: one row's, or how many of its numbers reproduce and,
    by name, which of the others lie outside another draw's reach."""
    if len(rows) == 1:
        verdict = rows.verdict.iloc[0]
        why = reason(rows.iloc[0])
        return IN_WORDS.get(verdict, verdict) + (f"; {why}" if why else "")
    done = int((rows.verdict == v.REPRODUCED).sum())
    if done == len(rows):
        return "reproduced"
    if (rows.verdict == v.NOT_RUN).all():
        return IN_WORDS[v.NOT_RUN]
    whys = [reason(row) for _, row in rows.iterrows()]
    outside = [
        q.split(" [")[0] for q, why in zip(rows.quantity, whys, strict=True) if why == OUTSIDE
    ]
    text = f"{done} of {len(rows)} numbers reproduced"
    if outside:
        text += (f"; the paper's {', '.join(outside)} further from ours than another draw of "
                 "targets and network goes")  # fmt: skip
    if INSIDE in whys:
        rest = "the others" if outside else "the paper's values"
        text += f"; {rest} within what another draw of targets and network gives"
    return text


def verdict_in_short(rows: pd.DataFrame) -> str:
    """A claim's verdict without its reasons: one row's in words, else "reproduced" or
    how many of its numbers are."""
    if len(rows) == 1:
        return IN_WORDS.get(rows.verdict.iloc[0], rows.verdict.iloc[0])
    done = int((rows.verdict == v.REPRODUCED).sum())
    if (rows.verdict == v.NOT_RUN).all():
        return IN_WORDS[v.NOT_RUN]
    return "reproduced" if done == len(rows) else f"{done} of {len(rows)} numbers reproduced"


def then_and_now(rows: pd.DataFrame, earlier: pd.DataFrame | None) -> str:
    """ " Under the clipped input: <its verdict>." where the same numbers (by id) were
    judged otherwise on the earlier input; '' where they were judged alike or not."""
    if earlier is None:
        return ""
    before = earlier[earlier.id.isin(rows.id)]
    if len(before) != len(rows):
        return ""
    then = verdict_in_short(before.set_index("id").loc[rows.id].reset_index())
    return "" if then == verdict_in_short(rows) else f" Under the clipped input: {then}."


def table1_line(rows: pd.DataFrame) -> str:
    """Table 1 at one target count: its means, its p, ours, the verdict."""
    by = {q.split(" [")[0]: r for q, r in zip(rows.quantity, rows.itertuples(), strict=True)}
    test, train, p = by["mean test"], by["mean training"], by["t-test p"]
    paper = (f"mean test {test.published} and training {train.published} steps, "
             f"t-test p {p.published}")  # fmt: skip
    if (rows.verdict == v.NOT_RUN).all():
        return f"- **{rows['where'].iloc[0]}**: the paper {paper}; ours not run yet."
    mine = f"test {ours(rows.loc[test.Index])}, training {ours(rows.loc[train.Index])}"
    return f"- **{rows['where'].iloc[0]}**: the paper {paper}; ours {mine}: {_judged(rows)}."


def claim_line(rows: pd.DataFrame, text: str) -> str:
    """One published claim (``text``, its own words) with its rows."""
    where = rows["where"].iloc[0].removeprefix("text on ")
    if (rows.verdict == v.NOT_RUN).all():
        return f"- **{where}**, {text}: ours not run yet."
    if len(rows) == 1:
        mine = ours(rows.iloc[0])
    else:  # the speed-up's target counts
        counts = [quantity.rsplit(", ", 1)[-1] for quantity in rows.quantity]
        mine = ", ".join(
            f"{n} {ours(row)}" for n, (_, row) in zip(counts, rows.iterrows(), strict=True)
        )
    return f"- **{where}**, {text}: ours {mine}: {_judged(rows)}."


def summary_lines(
    comparison: pd.DataFrame, claims: dict[str, str], earlier: pd.DataFrame | None = None
) -> list[str]:
    """Every claim's line, in the comparison's order. ``claims``: id -> its words;
    ``earlier``: the same reading's comparison on the clipped input, if any."""
    lines = []
    table1 = comparison["where"].str.startswith("Table 1")
    for _, rows in comparison[table1].groupby("where", sort=False):
        lines.append(table1_line(rows) + then_and_now(rows, earlier))
    rest = comparison[~table1]
    claim_of = pd.Series(
        [next((c for c in claims if i == c or i.startswith(f"{c}_")), i) for i in rest.id],
        index=rest.index,
    )  # a Series, not a list: a one-element list would be read as a column name
    for claim, rows in rest.groupby(claim_of, sort=False):
        lines.append(claim_line(rows, claims.get(claim, claim)) + then_and_now(rows, earlier))
    return lines


def reading_line(key: str, name: str) -> str:
    """Which reading and which input the lines are about, from the reading's name."""
    scaling = scaling_of_reading(name)
    line = (f"Reading `{key}` ({factors_of_reading(name)}), input map "
            f"{map_of_reading(name)}, input scaling {scaling}")  # fmt: skip
    if scaling == "calibrate":
        line += " (the clipped input, constant within a few tasks: see the input scaling below)"
    return line + ":\n"


def plain_words(root: Path) -> str:
    """The README's summary block from ``paper_figures/comparison.csv`` (the first
    reading of ``conf/analysis.yaml``'s ``paper_readings``)."""
    path = root / "paper_figures" / "comparison.csv"
    if not path.exists():
        return "No comparison yet: `make figures` writes it.\n"
    readings = OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings
    key, name = next(iter(readings.items()))
    claims = {c["id"]: c["text"] for c in published()["claims"]}
    lines = summary_lines(pd.read_csv(path), claims, earlier_comparison(root, readings, name))
    return reading_line(key, name) + "\n" + "\n".join(lines) + "\n"


def earlier_comparison(root: Path, readings: Any, name: str) -> pd.DataFrame | None:
    """The comparison of the reading ``name`` on the calibrated, clipped input, where a
    paper reading is that (``paper_figures/reading_<key>/comparison.csv``)."""
    if scaling_of_reading(name) == "calibrate":
        return None
    for key, other in readings.items():
        if other == f"{name} / scaling calibrate":
            path = root / "paper_figures" / f"reading_{key}" / "comparison.csv"
            return pd.read_csv(path) if path.exists() else None
    return None
