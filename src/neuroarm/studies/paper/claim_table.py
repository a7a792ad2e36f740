"""The paper's claims, each answered from its numbers (``claims_rule.md``).

The 43 numbers of ``comparison.csv`` belong to 11 claims (``src/neuroarm/data/claims.yaml``).
Each claim gets two verdicts that are never merged:

- **does our value hold?** from the numbers' own verdicts, the first of: ``not yet
  judged`` (a number not run or partial), ``diverged``, ``holds`` (every one
  reproduced), ``holds, and larger`` (a direction-and-size claim whose every number is
  reproduced or lies beyond the published band in the claimed direction), ``holds in
  direction only``, ``holds in part (k of m)``, ``does not hold``;
- **is the paper's value a plausible draw of our method?** from the same numbers'
  per-seed values, each prediction interval at level 1 - 0.05/m for a claim of m numbers
  (Bonferroni), on the bounded scales of ``bounded_prediction_rule.md`` with the
  published value held as in ``bounded_prediction_bounds_rule.md``: ``not a plausible
  draw (k of m)``, ``plausible draw``, ``uninformative (n seeds)``, or
  :data:`NO_INTERVAL` for a claim judged only on bounds and shapes
  (``claims_no_interval_rule.md``).

A claim that does not hold gets the cause its numbers' ``cause`` cells name most often
(``causes_rule.md``), and :func:`overall` says all of it in at most five sentences.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from importlib import resources

import pandas as pd
import yaml

from neuroarm.studies.causes.words import CAUSE_NAMES, EXPLAINED
from neuroarm.studies.common import prediction as predict
from neuroarm.studies.common import verdicts as v

ALPHA = 0.05  # a claim's chance of a false "not a plausible draw"
NOT_YET = "not yet judged"
HOLDS, LARGER = "holds", "holds, and larger"
DIRECTION_ONLY, DOES_NOT_HOLD = "holds in direction only", "does not hold"
NO_CAUSE = "no measured cause"
NO_INTERVAL = "no interval (a bound or a shape)"


@dataclass(frozen=True)
class Claim:
    """One claim of the paper: its words, the numbers it is judged on, the numbers it
    only shows, and ``size`` (``speedup`` or ``deficit``) for a claim of a direction and
    a size."""

    id: str
    says: str
    judged: tuple[str, ...]
    shown: tuple[str, ...] = ()
    size: str | None = None


def claims() -> list[Claim]:
    """The claims of ``src/neuroarm/data/claims.yaml``, in the rule's order."""
    text = resources.files("neuroarm.data").joinpath("claims.yaml").read_text()
    return [
        Claim(c["id"], c["says"], tuple(c["judged"]), tuple(c.get("shown", ())), c.get("size"))
        for c in yaml.safe_load(text)
    ]


def size_bounds(published: dict) -> dict[str, float]:
    """Beyond which a ``direction only`` number of a size claim is larger than the
    paper's band: the published speed-up plus the points its verdict allows, and the top
    of the published deficit range plus its slack."""
    by_id = {c["id"]: c for c in published["claims"]}
    speedup = next(c for c in by_id.values() if c["kind"] == "approx_speedup")
    deficit = next(c for c in by_id.values() if c["kind"] == "completion_deficit")
    return {
        "speedup": speedup["value"] + v.SPEEDUP_SLACK,
        "deficit": max(deficit["range"]) + v.DEFICIT_SLACK,
    }


def first_verdict(claim: Claim, rows: dict[str, pd.Series], bounds: dict[str, float]) -> str:
    """Does our value hold? The rule's steps 1-7, in order, on the judged numbers."""
    verdicts = [str(rows[i].verdict) for i in claim.judged]
    if _unjudged(claim, rows):
        return NOT_YET
    if v.DIVERGED in verdicts:
        return v.DIVERGED
    if all(x == v.REPRODUCED for x in verdicts):
        return HOLDS
    agree = [x in (v.REPRODUCED, v.DIRECTION) for x in verdicts]
    if claim.size is not None and all(agree):
        beyond = bounds[claim.size]
        if all(float(rows[i].ours) > beyond for i in claim.judged
               if rows[i].verdict == v.DIRECTION):  # fmt: skip
            return LARGER
    if all(agree):
        return DIRECTION_ONLY
    if any(agree):
        return f"holds in part ({sum(agree)} of {len(agree)})"
    return DOES_NOT_HOLD


