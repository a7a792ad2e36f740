"""The paper's "faster in test" split into the learning transient, the geometry and the rest.

For a group of runs (one experiment under one reading) every comparable task (known
origin, not diverged; :mod:`neuroarm.studies.common.transitions`) enters one least-squares
regression (statsmodels OLS, standard errors clustered by run):

    steps = a + b test + c distance + d start_reached + sum_k g_k early_k + sum_r f_r run_r

``test`` is 1 in the test phase; ``early_k`` is 1 for the training tasks of cycle k
before the last five (late training is the reference, so b is the test phase against
late training at equal distance and start); ``run_r`` are run fixed effects (each run has
its own targets). With an intercept and ``test`` among the regressors the residuals
average to zero in each phase, so the difference of the phase means splits exactly:

    m_train - m_test = sum_j beta_j (xbar_train,j - xbar_test,j)

and the terms are grouped as

- **rest** (the test dummy): -b, faster (> 0) or slower reaches on equal transitions;
- **transient** (the early-cycle dummies): the excess of the early cycles over late
  training, times their share of the training phase;
- **geometry** (distance): c times the drop of the mean transition distance;
- **start** (start_reached): d times the difference in reached starts;
- **runs' mix** (the run effects): runs weigh differently in the two phases (Table 1's
  runs have 20 N training tasks and 1000 test tasks each).

Each is given in percent of the training mean, with a 95% CI from the clustered
covariance V of beta: var(l' beta) = l' V l, l the group's mean differences (the mean
differences themselves taken as fixed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats

from neuroarm.studies.common.stats import CONFIDENCE, Estimate
from neuroarm.studies.common.transitions import LATE_CYCLES
from neuroarm.task.schedule import TEST, TRAIN

PARTS = ("rest", "transient", "geometry", "start", "runs' mix")


@dataclass(frozen=True)
class Split:
    """The phase difference of a group of runs and its parts, in % of the training mean."""

    total: float  # 100 (m_train - m_test) / m_train over the regression's tasks
    parts: dict[str, Estimate]
    n_runs: int
    n_tasks: int
    coefficients: dict[str, Estimate]  # steps per unit, for the report


def design(frames: dict[str, pd.DataFrame], late_cycles: int = LATE_CYCLES) -> pd.DataFrame:
    """The regression's rows: every task with a known origin that did not diverge, from
    each run's transition frame (``frames``: run id -> frame), with its run id."""
    rows = []
    for run, frame in frames.items():
        usable = frame[(frame.origin >= 0) & ~frame.diverged].copy()
        usable["run"] = run
        n_cycles = int(frame.cycle[frame.phase == TRAIN].max()) + 1
        usable["early"] = np.where(
            (usable.phase == TRAIN) & (usable.cycle < n_cycles - late_cycles), usable.cycle, -1
        )
        rows.append(usable)
    return pd.concat(rows, ignore_index=True)


def _regressors(data: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, list[str]]]:
    """The design matrix (intercept first) and which of its columns make each part."""
    x = pd.DataFrame({"const": 1.0, "test": (data.phase == TEST).astype(float)})
    x["distance"] = data.distance.to_numpy(float)
    x["start_reached"] = data.start_reached.astype(float).to_numpy()
    early = pd.get_dummies(data.early[data.early >= 0].astype(int), prefix="early", dtype=float)
    early = early.reindex(data.index, fill_value=0.0)
    runs = pd.get_dummies(data.run, prefix="run", dtype=float).iloc[:, 1:]  # first: reference
    x = pd.concat([x, early, runs], axis=1)
    x = x.loc[:, x.std() > 0].assign(const=1.0)  # a constant regressor says nothing
    x = x[["const", *[c for c in x.columns if c != "const"]]]
    groups = {
        "rest": [c for c in x.columns if c == "test"],
        "transient": [c for c in x.columns if c.startswith("early_")],
        "geometry": [c for c in x.columns if c == "distance"],
        "start": [c for c in x.columns if c == "start_reached"],
        "runs' mix": [c for c in x.columns if c.startswith("run_")],
    }
    return x, groups


def phase_split(frames: dict[str, pd.DataFrame], late_cycles: int = LATE_CYCLES) -> Split:
    """Fit the regression on ``frames`` (run id -> transition frame, each with a training
    and a test phase) and split the phase difference (module docstring)."""
    data = design(frames, late_cycles)
    x, groups = _regressors(data)
    y = data.steps.to_numpy(float)
    codes = pd.factorize(data.run)[0]
    fit = sm.OLS(y, x).fit(cov_type="cluster", cov_kwds={"groups": codes})
    beta, cov = fit.params, fit.cov_params()
    is_test = (data.phase == TEST).to_numpy()
    gap = x[~is_test].mean() - x[is_test].mean()  # xbar_train - xbar_test, per column
    m_train = y[~is_test].mean()
    n_clusters = len(frames)
    quantile = stats.t.ppf(0.5 + CONFIDENCE / 2, max(n_clusters - 1, 1))
    parts = {}
    for name in PARTS:
        columns = groups[name]
        if not columns:
            parts[name] = Estimate(0.0, 0.0, 0.0)
            continue
        weights = gap[columns].to_numpy()
        value = float(weights @ beta[columns].to_numpy())
        se = float(np.sqrt(weights @ cov.loc[columns, columns].to_numpy() @ weights))
        parts[name] = Estimate(
            100 * value / m_train,
            100 * (value - quantile * se) / m_train,
            100 * (value + quantile * se) / m_train,
        )
    coefficients = {}
    for name in ("test", "distance", "start_reached"):
        if name in beta.index:
            se = float(np.sqrt(cov.loc[name, name]))
            b = float(beta[name])
            coefficients[name] = Estimate(b, b - quantile * se, b + quantile * se)
    return Split(
        total=float(100 * (m_train - y[is_test].mean()) / m_train),
        parts=parts,
        n_runs=n_clusters,
        n_tasks=len(y),
        coefficients=coefficients,
    )


def across_runs(values: list[float]) -> Estimate:
    """Mean of per-run values with its 95% t interval over the runs (NaN values left out;
    no interval below two runs)."""
    data = np.asarray([v for v in values if np.isfinite(v)], dtype=float)
    if len(data) == 0:
        return Estimate(float("nan"))
    mean = float(data.mean())
    if len(data) < 2:
        return Estimate(mean)
    half = stats.t.ppf(0.5 + CONFIDENCE / 2, len(data) - 1) * data.std(ddof=1) / np.sqrt(len(data))
    return Estimate(mean, mean - half, mean + half)
