"""The machines' part in the pre-training comparison (``machine_check_rule.md``).

The cyclic strategy's ten runs made again on another CPU, paired by seed with the
pre-training study's own cyclic records: per outcome (test mean [steps], test reach
rate [%]) the difference (rerun - record) per seed, its mean with the 95% t interval,
its sd and the paired t-test p. The machines *differ* if p < 0.05. Nothing is judged
before all ten reruns have finished.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.studies.common.inputs import rows_on
from neuroarm.studies.common.verdicts import NOT_JUDGED
from neuroarm.studies.pretraining import measure as pretraining
from neuroarm.studies.pretraining.measure import (
    EXPECTED_SEEDS,
    OUTCOMES,
    REFERENCE,
    finished_seeds,
    paired,
)

EXPERIMENT = "pretraining_machine_check"
DIFFER, NONE = "the machines differ", "no machine difference detected"


def compare_machines(records: pd.DataFrame, reruns: pd.DataFrame, finished: int) -> pd.DataFrame:
    """Per outcome: the paired difference of ``reruns`` against the cyclic ``records``
    (both :func:`~neuroarm.studies.pretraining.measure.outcomes` frames), each side's CPUs and
    the verdict; ``finished``: reruns finished, complete or diverged."""
    if records.empty or reruns.empty:
        return pd.DataFrame()
    cyclic = records[records.strategy == REFERENCE].set_index("seed")
    again = reruns.set_index("seed")
    rows = []
    for outcome in OUTCOMES:
        d = (again[outcome] - cyclic[outcome]).dropna().to_numpy()
        if len(d) < 2:
            continue
        found = paired(d)
        judged = finished >= EXPECTED_SEEDS
        verdict = (DIFFER if found["p"] < 0.05 else NONE) if judged else NOT_JUDGED
        rows.append({"outcome": outcome, **found, "verdict": verdict,
                     "records' CPU": " | ".join(sorted(set(cyclic.cpu))),
                     "reruns' CPU": " | ".join(sorted(set(again.cpu)))})  # fmt: skip
    return pd.DataFrame(rows)


def reruns_only(reruns: pd.DataFrame) -> pd.DataFrame:
    """The runs that were made again: a record reused from the study's own run of the same
    config (:mod:`neuroarm.recording.reuse`, ``reuse=true``) is a copy of it, not a rerun."""
    if reruns.empty:
        return reruns
    return reruns[reruns.reused_from.isna()]


def check(
    results_root: Path, records: pd.DataFrame, scaling: str
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The rule's table and the diverged reruns (strategy, seed, scaling, run_name) on the
    input ``scaling``, against the study's ``records`` on it
    (:func:`~neuroarm.studies.pretraining.measure.outcomes`' frame)."""
    found = pretraining.outcomes(results_root, EXPERIMENT)
    reruns, diverged = reruns_only(found.frame), found.diverged
    reruns, diverged = rows_on(reruns, scaling), rows_on(diverged, scaling)
    finished = finished_seeds(reruns, diverged)[REFERENCE]
    return compare_machines(records, reruns, finished), diverged
