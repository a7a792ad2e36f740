"""Figures that say what they show (issue 28): the seeds, scale, reading and input map a
figure rests on are in its title, legend or row labels, and no two rows share a label."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from neuroarm.studies.common.labels import with_map
from neuroarm.studies.pretraining import report as pretraining_report
from neuroarm.studies.readings import figures as readings_figures
from neuroarm.studies.target_sets import report as target_sets_report
from neuroarm.viz import figures


@pytest.mark.parametrize(
    ("seeds", "expected"),
    [
        ([], "no seeds"),
        ([3], "seed 3"),
        ([1, 1, 1], "seed 1"),
        ([2, 0, 1], "seeds 0-2"),
        ([0, 1], "seeds 0-1"),
        ([0, 2, 5], "seeds 0, 2, 5"),
        ([0, 1, 3], "seeds 0, 1, 3"),
    ],
)
def test_seeds_label_known_answers(seeds, expected):
    assert figures.seeds_label(seeds) == expected


def test_with_map_names_the_default_map_and_keeps_a_named_one():
    assert with_map("gravity x4 / mid") == "gravity x4 / mid / map sct"
    assert with_map("gravity x4 / spec / map tfww") == "gravity x4 / spec / map tfww"
    # a level that merely contains the letters is not a map
    assert with_map("gravity x4 / mapped") == "gravity x4 / mapped / map sct"


def _distance_frame() -> pd.DataFrame:
    rows = []
    for i, (reading, seed) in enumerate(
        [("gravity x4 / mid", 0), ("gravity x4 / mid", 1), ("gravity x4 / mid / map tfww", 0)]
    ):
        rows.append(
            {
                "experiment": "fig4_target_count",
                "run_name": f"r{i}",
                "reading": reading,
                "profile": "paper",
                "seed": seed,
                "n_targets": 5,
                "learning_rate": 5e-5,
                "distance_m": 0.2 + 0.1 * i,
                "train_mean": 900.0 + i,
                "test_mean": 700.0 + i,
            }
        )
    return pd.DataFrame(rows)


def test_steps_against_distance_names_scale_seeds_and_every_map():
    # the figure draws the names it is given; the paper study names every map first
    frame = _distance_frame()
    figure = figures.steps_against_distance(
        frame.assign(reading=frame.reading.map(with_map)), {"train_mean": 0.5}
    )
    title = figure.get_suptitle()
    assert "paper scale" in title and "seeds 0-1" in title
    legend = {t.get_text() for t in figure.axes[-1].get_legend().get_texts()}
    assert {"gravity x4 / mid / map sct", "gravity x4 / mid / map tfww"} <= legend
    # one x label under both panels: two side by side ran into each other
    assert [ax.get_xlabel() for ax in figure.axes] == ["", ""]
    assert figure.get_supxlabel() == figures.DISTANCE_LABEL
    plt.close(figure)


def test_the_verdict_heatmap_tells_stages_and_seed_counts_apart():
    ranking = pd.DataFrame(
        {
            "reading": ["gravity x4 / mid", "gravity x4 / mid"],
            "stage": ["readings_confirm", "readings_screen"],
            "profile": ["paper", "quick"],
            "seeds": [1, 3],
            "score": [5, 5],
            "a: verdict": ["reproduced", "not reproduced"],
        }
    )
    figure = readings_figures.verdict_heatmap(ranking, ["a"])
    labels = [t.get_text() for t in figure.axes[0].get_yticklabels()]
    assert labels == [
        "gravity x4 / mid (confirm, paper, 1 seed) [5]",
        "gravity x4 / mid (screen, quick, 3 seeds) [5]",
    ]
    plt.close(figure)


def _sensitivity_points(study: str) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "study": [study] * 4,
            "factor": ["load (lines: geometry)"] * 4,
            "level": ["gravity x1", "gravity x1", "gravity x4", "gravity x4"],
            "group": ["mid"] * 4,
            "stage": ["screen"] * 4,
            "profile": ["quick"] * 4,
            "seed": [0, 1, 0, 1],
            "timeouts_lr0": [10.0, 20.0, 100.0, 100.0],
            "test_mean_lr5e-5": [500.0, 600.0, 700.0, 800.0],
            "max_steps": [2000] * 4,
        }
    )


def test_the_sensitivity_title_names_stages_scale_and_seeds():
    figure = readings_figures.sensitivity(_sensitivity_points("input map sct"), 612.5)
    assert figure.get_suptitle() == (
        "Sensitivity of the readings (screen; quick scale; mean over seeds 0-1, 95% t "
        "interval cut at what is possible; dotted: the paper's Fig 5 D test mean)"
    )
    dotted = [line for line in figure.axes[1].get_lines() if line.get_linestyle() == ":"]
    assert [tuple(line.get_ydata()) for line in dotted] == [(612.5, 612.5)]
    plt.close(figure)


def test_each_study_has_its_own_rows_of_the_sensitivity_figure():
    both = pd.concat([_sensitivity_points("input map sct"),
                      _sensitivity_points("input map sct, scaling joint_range")])  # fmt: skip
    figure = readings_figures.sensitivity(both, 612.5)
    titles = [ax.get_title() for ax in figure.axes if ax.get_title()]
    assert titles == [
        "input map sct\nload (lines: geometry)",
        "input map sct, scaling joint_range\nload (lines: geometry)",
    ]
    assert len(figure.axes) == 4  # two metrics per study
    plt.close(figure)


@pytest.mark.parametrize(
    ("values", "expected"),
    [
        ([], "precision none"),
        (["32 bits", "32 bits"], "precision 32 bits"),
        (["64 bits", "32 bits", "64 bits"], "precision 32 bits | 64 bits"),
    ],
)
def test_values_label_names_every_value_once(values, expected):
    assert figures.values_label("precision", values) == expected


def test_the_pretraining_title_is_read_from_its_runs():
    frame = pd.DataFrame(
        {
            "strategy": ["cyclic", "random", "cyclic"],
            "seed": [0, 0, 2],
            "reading": ["gravity x4 / mid", "gravity x4 / mid", "gravity x4 / mid / map tfww"],
            "precision": [32, 32, 64],
            "scale": ["paper"] * 3,
        }
    )
    assert pretraining_report.protocol_label(frame) == (
        "reading gravity x4 / mid / map sct | gravity x4 / mid / map tfww, "
        "precision 32 bits | 64 bits, scale paper, seeds 0, 2"
    )
    assert pretraining_report.protocol_label(frame.iloc[:0]) == "not run yet"


def test_the_target_set_title_is_read_from_its_runs():
    frame = pd.DataFrame(
        {
            "reading": ["gravity x4 / mid"] * 2,
            "precision": [32, 32],
            "n_targets": [5, 5],
            "network_seed": [0, 1],
            "train_cycles": [20, 20],
            "test_tasks": [200, 200],
        }
    )
    assert target_sets_report.protocol_label(frame) == (
        "reading gravity x4 / mid / map sct, precision 32 bits, targets per set 5, "
        "network seed 0 | 1, training cycles 20, test tasks 200"
    )


@pytest.mark.parametrize(
    ("seeds", "expected"),
    [([0], "seed 0 only"), ([2, 0, 1], "seeds 0-2 pooled"), ([1, 3], "seeds 1, 3 pooled")],
)
def test_a_panel_says_which_seeds_it_pools(seeds, expected):
    assert figures.shown_of(seeds) == expected


@pytest.mark.parametrize(
    ("counts", "expected"),
    [
        ([], "0 seeds"),
        ([1, 1], "1 seed"),
        ([3, 3, 3], "3 seeds"),
        ([1, 3, 1], "1-3 seeds per line"),
    ],
)
def test_a_learning_panel_title_counts_seeds_per_line(counts, expected):
    from neuroarm.studies.learning.figures import seed_counts

    assert seed_counts(pd.Series(counts, dtype=int)) == expected


def test_the_learning_figure_draws_one_reading_and_titles_fit():
    """Two readings: only the one asked for is drawn, a panel per experiment it ran,
    no interval band, and each title's lines short enough to stay above its panel."""
    from matplotlib.collections import PolyCollection

    from neuroarm.studies.learning.figures import TITLE_WIDTH, learning_figure

    def rows(experiment, reading):
        return pd.DataFrame({"experiment": experiment, "reading": reading, "condition": "c",
                             "cycle": [0, 1], "mean": [900.0, 700.0], "low": [800.0, 600.0],
                             "high": [1000.0, 800.0], "test_mean": 650.0, "seeds": 3})  # fmt: skip

    other = "gravity x4 / spec / scaling calibrate / map tfww / dwell 50 / radius 1.0"
    curves = pd.concat([rows("fig2_ensemble_size", "gravity x4 / mid"),
                        rows("fig3_learning_rate", "gravity x4 / mid"),
                        rows("fig4_target_count", other)])  # fmt: skip
    figure = learning_figure(curves, "gravity x4 / mid")
    drawn = [axis for axis in figure.axes if axis.axison]
    assert [axis.get_title().split(" (")[0] for axis in drawn] == [
        "fig2_ensemble_size", "fig3_learning_rate"]  # fmt: skip
    assert not any(isinstance(c, PolyCollection) for a in drawn for c in a.collections)
    for axis in drawn:
        assert all(len(line) <= TITLE_WIDTH for line in axis.get_title().splitlines())
        assert axis.get_ylim() == (0, 1.05 * 900.0)
    plt.close(figure)
    empty = learning_figure(curves, "gravity x1 / tight")
    assert [t.get_text() for t in empty.axes[0].texts] == [
        "not run yet under gravity x1 / tight / map sct"
    ]
    plt.close(empty)