def bonferroni_level(m: int) -> float:
    """The level of each of a claim's m prediction intervals: 1 - 0.05/m."""
    return 1 - ALPHA / m


def second_verdict(
    claim: Claim, rows: dict[str, pd.Series], draws: dict[str, predict.Draws]
) -> str:
    """Is the paper's value a plausible draw of our method? Each judged number's interval
    at :func:`bonferroni_level`; a class-valued p excludes the paper's class when fewer
    than half its seeds fall on that side. A claim none of whose numbers has an interval
    (a bound or a shape) is :data:`NO_INTERVAL`."""
    if _unjudged(claim, rows):
        return NOT_YET
    level = bonferroni_level(len(claim.judged))
    informative, excluded, fewest = 0, 0, math.inf
    for number in claim.judged:
        found = draws.get(number)
        if found is None:
            continue
        values = [x for x in found.values if math.isfinite(x)]
        fewest = min(fewest, len(values))
        if found.target.p_class is not None:
            below = found.target.p_class.startswith("<")
            k = sum((p < ALPHA) == below for p in values)
            informative += 1
            excluded += 2 * k < len(values)
            continue
        interval = predict.prediction_interval(values, found.scale, level)
        if interval is None or found.scale.uninformative(interval.low, interval.high):
            continue
        informative += 1
        excluded += not predict.plausible(values, found.target.value, found.scale, level)
    if excluded:
        return f"{predict.NOT_PLAUSIBLE} ({excluded} of {len(claim.judged)})"
    if informative:
        return predict.PLAUSIBLE
    if fewest == math.inf:
        return NO_INTERVAL
    return f"{predict.UNINFORMATIVE} ({fewest} seeds)"


def _unjudged(claim: Claim, rows: dict[str, pd.Series]) -> bool:
    verdicts = [str(rows[i].verdict) for i in claim.judged]
    return any(x == v.NOT_RUN or x.startswith("partial") for x in verdicts)


def claim_cause(claim: Claim, rows: dict[str, pd.Series]) -> str:
    """The cause the judged numbers' ``cause`` cells name as explaining them most often
    (the first named on a tie), with its name (``H2 (input scaling)``), or
    :data:`NO_CAUSE`."""
    named: dict[str, int] = {}
    for number in claim.judged:
        found = EXPLAINED.match(str(rows[number].get("cause", "") or ""))
        for cause in found[1].split(", ") if found else []:
            named[cause.strip()] = named.get(cause.strip(), 0) + 1
    if not named:
        return NO_CAUSE
    cause = max(named, key=named.get)
    return f"{cause} ({CAUSE_NAMES[cause]})" if cause in CAUSE_NAMES else cause


COLUMNS = ("claim", "the paper says", "ours against the paper", "seeds",
           "does our value hold", "the paper's value, a draw of ours?", "cause")  # fmt: skip
PER_SEED = re.compile(r"^\d+/(\d+) ")  # comparison.csv's seeds cell: "4/10 reproduced; s0: ..."
TABLED = 3  # a claim of up to this many numbers lists each; a longer one counts them


def ours_against(claim: Claim, rows: dict[str, pd.Series]) -> str:
    """Our value beside the paper's: each number as "ours (paper)" for a short claim;
    for a longer one, how many reproduced and the range of each side."""
    judged = [rows[i] for i in claim.judged]
    if len(judged) <= TABLED:
        return "; ".join(f"{r.ours} ({r.published})" for r in judged)
    n = sum(r.verdict == v.REPRODUCED for r in judged)
    if all(str(r.published).startswith(("<", ">")) for r in judged):  # p classes
        return f"{n} of {len(judged)} on the paper's side of {ALPHA}"
    ours, theirs = _numbers(r.ours for r in judged), _numbers(r.published for r in judged)
    if not ours or not theirs:
        return f"{n} of {len(judged)} reproduced"
    shown = v.fmt_p if all(x < 1 for x in theirs) else (lambda x: f"{x:.0f}")
    return (f"{n} of {len(judged)} reproduced; ours {shown(min(ours))}-{shown(max(ours))}, "
            f"the paper's {shown(min(theirs))}-{shown(max(theirs))}")  # fmt: skip


