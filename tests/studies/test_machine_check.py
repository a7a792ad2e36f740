"""The machine check (machine_check_rule.md), by hand on small frames."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.studies.pretraining import machine_check as mc


def frames(shifts: list[float]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The study's cyclic records (test means 800 + 10 seed, on a Xeon) and reruns of
    the seeds 0..len(shifts)-1 shifted by ``shifts`` (test reach 1 point higher)."""
    records = pd.DataFrame(
        {"strategy": ["cyclic"] * 10 + ["random"] * 10, "seed": list(range(10)) * 2,
         "test_mean": [800.0 + 10 * s for s in range(10)] * 2, "test_reach": [80.0] * 20,
         "cpu": ["Xeon"] * 20}
    )  # fmt: skip
    seeds = range(len(shifts))
    reruns = pd.DataFrame(
        {"strategy": "cyclic", "seed": list(seeds),
         "test_mean": [800.0 + 10 * s + d for s, d in zip(seeds, shifts, strict=True)],
         "test_reach": [81.0 + 0.1 * s for s in seeds], "cpu": "AMD"}
    )  # fmt: skip
    return records, reruns


def test_the_paired_difference_by_hand():
    shifts = [30.0, -10.0, 5.0, 12.0, -3.0, 8.0, 20.0, -15.0, 1.0, 7.0]
    table = mc.compare_machines(*frames(shifts), finished=10).set_index("outcome")
    d = np.array(shifts)
    half = stats.t.ppf(0.975, 9) * d.std(ddof=1) / np.sqrt(10)
    row = table.loc["test_mean"]
    assert row["mean difference"] == pytest.approx(d.mean())
    assert (row.low, row.high) == pytest.approx((d.mean() - half, d.mean() + half))
    assert row.sd == pytest.approx(d.std(ddof=1))
    assert row.p == pytest.approx(stats.ttest_1samp(d, 0).pvalue)
    assert row.verdict == mc.NONE  # p = 0.23
    assert (row["records' CPU"], row["reruns' CPU"]) == ("Xeon", "AMD")
    # every rerun reaches 1.0-1.9 points more: a difference no noise explains
    assert table.loc["test_reach", "verdict"] == mc.DIFFER


def test_a_verdict_waits_for_all_ten_reruns():
    shifts = [30.0, -10.0, 5.0, 12.0, -3.0, 8.0, 20.0, -15.0, 1.0]
    for finished, judged in ((9, False), (10, True)):  # nine complete, the tenth diverged
        table = mc.compare_machines(*frames(shifts), finished=finished)
        assert (table.verdict != mc.NOT_JUDGED).all() == judged
        assert (table.seeds == 9).all(), "a diverged seed leaves its pair out"


def test_the_readme_sentence():
    from neuroarm.studies.target_sets.blocks import machine_check_sentence

    check = pd.DataFrame(
        {"outcome": ["test_mean", "test_reach"], "seeds": [10, 10],
         "mean difference": [5.5, 1.46], "low": [-4.0, 1.2], "high": [15.0, 1.7],
         "sd": [13.3, 0.3], "p": [0.22, 1e-9], "verdict": [mc.NONE, mc.DIFFER],
         "records' CPU": ["Xeon"] * 2, "reruns' CPU": ["AMD"] * 2}
    )  # fmt: skip
    assert machine_check_sentence(check, "on input A") == (
        "- The machines' part (`src/neuroarm/studies/pretraining/machine_check_rule.md`), "
        "on input A: "
        "cyclic training "
        "again on AMD against its records on Xeon: test mean [steps] +5.5 [-4.0, +15.0], "
        "sd 13.3 (10 seeds, no machine difference detected); test reach rate [points] +1.5 "
        "[+1.2, +1.7], sd 0.3 (10 seeds, the machines differ)."
    )


def test_a_reused_copy_is_not_a_rerun():
    reruns = pd.DataFrame(
        {"seed": [0, 1, 2], "reused_from": [None, "pretraining/run_s1", None]}
    )  # fmt: skip
    assert list(mc.reruns_only(reruns).seed) == [0, 2]
