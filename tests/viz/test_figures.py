"""The figures' panels, letters, legends and curves, and their bytes."""

import time

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from neuroarm.viz import curves, figures, histograms


def test_histogram_panels_axes_and_missing_runs():
    tasks = pd.DataFrame(
        {
            "phase": ["train"] * 5 + ["test"] * 5,
            "steps": [2000, 1500, 900, 800, 700, 650, 600, 2000, 500, 550],
        }
    )
    tasks["diverged"] = [False] * 9 + [True]
    figure = histograms.histograms("Fig 2", [("2500 neurons", tasks), ("5000 neurons", None)], 2000)
    first, second = figure.axes
    # the counts under the label (the diverged test task is not timed), broken after the
    # comma where a line would pass the panel's 32 characters; the letters left
    assert first.get_title() == "2500 neurons\ntraining n=5,\ntest n=4 (1 diverged)"
    assert second.get_title() == "5000 neurons"
    assert [ax.get_title(loc="left") for ax in (first, second)] == ["A", "B"]
    assert figure.get_suptitle() == "Fig 2"
    assert first.get_xlabel() == figures.STEPS_LABEL
    assert first.get_ylabel() == figures.TASKS_LABEL
    # one legend for the figure, none on a panel's data
    assert first.get_legend() is None
    (legend,) = figure.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "training", "test", "training mean", "test mean"]  # fmt: skip
    outlines = list(first.patches)
    means = list(first.lines)
    assert not any(o.get_fill() for o in outlines), "outlines, no filled bars: no mixing"
    colors = {tuple(o.get_edgecolor()[:3]) for o in outlines}
    assert len(outlines) == len(colors) == 2, "a blue training and an orange test outline"
    # each phase a percentage of its own timed tasks, by hand in 100-step bins (the last,
    # 1900-2000, holds the timeout): training one task in five (20%) in the bins from 700,
    # 800, 900, 1500 and 1900; test 500 (25%), 600 and 650 (50%), 2000 (25%)
    heights = {}
    for o in outlines:
        data = o.get_data()
        heights[o.get_label()] = dict(zip(data.edges[:-1], data.values, strict=True))
    training = {edge: 20.0 for edge in (700, 800, 900, 1500, 1900)}
    assert {e: h for e, h in heights["training"].items() if h} == training
    assert {e: h for e, h in heights["test"].items() if h} == {500: 25.0, 600: 50.0, 1900: 25.0}
    # the timed tasks' means by hand: (2000 + 1500 + 900 + 800 + 700) / 5 = 1180 and
    # (650 + 600 + 2000 + 500) / 4 = 937.5, as lines and in numbers
    assert sorted(line.get_xdata()[0] for line in means) == [937.5, 1180.0]
    assert "training mean 1180\ntest mean 938" in [t.get_text() for t in first.texts]
    # one y axis: the tallest bar is two test tasks in four (600 and 650 share the bin
    # 600-700): 50%, with 30% headroom
    assert first.get_ylim() == second.get_ylim() == pytest.approx((0, 65.0))
    assert any(t.get_text() == figures.NOT_RUN for t in second.texts)


def test_a_one_panel_figure_has_no_letter_and_letters_end_at_z():
    tasks = pd.DataFrame({"phase": ["train", "test"], "steps": [900, 500]})
    (only,) = histograms.histograms("one", [("run", tasks)], 2000).axes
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
    ax = curves.learning_curves("two seeds", [("run", tasks)], 2000, window=2).axes[0]
    (line,) = ax.get_lines()
    assert list(line.get_xdata()) == [1, 2, 3, 4]  # the first task is 1, on a log axis
    assert ax.get_xscale() == "log"
    assert list(line.get_ydata()) == [150.0, 200.0, 300.0, 400.0]
    assert ax.get_xlabel() == "task (training, then test; log scale)"


def test_a_run_without_training_is_not_labelled_training_then_test():
    """Fig 5 C has no training phase: its task axis says test only."""
    tasks = pd.DataFrame({"phase": ["test"] * 3, "steps": [300, 400, 500]})
    ax = curves.learning_curves("test only", [("run", tasks)], 2000).axes[0]
    assert ax.get_xlabel() == "task (test only; log scale)"


def test_the_same_figure_gives_the_same_pdf_bytes(tmp_path):
    written = []
    for folder in ("a", "b"):
        time.sleep(1.1)  # a creation date (seconds) would differ
        figure = curves.learning_curves("same", [("run", None)], 2000, window=5)
        (pdf,) = figures.save(figure, tmp_path / folder, "curve", formats=("pdf",))
        written.append(pdf.read_bytes())
    assert written[0] == written[1]


LONG_LABELS = [
    "extra_gravity, 0.0001 [seeds 0-2 pooled, paper scale]",
    "10000 neurons [seeds 0-2 pooled, paper scale]",
    "point_mass, 5e-05 [seeds 0-2 pooled, paper scale]",
    "0.0001 lr [seeds 0-2 pooled, paper scale]",
]


@pytest.mark.parametrize("draw", ["histograms", "learning_curves"])
def test_long_panel_titles_stay_over_their_panel_and_clear_of_its_letter(draw):
    """Drawn, each panel's title lies inside the figure's column of its own axes (it
    overlaps no other panel, title or y label included), and the last line of the title,
    on which the letter stands, starts right of the letter."""
    n_train, n_test = 600, 10000  # the longest counts line a grid run gives
    tasks = pd.DataFrame({"phase": ["train"] * n_train + ["test"] * n_test,
                          "steps": [900.0] * n_train + [500.0] * n_test,
                          "task": range(n_train + n_test),
                          "diverged": [False] * (n_train + n_test - 12) + [True] * 12})  # fmt: skip
    panels = [(label, tasks) for label in LONG_LABELS]
    figure = getattr(histograms, draw, None) or getattr(curves, draw)
    figure = figure("title", panels, 2000)
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    for ax in figure.axes:
        title = ax.title.get_window_extent(renderer)
        for other in figure.axes:
            if other is not ax:
                assert not title.overlaps(other.get_tightbbox(renderer)), ax.get_title()
        letter = ax._left_title.get_window_extent(renderer)  # the loc="left" title
        last_line = ax.get_title().splitlines()[-1]
        width, _, _ = renderer.get_text_width_height_descent(
            last_line, ax.title.get_fontproperties(), ismath=False
        )
        assert (title.x0 + title.x1) / 2 - width / 2 > letter.x1, last_line
    plt.close(figure)


def test_coinciding_phases_both_show():
    """Fig 5 A: both phases all at the timeout; the wider training outline lies under the
    test one, so both colours are drawn."""
    tasks = pd.DataFrame({"phase": ["train"] * 3 + ["test"] * 3, "steps": [2000] * 6})
    (ax,) = histograms.histograms("A", [("lr 0", tasks)], 2000).axes
    train, test = ax.patches
    assert train.get_linewidth() > test.get_linewidth()
    assert train.get_zorder() <= test.get_zorder()
