"""Table 1 of the paper (time to target by target count), ours beside the published."""

from __future__ import annotations

import math

import pandas as pd

from neuroarm.recording.records import STATUS_DIVERGED
from neuroarm.studies.common.comparison import POOLED, Comparison
from neuroarm.studies.common.experiments import experiment

EXPERIMENT = "fig4_target_count"
FLAG_NOTE = "\\* printed in the paper as 854.61-853.07: the upper bound is below the mean.\n"


def our_values(comparison: Comparison) -> pd.DataFrame:
    """Our Table 1 (all seeds pooled): one row per target count, NaN where not run."""
    records = []
    for n in experiment(EXPERIMENT).values:
        condition = comparison.study[EXPERIMENT].get(n)
        if condition is None or condition.partial():
            records.append({"targets": n})
            continue
        diverged = [seed for seed, status in condition.status.items() if status == STATUS_DIVERGED]
        if diverged:  # as the comparison: a diverged run's numbers are not computed
            seeds = ", ".join(str(seed) for seed in sorted(diverged))
            records.append({"targets": n, "note": f"diverged (seed {seeds}): not computed"})
            continue
        c = comparison.stats(EXPERIMENT, n, POOLED)
        records.append(
            {
                "targets": n,
                "mean_test": c.test.value,
                "mean_train": c.train.value,
                "test_ci_low": c.test.low,
                "test_ci_high": c.test.high,
                "train_ci_low": c.train.low,
                "train_ci_high": c.train.high,
                "p_value": c.p_value,
                "completion_test": c.completion_test,
                "completion_train": c.completion_train,
                "speedup_percent": c.speedup.value,
            }
        )
    return pd.DataFrame(records)


def interval(low: float, high: float) -> str:
    return "" if math.isnan(low) else f"{low:.1f}-{high:.1f}"


def table1_frame(comparison: Comparison) -> pd.DataFrame:
    """Table 1 in the paper's columns: published beside ours."""
    ours = our_values(comparison).set_index("targets")
    rows = []
    for entry in comparison.published["table1"]["rows"]:
        n = entry["targets"]
        mine = ours.loc[n] if n in ours.index else pd.Series(dtype=float)

        def get(key: str, mine: pd.Series = mine) -> float:
            value = mine.get(key, float("nan"))
            return float(value) if value is not None else float("nan")

        rows.append(
            {
                "targets": n,
                "mean test (paper)": entry["mean_test"],
                "mean test (ours)": get("mean_test"),
                "mean training (paper)": entry["mean_train"],
                "mean training (ours)": get("mean_train"),
                "test 95% CI (paper)": "{}-{}".format(*entry["test_ci"]),
                "test 95% CI (ours)": interval(get("test_ci_low"), get("test_ci_high")),
                "training 95% CI (paper)": "{}-{}".format(*entry["train_ci"])
                + (" *" if "flag" in entry else ""),
                "training 95% CI (ours)": interval(get("train_ci_low"), get("train_ci_high")),
                "t-test p (paper)": entry["p_value"],
                "t-test p (ours)": get("p_value"),
                "completed test (ours)": get("completion_test"),
                "completed training (ours)": get("completion_train"),
                "speed-up % (ours)": get("speedup_percent"),
                "note (ours)": mine.get("note") if isinstance(mine.get("note"), str) else "",
            }
        )
    return pd.DataFrame(rows)


def seed_spread(comparison: Comparison) -> pd.DataFrame:
    """Per target count and phase: the standard deviation of the mean over seeds beside
    the half-width of the paper's 95% CI. A ratio far above 1 says that a new set of
    random targets moves the mean more than the paper's CI allows: its CI describes one
    target set, not the method. Only conditions with two or more finished seeds that did
    not diverge."""
    rows = []
    for entry in comparison.published["table1"]["rows"]:
        n = entry["targets"]
        condition = comparison.study[EXPERIMENT].get(n)
        if condition is None or condition.partial() or len(condition.seeds) < 2:
            continue
        finished = [s for s in condition.seeds if condition.status.get(s) != STATUS_DIVERGED]
        if len(finished) < 2:
            continue
        for phase, key in (("test", "test_ci"), ("train", "train_ci")):
            means = [getattr(comparison.stats(EXPERIMENT, n, s), phase).value for s in finished]
            low, high = sorted(entry[key])
            half = (high - low) / 2
            sd = float(pd.Series(means).std(ddof=1))
            rows.append(
                {
                    "targets": n,
                    "phase": phase,
                    "seeds": len(means),
                    "seed means [steps]": ", ".join(f"{m:.0f}" for m in means),
                    "sd over seeds": sd,
                    "paper CI half-width": half,
                    "ratio": sd / half if half else math.nan,
                }
            )
    return pd.DataFrame(rows)
