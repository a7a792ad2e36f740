"""PD only, PD + integral term, PD + SNN: whole runs, their names, the comparison report."""

import math
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from neuroarm.config.digest import config_digest
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.recording.runner import run
from neuroarm.studies.common.energy import (
    EnergyConstants,
    dense_macs_per_step,
    dense_uj_per_step,
)
from neuroarm.studies.common.energy import neuromorphic_uj_per_step as neuromorphic
from neuroarm.studies.controllers.blocks import controllers
from neuroarm.studies.controllers.measure import collect, comparison_words, summary
from neuroarm.task.schedule import TEST

CONSTANTS = EnergyConstants(23.6, 120.0, 81.0, 4.6, 5.0)


@pytest.mark.parametrize(("term", "label"), [("integral", "integral_ki"), ("none", "pd_only")])
def test_each_adaptive_term_runs_the_whole_protocol(tiny_config, term, label):
    run_dir = run(tiny_config(f"adaptation={term}"))
    assert label in run_dir.name and "x2_lr" not in run_dir.name
    tasks = load_tasks(run_dir)
    assert len(tasks) == 5 and set(tasks.phase) == {"train", "test"}
    assert tasks.spikes_per_step.isna().all(), "no network, no spikes"
    meta = read_metadata(run_dir)
    assert meta["status"] == "complete" and meta["adaptation"] == term


def test_the_network_records_its_activity_per_task(tiny_config):
    tasks = load_tasks(run(tiny_config()))
    assert (tasks.spikes_per_step > 0).all()
    assert (tasks.silent_fraction.between(0, 1)).all()
    train, test = tasks[tasks.phase == "train"], tasks[tasks.phase == TEST]
    assert (train.weight_updates_per_step == 50 * 2 * 5).all(), "N x n_output while learning"
    assert (test.weight_updates_per_step > 0).all(), "the paper's test phase keeps learning"


