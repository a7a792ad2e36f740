"""The paper's study (comparison, Table 1, the build of every output) on synthetic run
records whose distributions we know."""

import json
import shutil
from pathlib import Path

import matplotlib.image
import numpy as np
import pandas as pd
import pytest
from conftest import analysis_settings
from scipy import stats
from synthetic import task_table

from neuroarm.recording import parsed_cache
from neuroarm.recording.records import METADATA_FILE, TASKS_TABLE
from neuroarm.studies.common import drawn as drawn_module
from neuroarm.studies.common.comparison import Comparison
from neuroarm.studies.common.experiments import DuplicateRuns, collect, published
from neuroarm.studies.common.stats import (
    compare_phases,
)
from neuroarm.studies.common.verdicts import (
    DIRECTION,
    NOT_REPRODUCED,
    NOT_RUN,
    REPRODUCED,
    SEEDS_DISAGREE,
)
from neuroarm.studies.paper import outputs as paper
from neuroarm.studies.paper.outputs import NoRuns
from neuroarm.studies.paper.table1 import table1_frame
from neuroarm.studies.registry import build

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


def write_fig4(root: Path) -> Path:
    """Fig 4 runs whose means sit on the paper's Table 1 values (4 and 5 targets)."""
    rows = {r["targets"]: r for r in published()["table1"]["rows"]}
    for n in (4, 5):
        write_run(
            root,
            "fig4_target_count",
            f"t{n}",
            train=normal_steps(rows[n]["mean_train"], 60, 400, n),
            test=normal_steps(rows[n]["mean_test"], 60, 1000, 10 + n),
            n_targets=n,
            n_neurons=5000,
            learning_rate=5e-5,
            task_name="paper",
        )
    return root


@pytest.fixture
def fig4_root(tmp_path):
    return write_fig4(tmp_path)


@pytest.fixture(scope="module")
def fig4_built(tmp_path_factory):
    """The paper's outputs and the readings report built once (n_resamples=200) from
    :func:`write_fig4`'s runs: (results root, out folder, the files written). Tests copy
    the folder before they change it."""
    root = write_fig4(tmp_path_factory.mktemp("fig4"))
    out = tmp_path_factory.mktemp("fig4_out") / "serial"
    with pytest.MonkeyPatch.context() as patch:  # uncached: nothing parsed or drawn before
        patch.setattr(parsed_cache, "CACHE", fig4_cache(tmp_path_factory) / "parsed")
        patch.setattr(parsed_cache, "MEASURES", fig4_cache(tmp_path_factory) / "measures")
        return root, out, build(analysis_settings(root, out, n_resamples=200))


def fig4_cache(factory) -> Path:
    """The cache folder fig4_built starts empty and fills (one per test session)."""
    return factory.getbasetemp() / "fig4_cache"


def test_the_phase_statistics_of_a_run_against_independent_computations(fig4_root):
    """Means by numpy, the speed-up by hand, Welch's p from its formula (t and the
    Welch-Satterthwaite degrees of freedom); the CIs' levels and coverage are pinned by
    tests/studies/test_verdict_rules.py on data where a narrower or wider interval fails."""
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


@pytest.mark.reports
def test_studies_side_by_side_write_the_bytes_of_one_after_another(
    fig4_built, tmp_path_factory, monkeypatch
):
    """jobs=2 (two processes) and jobs=1 from a cache that holds every figure, against
    jobs=1 from an empty cache (fig4_built; the paper's and the readings' outputs): the
    same files, byte for byte (written outside the results root, whose listing the
    sources files hold)."""
    root, serial_out, serial = fig4_built
    parallel_out = tmp_path_factory.mktemp("outputs") / "parallel"
    build(analysis_settings(root, parallel_out, n_resamples=200, jobs=2))
    warm_out = tmp_path_factory.mktemp("outputs") / "warm"
    monkeypatch.setattr(parsed_cache, "CACHE", fig4_cache(tmp_path_factory) / "parsed")
    monkeypatch.setattr(parsed_cache, "MEASURES", fig4_cache(tmp_path_factory) / "measures")
    drawings = []
    monkeypatch.setattr(drawn_module, "_drawn_bytes", lambda *a: drawings.append(a))
    build(analysis_settings(root, warm_out, n_resamples=200))
    assert drawings == []  # every figure came from the cache fig4_built filled
    names = sorted(p.relative_to(serial_out) for p in serial)
    assert len(names) > 20
    for out in (parallel_out, warm_out):
        assert sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file()) == names
        for name in names:
            assert (serial_out / name).read_bytes() == (out / name).read_bytes(), (out, name)


@pytest.mark.reports
def test_build_writes_every_file_on_partial_results(fig4_built):
    _, out, written = fig4_built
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
    written = build(analysis_settings(root / "none", root / "out", n_resamples=200))
    return root / "out", written