def seeds_of(claim: Claim, rows: dict[str, pd.Series]) -> str:
    """How many seeds the claim's judged numbers rest on (``claims_ten_seeds_rule.md``):
    ``n`` when they agree, ``n-m`` from the fewest to the most; a number without per-seed
    verdicts counts as one."""
    counts = []
    for number in claim.judged:
        found = PER_SEED.match(str(rows[number].get("seeds", "") or ""))
        counts.append(int(found[1]) if found else 1)
    low, high = min(counts), max(counts)
    return str(low) if low == high else f"{low}-{high}"


def _numbers(texts) -> list[float]:
    found = []
    for text in texts:
        try:
            found.append(float(str(text).lstrip("<>~ ")))
        except ValueError:
            continue
    return found


def table(rows: pd.DataFrame, draws: dict[str, predict.Draws], published: dict) -> pd.DataFrame:
    """One row per claim (:data:`COLUMNS`) from ``comparison.csv``'s rows and the
    comparison's per-seed values (``draws``)."""
    by_id = {row.id: row for _, row in rows.iterrows()}
    bounds = size_bounds(published)
    out = []
    for claim in claims():
        first = first_verdict(claim, by_id, bounds)
        cause = "" if first in (HOLDS, LARGER, NOT_YET) else claim_cause(claim, by_id)
        out.append(dict(zip(COLUMNS, (claim.id, claim.says, ours_against(claim, by_id),
                                      seeds_of(claim, by_id), first,
                                      second_verdict(claim, by_id, draws), cause),
                            strict=True)))  # fmt: skip
    return pd.DataFrame(out, columns=list(COLUMNS))


def overall(claim_rows: pd.DataFrame) -> str:
    """The answer in at most five sentences, every count and name read from the table:
    how many claims hold (those larger than the paper's named apart), hold in direction
    only or in part, or do not hold; then each claim that does not hold or holds in part,
    with its cause."""
    first = claim_rows["does our value hold"]
    named = {claim: list(claim_rows.claim[first == claim]) for claim in (HOLDS, LARGER)}
    part = claim_rows[first.str.startswith("holds in part")]
    direction = claim_rows[first == DIRECTION_ONLY]
    failed = claim_rows[first == DOES_NOT_HOLD]
    waiting = claim_rows[first.isin((NOT_YET, v.DIVERGED))]
    n_hold = len(named[HOLDS]) + len(named[LARGER])
    counts = [f"{n_hold} {_verb(n_hold, 'hold')}"
              + (f" ({_listed(named[LARGER])} by more than the paper says)"
                 if named[LARGER] else ""),
              f"{len(direction)} {_verb(len(direction), 'hold')} in direction only"
              + _named(direction),
              f"{len(part)} in part" + _named(part),
              f"{len(failed)} {_verb(len(failed), 'do')} not hold" + _named(failed)]  # fmt: skip
    if len(waiting):
        counts.append(f"{len(waiting)} are not judged ({_listed(list(waiting.claim))})")
    sentences = [f"Of the paper's {len(claim_rows)} claims, {_listed(counts)}."]
    causes = pd.concat([part, failed])
    if len(causes):
        sentences.append("The measured cause of each that does not hold or holds in part: "
                         + "; ".join(f"{r.claim}, {r.cause}" for r in causes.itertuples())
                         + ".")  # fmt: skip
    return " ".join(sentences)


def _verb(n: int, verb: str) -> str:
    """The verb agreeing with a count: 1 holds, 2 hold; 1 does, 2 do."""
    return verb if n != 1 else {"do": "does"}.get(verb, verb + "s")


def _named(frame: pd.DataFrame) -> str:
    return f" ({_listed(list(frame.claim))})" if len(frame) else ""


def _listed(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]
