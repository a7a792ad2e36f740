"""Which part of the seeds' spread is the targets, which the network
(``variance_rule.md``).

Two designs at the default condition, per reading: *network varies* (``task.target_seed``
0, ``seed`` 0..9) and *targets vary* (``seed`` 0, ``task.target_seed`` 0..9). Per design
the sample variance s2 of a run number with its 95% chi-square interval, then the ratio
s2_tgt / s2_net with its 95% F interval, the targets' share s2_tgt / (s2_tgt + s2_net),
and which one dominates (the F interval above or below 1).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from neuroarm.config.arm_checks import targets_seed_of
from neuroarm.recording.records import load_tasks
from neuroarm.studies.common.experiments import finished_runs, published
from neuroarm.studies.common.reading_names import reading_of
from neuroarm.studies.common.stats import CONFIDENCE, Estimate
from neuroarm.task.schedule import TEST, TRAIN

EXPERIMENT = "variance_components"
NETWORK, TARGETS = "network varies", "targets vary"
NUMBERS = ("test_mean", "train_mean")
TARGETS_DOMINATE, NETWORK_DOMINATES, NEITHER = (
    "the targets dominate",
    "the network dominates",
    "neither shown to dominate",
)


def design_frame(results_root: Path) -> pd.DataFrame:
    """One row per finished run of the study: reading, design(s), seeds, both means."""
    rows = []
    for row, cfg in finished_runs(results_root, EXPERIMENT):
        seed, target_seed = int(cfg.seed), targets_seed_of(cfg)
        tasks = load_tasks(row.run_dir)
        timed = tasks[~tasks.diverged]
        numbers = {
            "test_mean": float(timed[timed.phase == TEST].steps.mean()),
            "train_mean": float(timed[timed.phase == TRAIN].steps.mean()),
        }
        for design, member in ((NETWORK, target_seed == 0), (TARGETS, seed == 0)):
            if member:  # the run with both seeds 0 belongs to both designs
                rows.append({"reading": reading_of(cfg), "design": design, "seed": seed,
                             "target_seed": target_seed, **numbers})  # fmt: skip
    return pd.DataFrame(rows)


def variance_interval(values: np.ndarray) -> Estimate:
    """s2 with its 95% chi-square interval ((n-1) s2 / chi2(0.975), (n-1) s2 / chi2(0.025))."""
    x = np.asarray(values, dtype=float)
    n = len(x)
    if n < 2:
        return Estimate(float("nan"))
    s2 = float(x.var(ddof=1))
    alpha = 1 - CONFIDENCE
    low = (n - 1) * s2 / stats.chi2.ppf(1 - alpha / 2, n - 1)
    high = (n - 1) * s2 / stats.chi2.ppf(alpha / 2, n - 1)
    return Estimate(s2, float(low), float(high))


def ratio_interval(targets: np.ndarray, network: np.ndarray) -> Estimate:
    """s2_tgt / s2_net with its 95% F interval (df n_tgt - 1 and n_net - 1)."""
    d1, d2 = len(targets) - 1, len(network) - 1
    if d1 < 1 or d2 < 1:
        return Estimate(float("nan"))
    ratio = float(np.var(targets, ddof=1) / np.var(network, ddof=1))
    alpha = 1 - CONFIDENCE
    low = ratio / stats.f.ppf(1 - alpha / 2, d1, d2)
    high = ratio / stats.f.ppf(alpha / 2, d1, d2)
    return Estimate(ratio, float(low), float(high))


@dataclass(frozen=True)
class Components:
    reading: str
    number: str
    n_network: int
    n_targets: int
    network: Estimate
    targets: Estimate
    ratio: Estimate
    share_targets: float
    verdict: str
    draw_sd: float  # sqrt(s2_tgt + s2_net): one new draw's spread, additive model


def components(frame: pd.DataFrame) -> list[Components]:
    """Per reading and number: the rule's variance components."""
    found = []
    for reading, mine in frame.groupby("reading", sort=True) if not frame.empty else ():
        for number in NUMBERS:
            net = mine[mine.design == NETWORK][number].to_numpy(float)
            tgt = mine[mine.design == TARGETS][number].to_numpy(float)
            s_net, s_tgt, ratio = (
                variance_interval(net),
                variance_interval(tgt),
                ratio_interval(tgt, net),
            )
            if ratio.low > 1:
                verdict = TARGETS_DOMINATE
            elif ratio.high < 1:
                verdict = NETWORK_DOMINATES
            else:
                verdict = NEITHER
            total = s_tgt.value + s_net.value
            found.append(
                Components(
                    str(reading),
                    number,
                    len(net),
                    len(tgt),
                    s_net,
                    s_tgt,
                    ratio,
                    s_tgt.value / total if total else float("nan"),
                    verdict,
                    float(np.sqrt(total)),
                )
            )
    return found


def paper_half_width() -> float:
    """The mean half-width of the paper's Table 1 test CIs [steps]."""
    rows = published()["table1"]["rows"]
    return float(np.mean([abs(r["test_ci"][1] - r["test_ci"][0]) / 2 for r in rows]))
