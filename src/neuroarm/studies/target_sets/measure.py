"""The target-set study (``target_sets_rule.md``): which features of a
target set predict how it learns, judged on held-out sets.

Per outcome: (a) least squares on the nine standardized features and (b) a random forest,
each fitted on the rule's fitting half of the target seeds and scored by held-out R^2
against a permutation baseline; the linear model's coefficients on all runs with HC3
standard errors and Holm-adjusted p values; the forest's permutation importance on the
judging half. A feature *matters* for an outcome only if the linear model beats its
baseline (p < 0.05) and the feature's Holm-adjusted p < 0.05.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd
import statsmodels.api as sm
from sklearn.ensemble import RandomForestRegressor
from sklearn.inspection import permutation_importance
from sklearn.linear_model import LinearRegression
from sklearn.metrics import r2_score
from statsmodels.stats.multitest import multipletests

from neuroarm.config.arm_checks import targets_seed_of
from neuroarm.plant.arm import Arm
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.kept import kept
from neuroarm.studies.common.reading_names import reading_of, scaling_of
from neuroarm.studies.common.transitions import matched_speedup, paper_speedup, transitions
from neuroarm.studies.target_sets.features import FEATURES, drawn_targets, features
from neuroarm.task.schedule import TEST

EXPERIMENT = "target_sets"
N_SETS = 150
SPLIT_SEED, PERMUTATION_SEED = 2026, 2027
PERMUTATIONS = {"linear": 1000, "forest": 200}
OUTCOMES = ("test_mean", "late_mean", "paper_speedup", "matched_speedup")
# each outcome in words, with its unit
OUTCOME_LABELS = {"test_mean": "test mean [steps]", "late_mean": "late-training mean [steps]",
                  "paper_speedup": "paper-style speed-up [%]",
                  "matched_speedup": "matched speed-up [%]"}  # fmt: skip
NOTHING_MATTERS = "nothing measured was shown to matter"  # the rule's words where no feature does


def forest() -> RandomForestRegressor:
    return RandomForestRegressor(n_estimators=200, min_samples_leaf=5, random_state=0)


def study_frame(results_root: Path) -> tuple[pd.DataFrame, dict[str, list[str]]]:
    """One row per finished run: its target seed, what it ran under (input scaling,
    reading, precision [bits], targets per set, network seed, training cycles, test
    tasks), nine features and four outcomes; and per input scaling, the names of the runs
    left out (diverged)."""
    rows, left_out = [], {}
    arms: dict[str, Arm] = {}
    for row, cfg in finished_runs(results_root, EXPERIMENT):
        if row.status != "complete":
            left_out.setdefault(scaling_of(cfg), []).append(row.run_name)
            continue
        arm = arms.setdefault(cfg.arm.model, Arm.load(cfg.arm.model, cfg.arm.ee_body))
        xyz, angles = drawn_targets(cfg, arm)
        frame = transitions(load_tasks(row.run_dir), read_metadata(row.run_dir)["targets_xyz"])
        timed = frame[~frame.diverged]
        rows.append(
            {
                "target_seed": targets_seed_of(cfg),
                "scaling": scaling_of(cfg),
                "reading": reading_of(cfg),
                "precision": int(cfg.adaptation.precision),
                "n_targets": int(cfg.n_targets),
                "network_seed": int(cfg.seed),
                "train_cycles": int(cfg.task.train_cycles),
                "test_tasks": int(cfg.task.n_test_tasks),
                **features(xyz, angles, arm, float(cfg.load.get("factor", 1.0))),
                "test_mean": float(timed[timed.phase == TEST].steps.mean()),
                "late_mean": float(timed[timed.late].steps.mean()),
                "paper_speedup": paper_speedup(frame),
                "matched_speedup": matched_speedup(frame),
            }
        )
    return pd.DataFrame(rows), left_out


def all_in(frame: pd.DataFrame, left_out: list[str]) -> bool:
    """Whether every one of the rule's ``N_SETS`` runs has finished: the complete ones
    (``frame``, :func:`study_frame`) and the diverged ones it left out together; the
    study judges nothing before."""
    return len(frame) + len(left_out) >= N_SETS


def halves(frame: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The rule's split by target seed: the permutation's first 75 fit, the rest judge."""
    order = np.random.default_rng(SPLIT_SEED).permutation(N_SETS)
    fitting = set(order[: N_SETS // 2].tolist())
    is_fit = frame.target_seed.isin(fitting)
    return frame[is_fit], frame[~is_fit]


def outcome_halves(frame: pd.DataFrame) -> list[tuple[str, pd.DataFrame, pd.DataFrame]]:
    """Per outcome, the fitting and judging halves of the runs that have it (an outcome
    with fewer than three runs in either half is left out)."""
    fit, judge = halves(frame)
    found = []
    for outcome in OUTCOMES:
        f, j = fit.dropna(subset=[outcome]), judge.dropna(subset=[outcome])
        if len(f) >= 3 and len(j) >= 3:
            found.append((outcome, f, j))
    return found


def _standardize(fit: pd.DataFrame, other: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    mean, sd = fit[list(FEATURES)].mean(), fit[list(FEATURES)].std(ddof=0).replace(0, 1)
    return ((fit[list(FEATURES)] - mean) / sd).to_numpy(), (
        (other[list(FEATURES)] - mean) / sd
    ).to_numpy()


@dataclass(frozen=True)
class Score:
    outcome: str
    model: str
    r2: float
    baseline_mean: float
    baseline_p95: float
    p: float


LIBRARIES = ("numpy", "pandas", "scikit-learn")  # what the kept results depend on


def held_out_scores(
    frame: pd.DataFrame, permutations: dict[str, int] = PERMUTATIONS
) -> list[Score]:
    """Held-out R^2 of both models per outcome, with the permutation baseline (1200
    model fits per outcome, kept by the frame's content: :mod:`~neuroarm.studies.common.kept`)."""
    compute = partial(_held_out_scores, frame, permutations)
    return kept("target_sets_scores", compute, (frame, permutations), __file__, LIBRARIES)


def _held_out_scores(frame: pd.DataFrame, permutations: dict[str, int]) -> list[Score]:
    scores = []
    for outcome, f, j in outcome_halves(frame):
        x_fit, x_judge = _standardize(f, j)
        y_fit, y_judge = f[outcome].to_numpy(), j[outcome].to_numpy()
        raw_fit, raw_judge = f[list(FEATURES)].to_numpy(), j[list(FEATURES)].to_numpy()
        models = {
            "linear": (LinearRegression, x_fit, x_judge),
            "forest": (forest, raw_fit, raw_judge),
        }
        for name, (make, xf, xj) in models.items():
            observed = r2_score(y_judge, make().fit(xf, y_fit).predict(xj))
            rng = np.random.default_rng(PERMUTATION_SEED)
            null = np.array([
                r2_score(y_judge, make().fit(xf, rng.permutation(y_fit)).predict(xj))
                for _ in range(permutations[name])
            ])  # fmt: skip
            p = (1 + np.sum(null >= observed)) / (1 + len(null))
            scores.append(Score(outcome, name, float(observed), float(null.mean()),
                                float(np.quantile(null, 0.95)), float(p)))  # fmt: skip
    return scores


def effects(frame: pd.DataFrame) -> pd.DataFrame:
    """Per outcome and feature: the standardized coefficient on all runs (HC3), its 95% CI,
    p and the Holm-adjusted p over the nine features."""
    rows = []
    z = (frame[list(FEATURES)] - frame[list(FEATURES)].mean()) / frame[list(FEATURES)].std(ddof=0)
    for outcome in OUTCOMES:
        data = pd.concat([z, frame[outcome]], axis=1).dropna()
        if len(data) <= len(FEATURES) + 1:
            continue
        fit = sm.OLS(data[outcome], sm.add_constant(data[list(FEATURES)])).fit(cov_type="HC3")
        ci = fit.conf_int()
        holm = multipletests(fit.pvalues[list(FEATURES)], method="holm")[1]
        for feature, p_holm in zip(FEATURES, holm, strict=True):
            rows.append({"outcome": outcome, "feature": feature,
                         "coefficient": float(fit.params[feature]),
                         "low": float(ci.loc[feature, 0]), "high": float(ci.loc[feature, 1]),
                         "p": float(fit.pvalues[feature]), "p (Holm)": float(p_holm)})  # fmt: skip
    return pd.DataFrame(rows)


def importances(frame: pd.DataFrame) -> pd.DataFrame:
    """The forest's permutation importance on the judging half (reported, not judged;
    kept by the frame's content)."""
    compute = partial(_importances, frame)
    return kept("target_sets_importances", compute, (frame,), __file__, LIBRARIES)


def _importances(frame: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for outcome, f, j in outcome_halves(frame):
        model = forest().fit(f[list(FEATURES)].to_numpy(), f[outcome].to_numpy())
        result = permutation_importance(model, j[list(FEATURES)].to_numpy(), j[outcome].to_numpy(),
                                        n_repeats=50, random_state=0)  # fmt: skip
        for feature, mean, sd in zip(
            FEATURES, result.importances_mean, result.importances_std, strict=True
        ):
            rows.append(
                {"outcome": outcome, "feature": feature, "importance": float(mean), "sd": float(sd)}
            )
    return pd.DataFrame(rows)


def matters(scores: list[Score], effect_rows: pd.DataFrame) -> dict[str, list[str]]:
    """Per outcome, the features that matter by the rule (possibly none)."""
    found = {}
    for outcome in OUTCOMES:
        linear = [s for s in scores if s.outcome == outcome and s.model == "linear"]
        mine = effect_rows[effect_rows.outcome == outcome] if not effect_rows.empty else effect_rows
        if not linear or mine.empty:
            continue
        beats = linear[0].p < 0.05
        found[outcome] = list(mine[mine["p (Holm)"] < 0.05].feature) if beats else []
    return found
