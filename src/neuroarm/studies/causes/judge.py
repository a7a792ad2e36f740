"""The judgements of ``causes_rule.md``, H1-H5, applied as written to the study's runs.

Every interval is the mean of the named units with its 95% Student's t interval (n - 1
degrees of freedom, :func:`~neuroarm.studies.common.stats.t_interval`); below 2 units
there is none, and a judgement that needs it is ``inconclusive``. A diverged run leaves
every comparison (:func:`~neuroarm.studies.causes.measure.complete`). A hypothesis is
judged only once all :data:`~neuroarm.studies.causes.measure.EXPECTED_RUNS` runs have
finished; before that its numbers are shown and its verdict says how many are in.

- H1, distance: per cell (reading x row), e = mean(predicted) / mean(observed) - 1, the
  prediction a + b mean(d) by the distance law of the run's scaling; per region and
  scaling, the interval of e over the cells.
- H2, input scaling: per region and reach, l = ln(calibrate / joint_range) of the test
  means over the (seed, row) pairs present under both.
- H3, dwell: per region and scaling, D = dwell - first touch [steps] over the (seed, row)
  pairs of R1-R4, R6 and R7 present under both.
- H4, ensemble size: over the (reading, seed) pairs, Fig 2's completion deficit of R3
  against R4 [%].
- H5, learning rate: over the (reading, seed) pairs, l = ln(R6 / R4) of the test means.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from neuroarm.recording.records import STATUS_COMPLETE
from neuroarm.studies.causes import measure as m
from neuroarm.studies.common.stats import TInterval, t_interval
from neuroarm.studies.distance.measure import Law

CONFIRMED, REFUTED, INCONCLUSIVE = "confirmed", "refuted", "inconclusive"
H1_MARGIN = 0.10  # relative error of the law's prediction
H1_ROWS = ("R1", "R2", "R3", "R4", "R5", "R6")
EXPLAINS, DOES_NOT_EXPLAIN = "distance explains the region", "distance does not explain the region"
SLOWS, SPEEDS, NO_DIFFERENCE = (
    "the clipped scaling slows reaches",
    "the clipped scaling speeds reaches",
    "no difference detected",
)
DWELL_STEPS = 50
H3_ROWS = ("R1", "R2", "R3", "R4", "R6", "R7")
DWELL_MORE, DWELL_HELD, DWELL_LESS = (
    "the dwell costs more than its 50 held steps",
    "the dwell costs its held steps",
    "the dwell costs less than its held steps",
)
H4_MARGIN = 5.0  # percentage points
H5_RATIO = (0.9, 1.1)
PAPER_LR_1E3_STEPS, PAPER_LR_1E3_MARGIN = 1400.0, 0.15  # Fig 3's "about 1400 steps"
NOT_COMPLETED_SHARE = 0.5  # R7: "not completed" if at least half its test tasks time out
READING = ["region", "scaling", "reach"]


@dataclass(frozen=True)
class Group:
    """One group's units, their interval and its label."""

    keys: dict[str, str]
    interval: TInterval
    label: str


@dataclass(frozen=True)
class Hypothesis:
    """One hypothesis: its groups, the groups it is judged on, and its verdict."""

    name: str
    groups: list[Group]
    verdict: str


def distance_label(interval: TInterval) -> str:
    if interval.inside(-H1_MARGIN, H1_MARGIN):
        return EXPLAINS
    if interval.outside(-H1_MARGIN, H1_MARGIN):
        return DOES_NOT_EXPLAIN
    return INCONCLUSIVE


def scaling_label(interval: TInterval) -> str:
    if interval.above(0.0):
        return SLOWS
    if interval.below(0.0):
        return SPEEDS
    return NO_DIFFERENCE if interval.has_interval else INCONCLUSIVE


def dwell_label(interval: TInterval) -> str:
    if not interval.has_interval:
        return INCONCLUSIVE
    if interval.above(DWELL_STEPS):
        return DWELL_MORE
    if interval.above(0.0):
        return DWELL_HELD if interval.contains(DWELL_STEPS) else DWELL_LESS
    return NO_DIFFERENCE


def _groups(
    units: pd.DataFrame, by: list[str], value: str, label: Callable[[TInterval], str]
) -> list[Group]:
    """One :class:`Group` per combination of ``by`` in ``units``, on column ``value``."""
    groups = []
    for keys, rows in units.groupby(by, sort=False):
        interval = t_interval(rows[value])
        keys = keys if isinstance(keys, tuple) else (keys,)
        groups.append(Group(dict(zip(by, keys, strict=True)), interval, label(interval)))
    return groups