@pytest.mark.reports
def test_build_with_no_runs_at_all(no_runs_build):
    out, written = no_runs_build
    # Figs 1-5, load sensitivity and 5 learning-curve sets (png + pdf: 22), Table 1 (3),
    # comparison.md, comparison_runs.md and comparison.csv (3), paper_vs_us.png (1),
    # claims.md (1: the claims rule waits for the causes study); and in sources/ a file
    # per study built (paper, readings)
    assert len([p for p in written if p.parent.name != "sources"]) == 30
    assert {p.name for p in written if p.parent.name == "sources"} == {
        "paper.json",
        "readings.json",
    }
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
def test_no_runs_never_replace_a_stored_report(fig4_built, tmp_path):
    out = tmp_path / "figures"
    shutil.copytree(fig4_built[1], out)
    before = (out / "comparison.md").read_text()
    empty = analysis_settings(tmp_path / "typo", out, n_resamples=200, outputs=["paper"])
    with pytest.raises(NoRuns, match=r"no runs of the paper's experiments under .*typo"):
        build(empty)
    write_run(tmp_path / "typo", "smoke", "tiny", train=[100], test=[100])  # not an experiment
    with pytest.raises(NoRuns):
        build(empty)
    assert (out / "comparison.md").read_text() == before
    forced = analysis_settings(tmp_path / "typo", out, n_resamples=200, replace_with_empty=True)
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
    written = build(analysis_settings(fig4_root, tmp_path / "out", n_resamples=200))
    assert sorted(p.name for p in written) == sorted(p.name for p in no_runs_build[1])


@pytest.mark.reports
def test_an_error_midway_leaves_the_stored_outputs_as_they_were(fig4_built, tmp_path, monkeypatch):
    root, built, _ = fig4_built
    out = tmp_path / "out"
    shutil.copytree(built, out)
    stored = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def broken(*args, **kwargs):
        raise RuntimeError("simulated failure after the figures")

    monkeypatch.setattr(paper, "comparison_markdown", broken)
    with pytest.raises(RuntimeError, match="simulated failure"):
        build(analysis_settings(root, out, n_resamples=200, seed=1, outputs=["paper"]))
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == stored, "none replaced"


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
    settings = analysis_settings(
        Path("runs"), Path("out"),
        readings={"fit": ["fig5a_all_timeouts"], "holdout_targets": [5, 9]},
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


def test_a_figure_whose_panels_vary_the_load_does_not_name_the_readings_load():
    reading = "gravity x4 / mid / scaling calibrate"
    assert paper._label(reading) == (
        "reading gravity x4 / mid, input map sct, input scaling calibrate"
    )
    assert paper._label(reading, load_per_panel=True) == (
        "reading (load per panel) / mid, input map sct, input scaling calibrate"
    )
    assert paper._label(None) == paper._label(None, load_per_panel=True) == "every run"


def test_the_load_table_gives_the_seeds_spread_status_and_input(tmp_path):
    from neuroarm.studies.paper.report import load_sensitivity_markdown

    common = {"n_targets": 3, "n_neurons": 5000, "task_name": "paper", "learning_rate": 1e-3}
    for seed, train in ((0, 500), (1, 700)):
        write_run(tmp_path, "load_sensitivity", f"g{seed}", train=exact_steps(train, 60),
                  test=exact_steps(400, 200), seed=seed, **common)  # fmt: skip
    write_run(tmp_path, "load_sensitivity", "p0", train=exact_steps(450, 60),
              test=exact_steps(350, 200), load="point_mass", **common)  # fmt: skip
    write_run(tmp_path, "load_sensitivity", "p1", train=[300], test=[], load="point_mass",
              seed=1, status="diverged", **common)  # fmt: skip
    study = collect(tmp_path)
    lines = load_sensitivity_markdown(study, Comparison(study, published(), N_RESAMPLES, 0))
    header, _, *body = lines.splitlines()
    columns = header.split(" | ")
    rows = {}
    for line in body:
        cells = line.split(" | ")
        rows[cells[0], cells[1]] = dict(zip(columns, cells, strict=True))
    gravity = rows["| extra_gravity", "0.001"]
    assert (gravity["seeds"], gravity["status"], gravity["scale"]) == ("0, 1", "complete", "paper")
    assert gravity["input saturated"] == "0 of 2"  # the synthetic tables clip nothing
    # (500 + 700) / 2 = 600; sd = sqrt((100^2 + 100^2) / 1) = 141.4
    assert gravity["mean training [steps]"] == "600.0 ± 141.4"
    assert gravity["mean test [steps]"] == "400.0 ± 0.0"
    point = rows["| point_mass", "0.001"]
    assert point["status"] == "diverged: seed 1"
    assert point["mean training [steps]"] == "450.0 (one seed)"  # the diverged seed left out
    assert rows["| point_mass", "0.0001"]["status"] == NOT_RUN
