"""The analysis stage on synthetic run records whose distributions we know."""

import json
import math
import time
import warnings

import matplotlib.image
import numpy as np
import pandas as pd
import pytest
from scipy import stats
from synthetic import task_table

from neuroarm.runs.records import METADATA_FILE, TASKS_TABLE
from neuroarm.studies.common.experiments import DuplicateRuns, collect, published
from neuroarm.studies.common.settings import AnalysisSettings
from neuroarm.studies.common.stats import (
    Estimate,
    bootstrap_mean,
    bootstrap_speedup,
    compare_phases,
    welch_p,
)
from neuroarm.studies.common.verdicts import (
    DIRECTION,
    NOT_REPRODUCED,
    NOT_RUN,
    REPRODUCED,
    SEEDS_DISAGREE,
)
from neuroarm.studies.paper import outputs as paper
from neuroarm.studies.paper.comparison import Comparison
from neuroarm.studies.paper.outputs import NoRuns
from neuroarm.studies.paper.table1 import table1_frame
from neuroarm.studies.registry import build
from neuroarm.viz import curves, figures

N_RESAMPLES = 999


def write_run(
    root, experiment, name, *, train, test, seed=0, profile="paper", max_steps=2000, **meta
):
    """A run record with the given training and test steps (2000 = timeout)."""
    run_dir = root / experiment / name
    run_dir.mkdir(parents=True)
    task_table(train, test, max_steps).to_parquet(run_dir / TASKS_TABLE)
    metadata = {
        "experiment_name": experiment,
        "seed": seed,
        "profile": profile,
        "status": "complete",
        "load": "extra_gravity",
        **meta,
    }
    (run_dir / METADATA_FILE).write_text(json.dumps(metadata))
    config = CONFIG_YAML.replace("max_steps: 2000", f"max_steps: {max_steps}")
    (run_dir / "config.yaml").write_text(config)
    return run_dir


CONFIG_YAML = """
n_neurons: 5000
learning_rate: 5.0e-05
n_targets: 4
load: {name: extra_gravity, factor: 4.0}
task: {threshold: 0.02, max_steps: 2000, train_phase: true, train_cycles: 20, n_test_tasks: 1000}
arm:
  adapted_joints: [0, 1, 2, 3, 4]
  targets: {perturbation: 0.6, min_separation: 0.15}
  input_scaling: {mode: calibrate, calibration_load: run, n_std: 2.0}
adaptation: {radius: null, n_ensembles: 5, backend: fused}
controller: {kv: null, null_kd: 10.0}
"""