def _pairs(
    runs: pd.DataFrame, factor: str, levels: tuple[str, str], keys: list[str]
) -> pd.DataFrame:
    """Test means of ``levels`` of ``factor`` side by side, per the other ``keys``, where
    both levels have a complete run."""
    wide = m.complete(runs).pivot_table(index=keys, columns=factor, values="test_mean")
    if not set(levels) <= set(wide.columns):
        return pd.DataFrame(columns=[*keys, *levels])
    return wide[list(levels)].dropna().reset_index()


def h1_cells(
    runs: pd.DataFrame, laws: dict[str, Law], reach: str, rows: tuple[str, ...]
) -> pd.DataFrame:
    """Per cell (region, scaling, row) of the ``reach`` readings at ``rows``: the seeds'
    mean observed and predicted test means and e = predicted / observed - 1."""
    runs = m.complete(runs)
    runs = runs[(runs.reach == reach) & runs.row.isin(rows) & runs.scaling.isin(laws)]
    predicted = [laws[s].predict(d) for s, d in zip(runs.scaling, runs.mean_d, strict=True)]
    cells = (
        runs.assign(predicted=predicted)
        .groupby(["region", "scaling", "row"], as_index=False)
        .agg(seeds=("seed", "nunique"), observed=("test_mean", "mean"),
             predicted=("predicted", "mean"), mean_d=("mean_d", "mean"))
    )  # fmt: skip
    return cells.assign(e=cells.predicted / cells.observed - 1.0)


def _verdict(confirmed: bool, refuted: bool) -> str:
    return CONFIRMED if confirmed else REFUTED if refuted else INCONCLUSIVE


def _judged_groups(groups: list[Group], **where: str) -> list[Group]:
    return [g for g in groups if all(g.keys.get(k) == v for k, v in where.items())]


def h1(runs: pd.DataFrame, laws: dict[str, Law]) -> Hypothesis:
    """H1 on the first-touch cells at R1-R6: confirmed if distance explains all three
    regions under joint_range, refuted if it does not explain any of them."""
    cells = h1_cells(runs, laws, m.FIRST_TOUCH, H1_ROWS)
    groups = _groups(cells, ["region", "scaling"], "e", distance_label)
    judged = _judged_groups(groups, scaling="joint_range")
    labels = {g.keys["region"]: g.label for g in judged}
    confirmed = all(labels.get(r) == EXPLAINS for r in m.REGIONS)
    refuted = any(label == DOES_NOT_EXPLAIN for label in labels.values())
    return Hypothesis("H1 distance", groups, _verdict(confirmed, refuted))


def h1_secondary(runs: pd.DataFrame, laws: dict[str, Law]) -> dict[str, list[Group]]:
    """H1's reported, not judged, groups: at R7 (first touch), and under the dwell."""
    return {
        "R7, first touch": _groups(h1_cells(runs, laws, m.FIRST_TOUCH, ("R7",)),
                                   ["region", "scaling"], "e", distance_label),
        "R1-R6, dwell 50": _groups(h1_cells(runs, laws, m.DWELL, H1_ROWS),
                                   ["region", "scaling"], "e", distance_label),
    }  # fmt: skip


def h2_units(runs: pd.DataFrame) -> pd.DataFrame:
    pairs = _pairs(runs, "scaling", m.SCALINGS, ["region", "reach", "seed", "row"])
    return pairs.assign(l=np.log(pairs.calibrate.astype(float) / pairs.joint_range.astype(float)))


def h2(runs: pd.DataFrame) -> Hypothesis:
    """H2: confirmed if the clipped scaling slows reaches in all three regions at first
    touch, refuted if it speeds them or no difference is detected in any of them."""
    groups = _groups(h2_units(runs), ["region", "reach"], "l", scaling_label)
    labels = {g.keys["region"]: g.label for g in _judged_groups(groups, reach=m.FIRST_TOUCH)}
    confirmed = all(labels.get(r) == SLOWS for r in m.REGIONS)
    refuted = any(label in (SPEEDS, NO_DIFFERENCE) for label in labels.values())
    return Hypothesis("H2 input scaling", groups, _verdict(confirmed, refuted))


def h3_units(runs: pd.DataFrame) -> pd.DataFrame:
    pairs = _pairs(runs[runs.row.isin(H3_ROWS)], "reach", (m.FIRST_TOUCH, m.DWELL),
                   ["region", "scaling", "seed", "row"])  # fmt: skip
    return pairs.assign(D=pairs[m.DWELL].astype(float) - pairs[m.FIRST_TOUCH].astype(float))


def h3(runs: pd.DataFrame) -> Hypothesis:
    """H3: confirmed if the interval lies above 0 in all three regions under
    joint_range, refuted if it contains 0 in any of them."""
    groups = _groups(h3_units(runs), ["region", "scaling"], "D", dwell_label)
    judged = {g.keys["region"]: g.interval
              for g in _judged_groups(groups, scaling="joint_range")}  # fmt: skip
    confirmed = all(r in judged and judged[r].above(0.0) for r in m.REGIONS)
    refuted = any(interval.contains(0.0) for interval in judged.values())
    return Hypothesis("H3 dwell", groups, _verdict(confirmed, refuted))