def test_the_terms_have_their_own_digests_and_the_network_keeps_its_old_one(compose_config):
    network, integral, none = (
        compose_config(f"adaptation={term}") for term in ("default", "integral", "none")
    )
    assert len({config_digest(c) for c in (network, integral, none)}) == 3
    # Fig 3's default run's directory, as committed before adaptation.name existed (with
    # the tfww input map, which every record of that time used)
    fig3 = compose_config(
        "+experiment=fig3_learning_rate", "learning_rate=5e-5", "adaptation.input_map=tfww",
        "arm.input_scaling.mode=calibrate",
    )  # fmt: skip
    assert fig3.run_name == "jaco2_extra_gravity_paper_n5000x5_lr5e-05_t3_s0_7060bf8e"
    for term in ("integral", "none"):  # they scale no input: the scaling mode is not theirs
        calibrated = compose_config(f"adaptation={term}", "arm.input_scaling.mode=calibrate")
        assert config_digest(calibrated) == config_digest(compose_config(f"adaptation={term}"))
    other_ki = compose_config("adaptation=integral", "adaptation.integral.ki=7.0")
    assert config_digest(other_ki) != config_digest(integral)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["adaptation=integral", "adaptation.integral.ki=-2"], "adaptation.integral.ki=-2"),
        (["adaptation=integral", "adaptation.integral.limit=nan"], "adaptation.integral.limit"),
        (["adaptation.name=pid"], "adaptation.name='pid' is not allowed"),
    ],
)
def test_bad_terms_are_refused_before_any_step(tmp_path, overrides, message):
    import subprocess
    import sys

    from conftest import ROOT

    result = subprocess.run(
        [sys.executable, str(ROOT / "reproduce/run.py"), *overrides, f"results_root={tmp_path}"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert result.returncode == 2
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_the_comparison_recomputes_from_the_stored_counts(tiny_config, tmp_path):
    for term in ("default", "integral", "none"):
        run(tiny_config(f"adaptation={term}", "experiment_name=controllers"))
    runs = collect(tmp_path / "results")
    table = summary(runs, CONSTANTS, n_resamples=200, seed=0).set_index("controller")
    assert len(table) == 3
    snn = next(r for r in runs if r.controller == "network").tasks
    steps = snn.steps.to_numpy(float)
    spikes = float((snn.spikes_per_step * steps).sum() / steps.sum())
    updates = float((snn.weight_updates_per_step * steps).sum() / steps.sum())
    row = table.loc["PD + SNN (the paper's)"]
    assert row.spikes_per_step == pytest.approx(spikes)
    assert row.energy_neuromorphic_uj == pytest.approx(
        neuromorphic(100, 5, spikes, updates, CONSTANTS)
    )
    macs = dense_macs_per_step(100, 11, 5, updates)
    assert row.energy_dense_uj == pytest.approx(dense_uj_per_step(macs, CONSTANTS))
    integral = table.loc["PD + integral term"]
    assert math.isnan(integral.energy_neuromorphic_uj)
    assert integral.energy_dense_uj == pytest.approx(5 * 9.6e-6)
    assert table.loc["PD only"].energy_dense_uj == 0.0
    reached = pd.concat([r.tasks for r in runs if r.controller == "none"]).reached.mean()
    assert table.loc["PD only"].reached_pct == pytest.approx(100 * reached)


def test_records_made_before_the_activity_was_counted_still_load(tiny_config):
    run_dir = run(tiny_config())
    table = pd.read_parquet(run_dir / "tasks.parquet")
    old = table.drop(
        columns=[c for c in table.columns if c.endswith("_per_step")]
        + ["rate_hz", "silent_fraction"]
    )
    old.to_parquet(run_dir / "tasks.parquet", index=False)
    loaded = load_tasks(Path(run_dir))
    assert loaded.spikes_per_step.isna().all() and len(loaded) == len(table)


def test_pd_only_reaches_exactly_as_the_network_at_learning_rate_zero(tiny_config, tmp_path):
    """lr 0 keeps the decoders at their initial zeros, so the network adds exactly 0 N m:
    the same reaches as no adaptive term at all (the report says which is which)."""
    columns = ["phase", "task", "steps", "reached", "final_error"]
    frozen = load_tasks(run(tiny_config("learning_rate=0")))[columns]
    pd_only = load_tasks(run(tiny_config("adaptation=none")))[columns]
    pd.testing.assert_frame_equal(frozen, pd_only)


def test_the_run_plot_shows_spikes_per_task_below_the_learning_curve(tiny_config):
    from neuroarm.viz import curves

    network = load_tasks(run(tiny_config()))
    pd_only = load_tasks(run(tiny_config("adaptation=none")))
    with_activity = curves.learning_curve_with_activity("run", network, 2000)
    assert len(with_activity.axes) == 2
    assert "spikes per step" in with_activity.axes[1].get_ylabel()
    assert len(curves.learning_curve_with_activity("run", pd_only, 2000).axes) == 1


def _row(reached, test_mean, by_seed=None, **columns):
    by_seed = by_seed or f"{reached:.1f}"
    return SimpleNamespace(reached_pct=reached, test_mean=test_mean,
                           reached_pct_by_seed=by_seed, **columns)  # fmt: skip


@pytest.mark.parametrize(
    ("snn", "integral", "words"),
    [
        # reach 1.0 point apart is alike, 1.01 is a lead; 100 against 105 steps is within
        # 5% of 105 (5.25), 94 against 100 is not (6 > 5)
        ((81.0, 100.0), (80.0, 105.0), "the SNN and the integral term do alike"),
        ((81.01, 100.0), (80.0, 100.0), "the SNN does better than the integral term"),
        ((80.0, 94.0), (80.0, 100.0), "the SNN does better than the integral term"),
        ((80.0, 100.0), (80.0, 94.0), "the integral term does better than the SNN"),
        ((78.0, 500.0), (84.0, 600.0),
         "mixed: the integral term reaches more targets, the SNN is faster in test"),
        ((90.0, 700.0), (80.0, 600.0),
         "mixed: the SNN reaches more targets, the integral term is faster in test"),
    ],
)  # fmt: skip
def test_the_comparison_words_name_each_outcome_at_its_tie(snn, integral, words):
    assert comparison_words(_row(*integral), _row(*snn)) == f"{words} (one seed)."


def test_the_comparison_counts_the_seeds_where_the_snn_reaches_more():
    snn = _row(80.0, 557.0, "78.5, 78.5, 83.1")
    integral = _row(84.6, 667.0, "100.0, 53.8, 100.0")
    assert comparison_words(integral, snn).endswith(
        "; the SNN reaches more targets on 1 of 3 seeds."
    )


def test_the_readme_block_reads_the_default_input_with_its_clipped_twin(tmp_path):
    (tmp_path / "paper_figures").mkdir()
    rows = [
        ("gravity x4 / mid", "PD only", "none", 0.0, 2000.0),
        ("gravity x4 / mid", "PD + integral term", "none", 83.3, 856.0),
        ("gravity x4 / mid", "PD + SNN (the paper's)", "joint_range", 98.1, 409.0),
        ("gravity x4 / mid / scaling calibrate / map tfww", "PD + SNN (the paper's)",
         "calibrate", 81.0, 867.0),
    ]  # fmt: skip
    pd.DataFrame(
        [
            {
                "reading": r,
                "scale": "paper scale",
                "controller": c,
                "input_scaling": s,
                "seeds": "0",
                "reached_pct": p,
                "reached_pct_by_seed": f"{p:.1f}",
                "test_mean": m,
            }
            for r, c, s, p, m in rows
        ]
    ).to_csv(tmp_path / "paper_figures" / "controllers.csv", index=False)
    assert controllers(tmp_path) == (
        "- gravity x4 / mid, paper scale (seed 0): the SNN 98.1% reached, test mean 409 "
        "steps; the integral term 83.3% reached, test mean 856 steps; PD only 0.0%; the SNN "
        "does better than the integral term (one seed). On the clipped input the SNN had 81.0% "
        "reached, test mean 867 steps: the integral term does better than the SNN (one seed).\n"
    )
    assert "not run yet" in controllers(tmp_path / "elsewhere")


def test_the_figure_keeps_a_readings_controllers_side_by_side():
    """One row per reading and scale with more than one controller, one column per
    controller in the table's order; a reading run with one controller stays out."""
    from types import SimpleNamespace

    import matplotlib.pyplot as plt
    from synthetic import task_table

    from neuroarm.studies.controllers.report import controller_figure

    def run(reading, controller, seed):
        config = SimpleNamespace(task=SimpleNamespace(max_steps=2000))
        return SimpleNamespace(reading=reading, scale="quick", controller=controller,
                               seed=seed, tasks=task_table([300, 2000], [250, 400]),
                               config=config)  # fmt: skip

    runs = [run("mid", c, s) for c in ("network", "none", "integral") for s in (0, 1)]
    runs.append(run("spec / map tfww", "network", 0))
    fig = controller_figure(runs)
    assert len(fig.axes) == 3  # one row: mid's three; tfww's lone SNN run is left out
    assert [ax.get_title().split("\n")[0] for ax in fig.axes] == [
        "PD only", "PD + integral term", "PD + SNN (the paper's)"]  # fmt: skip
    assert fig.axes[0].get_ylabel().startswith("mid, quick scale")
    plt.close(fig)
