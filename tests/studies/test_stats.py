"""The phase statistics (means, speed-ups, their bootstrap intervals, Welch's p),
worked by hand or against independent computations."""

import math
import warnings

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.studies.common.stats import (
    Estimate,
    bootstrap_mean,
    bootstrap_speedup,
    compare_phases,
    welch_p,
)

N_RESAMPLES = 999


def test_the_phase_counts_and_completion_of_a_hand_made_run():
    """Five training tasks (three reached, one timed out, one diverged) and two test tasks
    (one reached): completion counts every task of its phase, 3/5 and 1/2, while the
    steps' statistics leave the diverged task out (4 training and 2 test tasks)."""
    tasks = pd.DataFrame(
        {"phase": ["train"] * 5 + ["test"] * 2,
         "steps": [100, 200, 300, 2000, 50, 80, 2000],
         "reached": [True, True, True, False, False, True, False],
         "diverged": [False, False, False, False, True, False, False]}
    )  # fmt: skip
    result = compare_phases(tasks, 99, seed=0)
    assert (result.completion_train, result.completion_test) == (0.6, 0.5)
    assert (result.n_train, result.n_test, result.n_diverged) == (4, 2, 1)
    assert result.train.value == 650.0 and result.test.value == 1040.0


def test_welch_p_with_one_phase_all_timeouts_is_silent_and_by_formula():
    """Training: 20 timeouts at 2000 steps (no spread); test: 500, 520, ... (s^2 = 100 *
    20/19). Welch's t = 1490 / sqrt(s^2 / 20) with df = 19 (the zero-variance phase drops
    out of Welch-Satterthwaite), and scipy's precision-loss warning stays inside."""
    test = np.array([500.0, 520.0] * 10)
    t = 1490.0 / np.sqrt(100.0 * 20 / 19 / 20)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        p = welch_p(np.full(20, 2000.0), test)
    assert p == pytest.approx(2 * stats.t.sf(t, 19), rel=1e-9, abs=0)


def test_the_phase_statistics_are_reproducible_from_their_seed():
    """The same seed gives the same intervals; another seed other bootstrap intervals."""
    rng = np.random.default_rng(1)
    tasks = pd.DataFrame(
        {"phase": ["train"] * 30 + ["test"] * 30,
         "steps": np.r_[rng.normal(900, 80, 30), rng.normal(700, 80, 30)].round(),
         "reached": True, "diverged": False}
    )  # fmt: skip
    first, again, other = (compare_phases(tasks, 199, seed=s) for s in (4, 4, 5))
    for name in ("train", "test", "speedup"):
        assert getattr(first, name) == getattr(again, name)
        assert getattr(first, name).low != getattr(other, name).low


def test_the_speed_up_at_its_edges_worked_by_hand():
    """100 (m_train - m_test) / m_train. One task in a phase: no speed-up (nan). Two and
    two (the fewest with an interval): 1000 against 500 is 50%, inside a finite CI. Both
    phases without spread: 50% exactly, the interval collapsed onto it. Only training
    without spread (every task a timeout at 2000; test 500, 700, ...): 70%, with an
    interval around it, since the test tasks still vary."""
    assert math.isnan(bootstrap_speedup(np.array([1000.0]), np.array([500.0, 600.0]), 99, 0).value)
    assert math.isnan(bootstrap_speedup(np.array([900.0, 1100.0]), np.array([500.0]), 99, 0).value)
    two = bootstrap_speedup(np.array([900.0, 1100.0]), np.array([400.0, 600.0]), 99, 0)
    assert two.value == 50.0 and np.isfinite([two.low, two.high]).all() and two.contains(50.0)
    flat = bootstrap_speedup(np.full(5, 1000.0), np.full(5, 500.0), 99, 0)
    assert (flat.value, flat.low, flat.high) == (50.0, 50.0, 50.0)
    timeouts = bootstrap_speedup(np.full(10, 2000.0), np.array([500.0, 700.0] * 5), 99, 0)
    assert timeouts.value == 70.0 and timeouts.low < 70.0 < timeouts.high


def test_the_mean_at_its_edges_worked_by_hand():
    """No task: nan. One task, or tasks without spread: the mean with the interval
    collapsed onto it. Two tasks (500, 700): 600, inside a finite interval of width > 0."""
    assert math.isnan(bootstrap_mean(np.array([]), 99, 0).value)
    one, flat = bootstrap_mean(np.array([640.0]), 99, 0), bootstrap_mean(np.full(4, 2000.0), 99, 0)
    assert (one.value, one.low, one.high) == (640.0, 640.0, 640.0)
    assert (flat.value, flat.low, flat.high) == (2000.0, 2000.0, 2000.0)
    two = bootstrap_mean(np.array([500.0, 700.0]), 99, 0)
    assert two.value == 600.0 and two.low < two.high and two.contains(600.0)