def h4_units(runs: pd.DataFrame) -> pd.DataFrame:
    """Per (reading, seed) with R3 and R4 complete: the deficit of R3 against R4 [%] and
    the test-mean ratios R3 / R4 and R5 / R4 (R5 where it ran)."""
    wide = m.complete(runs).pivot_table(index=[*READING, "seed"], columns="row",
                                        values=["completion", "test_mean"])  # fmt: skip
    if ("completion", "R3") not in wide or ("completion", "R4") not in wide:
        return pd.DataFrame(columns=[*READING, "seed", "deficit", "R3/R4", "R5/R4"])
    c3, c4 = wide["completion"]["R3"], wide["completion"]["R4"]
    means = wide["test_mean"]
    units = pd.DataFrame({
        "deficit": 100.0 * (c4 - c3) / c4.where(c4 > 0),
        "R3/R4": means["R3"] / means["R4"],
        "R5/R4": means["R5"] / means["R4"] if "R5" in means else np.nan,
    }).dropna(subset=["deficit"])  # fmt: skip
    return units.reset_index()


def h4(runs: pd.DataFrame) -> Hypothesis:
    """H4: confirmed if the deficit's interval over the (reading, seed) pairs lies inside
    [-5, +5] points, refuted if it lies wholly above +5 or below -5."""
    units = h4_units(runs)
    interval = t_interval(units.deficit)
    confirmed = interval.inside(-H4_MARGIN, H4_MARGIN)
    refuted = interval.outside(-H4_MARGIN, H4_MARGIN)
    group = Group({"readings": "all"}, interval, _verdict(confirmed, refuted))
    return Hypothesis("H4 ensemble size", [group], group.label)


def h5_units(runs: pd.DataFrame) -> pd.DataFrame:
    pairs = _pairs(runs[runs.row.isin(("R4", "R6"))], "row", ("R4", "R6"), [*READING, "seed"])
    return pairs.assign(l=np.log(pairs.R6.astype(float) / pairs.R4.astype(float)))


def h5(runs: pd.DataFrame) -> Hypothesis:
    """H5: confirmed if the interval of ln(R6 / R4) lies inside [ln 0.9, ln 1.1], refuted
    if it lies wholly outside."""
    interval = t_interval(h5_units(runs).l)
    low, high = np.log(H5_RATIO)
    group = Group({"readings": "all"}, interval,
                  _verdict(interval.inside(low, high), interval.outside(low, high)))  # fmt: skip
    return Hypothesis("H5 learning rate", [group], group.label)


def near_1400(runs: pd.DataFrame) -> pd.DataFrame:
    """H5's report: per reading, R6's seed-mean test mean, whether it lies within ±15%
    of the paper's ~1400 steps, and R6's diverged runs."""
    r6 = runs[runs.row == "R6"]
    rows = []
    for keys, group in r6.groupby(READING, sort=False):
        done = m.complete(group)
        mean = float(done.test_mean.mean()) if len(done) else float("nan")
        near = abs(mean / PAPER_LR_1E3_STEPS - 1) <= PAPER_LR_1E3_MARGIN
        diverged = group.run_name[group.status != STATUS_COMPLETE]
        rows.append(
            {
                **dict(zip(READING, keys, strict=True)),
                "R6 test mean": mean,
                "seeds": len(done),
                "within 15% of 1400": bool(near),
                "diverged": ", ".join(diverged),
            }
        )
    return pd.DataFrame(rows)


def not_completed(runs: pd.DataFrame) -> pd.DataFrame:
    """H5's report: per reading, the share of R7's test tasks not reached (its complete
    runs pooled, each run 1000 test tasks) and whether it is at least half."""
    r7 = m.complete(runs[runs.row == "R7"])
    table = r7.groupby(READING, as_index=False, sort=False).agg(
        seeds=("seed", "nunique"), test_timeouts=("test_timeouts", "mean")
    )
    return table.assign(**{"at least half": table.test_timeouts >= NOT_COMPLETED_SHARE})


def all_hypotheses(runs: pd.DataFrame, laws: dict[str, Law]) -> list[Hypothesis]:
    """H1-H5, each with its verdict held back until every run of the study has finished."""
    found = [h1(runs, laws), h2(runs), h3(runs), h4(runs), h5(runs)]
    finished = len(runs)
    if finished >= m.EXPECTED_RUNS:
        return found
    waiting = f"not judged yet: {finished} of {m.EXPECTED_RUNS} runs finished"
    return [Hypothesis(h.name, h.groups, waiting) for h in found]