def exact_steps(mean, n):
    """n values spread symmetrically +-100 around ``mean``: their mean is ``mean``."""
    half = (np.arange(n // 2) % 100) + 1.0
    return np.r_[mean - half, mean + half]


def normal_steps(mean, sd, n, seed):
    rng = np.random.default_rng(seed)
    return np.clip(rng.normal(mean, sd, n), 1, 2000).round()


@pytest.fixture
def fig4_root(tmp_path):
    """Fig 4 runs whose means sit on the paper's Table 1 values (4 and 5 targets)."""
    rows = {r["targets"]: r for r in published()["table1"]["rows"]}
    for n in (4, 5):
        write_run(
            tmp_path,
            "fig4_target_count",
            f"t{n}",
            train=normal_steps(rows[n]["mean_train"], 60, 400, n),
            test=normal_steps(rows[n]["mean_test"], 60, 1000, 10 + n),
            n_targets=n,
            n_neurons=5000,
            learning_rate=5e-5,
            task_name="paper",
        )
    return tmp_path


def test_the_phase_statistics_of_a_run_against_independent_computations(fig4_root):
    """Means by numpy, the speed-up by hand, Welch's p from its formula (t and the
    Welch-Satterthwaite degrees of freedom); the CIs' levels and coverage are pinned by
    tests/test_verdict_rules.py on data where a narrower or wider interval fails."""
    tasks = pd.read_parquet(fig4_root / "fig4_target_count" / "t5" / TASKS_TABLE)
    result = compare_phases(tasks, N_RESAMPLES, seed=3)
    test = tasks[tasks.phase == "test"].steps.to_numpy(float)
    train = tasks[tasks.phase == "train"].steps.to_numpy(float)
    assert result.test.value == pytest.approx(test.mean(), rel=1e-12)
    assert result.train.value == pytest.approx(train.mean(), rel=1e-12)
    va, vb = train.var(ddof=1) / len(train), test.var(ddof=1) / len(test)
    t = (train.mean() - test.mean()) / np.sqrt(va + vb)
    df = (va + vb) ** 2 / (va**2 / (len(train) - 1) + vb**2 / (len(test) - 1))
    expected_p = 2 * stats.t.sf(abs(t), df)
    assert expected_p > 0 and result.p_value == pytest.approx(expected_p, rel=1e-6, abs=0)
    assert result.speedup.value == pytest.approx(
        100 * (train.mean() - test.mean()) / train.mean(), rel=1e-12
    )
    assert result.speedup.low < result.speedup.value < result.speedup.high
    assert result.completion_test == 1.0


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


def test_table1_rows_follow_the_verdict_rule(fig4_root):
    comparison = Comparison(collect(fig4_root), published(), N_RESAMPLES, 0)
    rows = {r.id: r for r in comparison.table1_rows()}
    # the synthetic means equal the published ones: inside our CI
    assert rows["table1_5_mean_test"].verdict == REPRODUCED
    assert rows["table1_5_mean_train"].verdict == REPRODUCED
    assert rows["table1_5_p_value"].verdict == REPRODUCED  # 1207 vs 1390: p < 0.05
    assert rows["table1_4_test_ci"].verdict == REPRODUCED
    for n in (6, 7, 8, 9):
        assert rows[f"table1_{n}_mean_test"].verdict == NOT_RUN
    assert "flagged" in rows["table1_6_train_ci"].published


def test_a_shifted_mean_is_direction_only_or_not_reproduced(tmp_path):
    write_run(
        tmp_path,
        "fig4_target_count",
        "t5",
        n_targets=5,
        train=normal_steps(1700, 50, 300, 1),
        test=normal_steps(1500, 50, 300, 2),
    )
    write_run(
        tmp_path,
        "fig4_target_count",
        "t9",
        n_targets=9,
        train=normal_steps(600, 50, 300, 3),
        test=normal_steps(900, 50, 300, 4),
    )
    rows = {r.id: r for r in Comparison(collect(tmp_path), published(), N_RESAMPLES, 0).rows()}
    assert rows["table1_5_mean_test"].verdict == DIRECTION, "test faster, as published"
    assert rows["table1_9_mean_test"].verdict == NOT_REPRODUCED, "test slower: opposite"
    assert rows["speedup_5_6_9_5"].verdict == REPRODUCED  # 11.8% is within 5 pp of 15
    assert rows["speedup_5_6_9_9"].verdict == NOT_REPRODUCED


def test_timeout_claims(tmp_path):
    write_run(
        tmp_path,
        "fig5_training_variants",
        "A",
        task_name="no_learning",
        train=np.full(60, 2000),
        test=np.full(100, 2000),
    )
    write_run(
        tmp_path,
        "fig3_learning_rate",
        "lr1e-5",
        learning_rate=1e-5,
        train=np.r_[np.full(40, 2000), [1500] * 20],
        test=np.r_[np.full(30, 2000), [800] * 20],
    )
    write_run(
        tmp_path,
        "fig5_training_variants",
        "B",
        task_name="frozen_test",
        train=normal_steps(900, 100, 60, 1),
        test=np.r_[np.full(60, 2000), [900] * 40],
    )
    rows = {r.id: r for r in Comparison(collect(tmp_path), published(), N_RESAMPLES, 0).rows()}
    assert rows["fig5a_all_timeouts"].verdict == REPRODUCED
    assert rows["fig5a_all_timeouts"].ours == "100.0"
    assert rows["fig5b_test_timeouts"].verdict == DIRECTION  # 60% of the test tasks
    assert rows["fig5d_train_mean"].verdict == NOT_RUN
    assert rows["lr_1e-5_timeouts"].verdict == REPRODUCED  # 64% time out, mode at 2000


def test_seeds_give_per_seed_verdicts_and_spread(tmp_path):
    for seed, shift in enumerate((0, 0, 400)):
        write_run(
            tmp_path,
            "fig4_target_count",
            f"t4s{seed}",
            n_targets=4,
            seed=seed,
            train=exact_steps(714.071 + shift, 300),
            test=exact_steps(757.324 + shift, 600),
        )
    row = next(
        r
        for r in Comparison(collect(tmp_path), published(), N_RESAMPLES, 0).rows()
        if r.id == "table1_4_mean_test"
    )
    # pooled, the third seed's +400 moves the mean 133 steps (18%) off: outside the margin
    assert row.verdict == DIRECTION
    assert row.seeds.startswith("2/3 reproduced")
    assert "±" in row.spread


def test_paper_profile_is_preferred_over_quick(tmp_path):
    write_run(
        tmp_path,
        "fig4_target_count",
        "quick",
        n_targets=4,
        profile="quick",
        train=np.full(10, 100),
        test=np.full(10, 100),
    )
    assert collect(tmp_path)["fig4_target_count"][4].profile == "quick"
    write_run(
        tmp_path,
        "fig4_target_count",
        "paper",
        n_targets=4,
        train=np.full(10, 700),
        test=np.full(10, 750),
    )
    chosen = collect(tmp_path)["fig4_target_count"][4]
    assert chosen.profile == "paper" and chosen.runs[0].name == "paper"


def test_histogram_panels_axes_and_missing_runs():
    tasks = pd.DataFrame(
        {
            "phase": ["train"] * 5 + ["test"] * 5,
            "steps": [2000, 1500, 900, 800, 700, 650, 600, 2000, 500, 550],
        }
    )
    tasks["diverged"] = [False] * 9 + [True]
    figure = figures.histograms("Fig 2", [("2500 neurons", tasks), ("5000 neurons", None)])
    first, second = figure.axes
    # the counts under the label (the diverged test task is not timed), the letters left
    assert first.get_title() == "2500 neurons\ntraining n=5, test n=4 (1 diverged)"
    assert second.get_title() == "5000 neurons"
    assert [ax.get_title(loc="left") for ax in (first, second)] == ["A", "B"]
    assert first.get_xlabel() == figures.STEPS_LABEL
    assert first.get_ylabel() == figures.TASKS_LABEL
    # one legend for the figure, none on a panel's data
    assert first.get_legend() is None
    (legend,) = figure.legends
    assert [t.get_text() for t in legend.get_texts()] == ["training", "test"]
    colors = {p.get_facecolor()[:3] for p in first.patches}
    assert len(colors) == 2, "blue training bars and orange test bars"
    assert any(t.get_text() == figures.NOT_RUN for t in second.texts)


def test_a_one_panel_figure_has_no_letter_and_letters_end_at_z():
    tasks = pd.DataFrame({"phase": ["train", "test"], "steps": [900, 500]})
    (only,) = figures.histograms("one", [("run", tasks)]).axes
    assert only.get_title(loc="left") == ""
    assert figures.panel_letter(0) == "A" and figures.panel_letter(25) == "Z"
    with pytest.raises(ValueError, match="no letter for panel 26"):
        figures.panel_letter(26)


def test_a_learning_curve_of_several_seeds_is_their_mean_at_each_task():
    # two seeds of a 4-task schedule; by hand, the seeds' mean at tasks 0-3 is
    # 150, 250, 350, 450 and its rolling mean over 2 tasks 150, 200, 300, 400
    tasks = pd.DataFrame({"phase": ["train", "train", "test", "test"] * 2,
                          "steps": [100, 200, 300, 400, 200, 300, 400, 500],
                          "seed": [0] * 4 + [1] * 4})  # fmt: skip
    assert list(curves.task_numbers(tasks)) == [0, 1, 2, 3, 0, 1, 2, 3]
    ax = curves.learning_curves("two seeds", [("run", tasks)], window=2).axes[0]
    (line,) = ax.get_lines()
    assert list(line.get_xdata()) == [0, 1, 2, 3]
    assert list(line.get_ydata()) == [150.0, 200.0, 300.0, 400.0]


@pytest.mark.reports
def test_build_writes_every_file_on_partial_results(fig4_root, tmp_path):
    out = tmp_path / "figures"
    written = build(AnalysisSettings(fig4_root, out, n_resamples=N_RESAMPLES))
    names = {p.name for p in written}
    for stem in (
        "fig1_block_diagram",
        "fig2_ensemble_size",
        "fig3_learning_rate",
        "fig4_target_count",
        "fig5_training_variants",
        "load_sensitivity",
        "learning_curves_fig4_target_count",
    ):
        assert {f"{stem}.png", f"{stem}.pdf"} <= names
        image = matplotlib.image.imread(out / f"{stem}.png")
        assert image.shape[0] > 200 and image.std() > 0.01, f"{stem}.png is not blank"
    assert "paper_vs_us.png" in names
    table = pd.read_csv(out / "table1.csv")
    assert list(table.targets) == [4, 5, 6, 7, 8, 9]
    assert not np.isnan(table.loc[0, "mean test (ours)"])
    assert np.isnan(table.loc[2, "mean test (ours)"])
    assert "\\toprule" in (out / "table1.tex").read_text()
    report = (out / "comparison.md").read_text()
    assert report.startswith("# Does the paper hold?")
    assert "Verdicts" in report and NOT_RUN in report
    # the run list is a file of its own, which the report names with its count
    runs = (out / "comparison_runs.md").read_text()
    assert "fig4_target_count / 4 targets" in runs and "fig4_target_count /" not in report
    n_runs = runs.count("\n- ")
    assert (
        f"{n_runs} runs, one line each with its numbers and directory: `comparison_runs.md`"
        in report
    )
    assert "load: extra_gravity, factor=4.0" in report
    comparison = pd.read_csv(out / "comparison.csv")
    assert set(comparison.verdict) <= {REPRODUCED, NOT_REPRODUCED, DIRECTION, NOT_RUN}
    assert len(comparison) == 30 + 13


@pytest.fixture(scope="module")
def no_runs_build(tmp_path_factory):
    """What a build over a results root with no runs writes: (out folder, files)."""
    root = tmp_path_factory.mktemp("no_runs")
    written = build(AnalysisSettings(root / "none", root / "out", n_resamples=200))
    return root / "out", written


@pytest.mark.reports
def test_build_with_no_runs_at_all(no_runs_build):
    out, written = no_runs_build
    # Figs 1-5, load sensitivity and 5 learning-curve sets (png + pdf: 22), Table 1 (3),
    # comparison.md, comparison_runs.md and comparison.csv (3), paper_vs_us.png (1)
    assert len(written) == 29
    assert set(pd.read_csv(out / "comparison.csv").verdict) == {NOT_RUN}


def test_means_are_printed_as_steps_and_p_values_as_p(fig4_root):
    rows = {r.id: r for r in Comparison(collect(fig4_root), published(), N_RESAMPLES, 0).rows()}
    assert rows["table1_5_mean_train"].ours == f"{float(rows['table1_5_mean_train'].ours):.1f}"
    p_text = rows["table1_5_p_value"].ours
    p = float(p_text)
    assert 0 < p < 1 and p_text == f"{p:.3g}", "three significant digits, never 0.0"
    assert float(f"{p:.3g}") == pytest.approx(p, rel=5e-3)


def test_widening_a_ci_never_makes_a_mean_reproduced(tmp_path):
    """The same mean 25% off the paper's, once with a tight and once with a wide CI."""
    published_mean = published()["table1"]["rows"][0]["mean_test"]  # 757.324, 4 targets
    off = published_mean * 1.25
    spreads = {"tight": 5.0, "wide": 800.0}
    verdicts, in_ci = {}, {}
    for name, spread in spreads.items():
        test = np.r_[np.full(20, off - spread), np.full(20, off + spread)]
        write_run(tmp_path / name, "fig4_target_count", "t4", n_targets=4,
                  train=exact_steps(700, 200), test=test)  # fmt: skip
        rows = Comparison(collect(tmp_path / name), published(), N_RESAMPLES, 0).table1_rows()
        row = next(r for r in rows if r.id == "table1_4_mean_test")
        verdicts[name], in_ci[name] = row.verdict, row.in_ci
    assert in_ci == {"tight": "no", "wide": "yes"}, "the wide CI does cover the paper's mean"
    assert verdicts["tight"] != REPRODUCED and verdicts["wide"] != REPRODUCED


def test_timeouts_count_at_the_runs_own_max_steps(tmp_path):
    """A run with task.max_steps=500: 500 is a timeout there, not a fast reach."""
    write_run(
        tmp_path,
        "fig5_training_variants",
        "A",
        task_name="no_learning",
        max_steps=500,
        train=np.full(15, 500),
        test=np.full(50, 500),
    )
    rows = {r.id: r for r in Comparison(collect(tmp_path), published(), N_RESAMPLES, 0).rows()}
    assert rows["fig5a_all_timeouts"].verdict == REPRODUCED
    assert rows["fig5a_all_timeouts"].ours == "100.0"


def test_a_partial_run_gets_no_verdict(tmp_path):
    run_dir = write_run(
        tmp_path,
        "fig4_target_count",
        "t4",
        n_targets=4,
        train=exact_steps(714.071, 12),
        test=[],
    )
    meta = json.loads((run_dir / METADATA_FILE).read_text())
    (run_dir / METADATA_FILE).write_text(json.dumps({**meta, "status": "running"}))
    rows = {r.id: r for r in Comparison(collect(tmp_path), published(), N_RESAMPLES, 0).rows()}
    assert rows["table1_4_mean_test"].verdict == "partial: 12 of 1080 tasks (seed 0)"
    assert rows["table1_4_mean_test"].ours == ""


@pytest.mark.reports
def test_no_runs_never_replace_a_stored_report(fig4_root, tmp_path):
    out = tmp_path / "figures"
    build(AnalysisSettings(fig4_root, out, n_resamples=200, outputs=("paper",)))
    before = (out / "comparison.md").read_text()
    empty = AnalysisSettings(tmp_path / "typo", out, n_resamples=200, outputs=("paper",))
    with pytest.raises(NoRuns, match=r"no runs of the paper's experiments under .*typo"):
        build(empty)
    write_run(tmp_path / "typo", "smoke", "tiny", train=[100], test=[100])  # not an experiment
    with pytest.raises(NoRuns):
        build(empty)
    assert (out / "comparison.md").read_text() == before
    forced = AnalysisSettings(tmp_path / "typo", out, n_resamples=200, replace_with_empty=True)
    build(forced)
    assert (out / "comparison.md").read_text() != before


@pytest.mark.reports
def test_a_truncated_task_table_skips_that_run_and_finishes_the_rest(
    fig4_root, tmp_path, caplog, no_runs_build
):
    table = fig4_root / "fig4_target_count" / "t5" / TASKS_TABLE
    table.write_bytes(table.read_bytes()[:100])
    study = collect(fig4_root)
    assert 5 not in study["fig4_target_count"] and 4 in study["fig4_target_count"]
    assert "skipping" in caplog.text and "t5" in caplog.text
    written = build(AnalysisSettings(fig4_root, tmp_path / "out", n_resamples=200))
    assert sorted(p.name for p in written) == sorted(p.name for p in no_runs_build[1])


@pytest.mark.reports
def test_an_error_midway_leaves_the_stored_outputs_as_they_were(fig4_root, tmp_path, monkeypatch):
    out = tmp_path / "out"
    build(AnalysisSettings(fig4_root, out, n_resamples=200, outputs=("paper",)))
    stored = {p.name: p.read_bytes() for p in out.iterdir()}

    def broken(*args, **kwargs):
        raise RuntimeError("simulated failure after the figures")

    monkeypatch.setattr(paper, "comparison_markdown", broken)
    with pytest.raises(RuntimeError, match="simulated failure"):
        build(AnalysisSettings(fig4_root, out, n_resamples=200, seed=1, outputs=("paper",)))
    assert {p.name: p.read_bytes() for p in out.iterdir()} == stored, "no file replaced"


def test_the_same_figure_gives_the_same_pdf_bytes(tmp_path):
    written = []
    for folder in ("a", "b"):
        time.sleep(1.1)  # a creation date (seconds) would differ
        figure = curves.learning_curves("same", [("run", None)], window=5)
        (pdf,) = figures.save(figure, tmp_path / folder, "curve", formats=("pdf",))
        written.append(pdf.read_bytes())
    assert written[0] == written[1]


def test_a_pooled_match_that_most_seeds_miss_is_seeds_disagree(tmp_path):
    """Seeds 120 steps below, at and 120 above the published test mean (the margin is
    +-15% = 114 steps): pooled, the mean is the published one; 1 of 3 seeds has it."""
    for seed, shift in enumerate((-120, 0, 120)):
        write_run(
            tmp_path, "fig4_target_count", f"t4s{seed}", n_targets=4, seed=seed,
            train=exact_steps(714.071, 300), test=exact_steps(757.324 + shift, 600),
        )  # fmt: skip
    rows = {r.id: r for r in Comparison(collect(tmp_path), published(), N_RESAMPLES, 0).rows()}
    row = rows["table1_4_mean_test"]
    assert row.ours == "757.3"
    assert row.seeds.startswith("1/3 reproduced")
    assert row.verdict == SEEDS_DISAGREE


def test_two_readings_of_one_condition_are_told_apart(tmp_path):
    spec = write_run(tmp_path, "fig4_target_count", "spec", n_targets=4,
                     train=np.full(10, 900), test=np.full(10, 900))  # fmt: skip
    mid = write_run(tmp_path, "fig4_target_count", "mid", n_targets=4,
                    train=np.full(10, 300), test=np.full(10, 300))  # fmt: skip
    text = (mid / "config.yaml").read_text().replace("perturbation: 0.6", "perturbation: 0.4")
    (mid / "config.yaml").write_text(text)

    def region(perturbation):
        return lambda cfg: cfg.arm.targets.perturbation == perturbation

    assert collect(tmp_path, keep=region(0.6))["fig4_target_count"][4].runs[0] == spec
    assert collect(tmp_path, keep=region(0.4))["fig4_target_count"][4].runs[0] == mid


def test_published_numbers_are_marked_fit_or_hold_out():
    settings = AnalysisSettings(
        results_root=None, out_dir=None, readings_fit=("fig5a_all_timeouts",),
        readings_holdout_targets=(5, 9),
    )  # fmt: skip
    assert paper.claim_set("fig5a_all_timeouts", settings) == "fit"
    assert paper.claim_set("table1_9_p_value", settings) == "hold-out"
    assert paper.claim_set("speedup_5_6_9_5", settings) == "hold-out"
    assert paper.claim_set("fewer_tasks_2500", settings) == "hold-out"
    assert paper.claim_set("table1_4_mean_test", settings) == ""


def test_the_seed_spread_is_set_beside_the_papers_ci(tmp_path):
    from neuroarm.studies.paper.table1 import seed_spread

    for seed, shift in enumerate((0, 0, 400)):
        write_run(
            tmp_path, "fig4_target_count", f"t4s{seed}", n_targets=4, seed=seed,
            train=exact_steps(714.071, 300), test=exact_steps(757.324 + shift, 600),
        )  # fmt: skip
    spread = seed_spread(Comparison(collect(tmp_path), published(), N_RESAMPLES, 0))
    test = spread.set_index("phase").loc["test"]
    assert test["sd over seeds"] == pytest.approx(np.std([757.324, 757.324, 1157.324], ddof=1))
    assert test["paper CI half-width"] == pytest.approx((770.68 - 743.93) / 2)
    assert test["ratio"] > 10


def test_two_finished_runs_of_one_condition_and_seed_are_an_error_naming_both(tmp_path):
    write_run(tmp_path, "fig4_target_count", "a", train=[100], test=[100], n_targets=4)
    write_run(tmp_path, "fig4_target_count", "b", train=[200], test=[200], n_targets=4)
    with pytest.raises(
        DuplicateRuns, match=r"fig4_target_count / 4 targets / seed 0 .*/a and .*/b;"
    ):
        collect(tmp_path)
    # another seed, or an unfinished second run, is no duplicate
    meta = tmp_path / "fig4_target_count" / "b" / METADATA_FILE
    meta.write_text(json.dumps({**json.loads(meta.read_text()), "seed": 1}))
    assert collect(tmp_path)["fig4_target_count"][4].seeds == [0, 1]


def test_table1_marks_a_diverged_run_and_computes_nothing_from_it(tmp_path):
    write_run(tmp_path, "fig4_target_count", "t4", train=[300], test=[], n_targets=4,
              status="diverged")  # fmt: skip
    write_run(tmp_path, "fig4_target_count", "t5", train=[900] * 5, test=[800] * 5, n_targets=5)
    table = table1_frame(Comparison(collect(tmp_path), published(), N_RESAMPLES, 0))
    four, five = table.set_index("targets").loc[4], table.set_index("targets").loc[5]
    assert four["note (ours)"] == "diverged (seed 0): not computed"
    assert np.isnan(four["mean training (ours)"]) and four["training 95% CI (ours)"] == ""
    assert five["note (ours)"] == "" and five["mean test (ours)"] == 800