def test_the_speed_up_ci_is_the_exact_percentile_interval_of_a_lattice():
    """Training flat at 1000 steps, test five tasks at 400 and five at 600: a resample's
    speed-up is 100 (1000 - m*) / 1000 = 60 - 2K, K ~ Binomial(10, 1/2) the resampled
    600s. P(K <= 1) = 0.011 < 0.025 < P(K <= 2) = 0.055, so the percentile interval's
    bounds are K = 8 and K = 2 exactly: [44, 56] (scipy.stats.binom, not the bootstrap)."""
    k = stats.binom(10, 0.5)
    low_k, high_k = k.ppf(0.025), k.ppf(0.975)
    assert (low_k, high_k) == (2, 8)
    estimate = bootstrap_speedup(np.full(10, 1000.0), np.array([400.0, 600.0] * 5), 9999, 0)
    assert estimate.value == 50.0
    assert (estimate.low, estimate.high) == pytest.approx((60 - 2 * high_k, 60 - 2 * low_k))


def test_the_speed_up_ci_is_the_percentile_interval_on_skewed_tasks():
    """Skewed phases (exponential steps): the interval is the percentile bootstrap's, as an
    independent numpy resampling (40000 two-sample resamples, its own generator) gives it,
    to within 1 point; BCa's low bound lies about 2.5 points above it on these tasks."""
    rng = np.random.default_rng(3)
    train = np.round(rng.exponential(1000, 20) + 200)
    test = np.round(rng.exponential(300, 20) + 200)
    draw = np.random.default_rng(11)
    a, b = train[draw.integers(0, 20, (40000, 20))], test[draw.integers(0, 20, (40000, 20))]
    resampled = 100 * (a.mean(axis=1) - b.mean(axis=1)) / a.mean(axis=1)
    low, high = np.percentile(resampled, [2.5, 97.5])
    estimate = bootstrap_speedup(train, test, 9999, 0)
    assert estimate.low == pytest.approx(low, abs=1.0)
    assert estimate.high == pytest.approx(high, abs=1.0)


def test_an_interval_contains_both_its_bounds():
    interval = Estimate(1.5, low=1.0, high=2.0)
    assert interval.contains(1.0) and interval.contains(2.0) and interval.contains(1.5)
    assert not interval.contains(0.999) and not interval.contains(2.001)


def test_the_mean_ci_covers_the_true_mean_of_a_known_distribution():
    """120 samples: a 95% interval covers the true mean ~114 times (sd 2.4); the bounds
    107-119 reject an 80% interval (~96) and an interval that is never wrong (120)."""
    rng = np.random.default_rng(0)
    hits = sum(
        bootstrap_mean(rng.normal(800, 100, 200), N_RESAMPLES, seed).contains(800)
        for seed in range(120)
    )
    assert 107 <= hits <= 119


def test_a_bootstrap_is_kept_by_its_values_and_computed_once(tmp_path, monkeypatch):
    """The same values, resamples and seed give the kept CI, equal to the first to the
    last bit; another value, seed or resample count computes anew."""
    from neuroarm.recording import parsed_cache
    from neuroarm.studies.common import stats as module

    monkeypatch.setattr(parsed_cache, "MEASURES", tmp_path)
    calls = []
    real = module.stats.bootstrap

    def counted(*args, **kwargs):
        calls.append(kwargs["n_resamples"])
        return real(*args, **kwargs)

    monkeypatch.setattr(module.stats, "bootstrap", counted)
    values = np.arange(50, dtype=float) ** 1.5
    first = bootstrap_mean(values, 999, 0)
    assert bootstrap_mean(values.copy(), 999, 0) == first and len(calls) == 1
    train, test = values + 100, values
    speedup = bootstrap_speedup(train, test, 999, 2)
    assert bootstrap_speedup(train, test, 999, 2) == speedup and len(calls) == 2
    changed = values.copy()
    changed[7] += 1e-9
    for args in ((changed, 999, 0), (values, 999, 1), (values, 998, 0)):
        bootstrap_mean(*args)
    assert bootstrap_speedup(test, train, 999, 2) != speedup  # the samples' order counts
    assert len(calls) == 6
    monkeypatch.setattr(module.stats, "bootstrap", real)
    monkeypatch.setattr(parsed_cache, "MEASURES", tmp_path / "cold")
    assert bootstrap_mean(values, 999, 0) == first  # computed cold: the same CI
