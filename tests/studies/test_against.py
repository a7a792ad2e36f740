"""The paper-against-us figure's reading of the comparison's rows, by hand."""

import math

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from neuroarm.studies.paper.against import figure, points, published_mark


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("757.324", (757.324, 757.324, "point")),
        ("~15", (15.0, 15.0, "point")),
        ("~1400.0", (1400.0, 1400.0, "point")),
        ("743.93-770.68", (743.93, 770.68, "interval")),
        ("854.61-853.07 (as printed; flagged)", (853.07, 854.61, "interval")),
        ("10-15", (10.0, 15.0, "interval")),
        ("< 1000.0", (1000.0, 1000.0, "below")),
        (">0.05", (0.05, 0.05, "above")),
        ("<0.05", (0.05, 0.05, "below")),
        ("every task at 2000", (99.0, 99.0, "above")),
        ("not completed, peak at 2000", (50.0, 50.0, "above")),
    ],
)
def test_a_published_value_becomes_its_mark(text, expected):
    assert published_mark(text) == expected


def test_an_unreadable_published_value_is_no_mark():
    low, high, kind = published_mark("see the text")
    assert math.isnan(low) and math.isnan(high) and kind == "none"


ROWS = pd.DataFrame([
    {"id": "table1_5_mean_test", "where": "Table 1, 5 targets", "quantity": "mean test [steps]",
     "published": "1207.44", "ours": "743.8", "spread": "743.8 ± 185.4",
     "prediction": "outside (304.0-1183.6, n=10)", "verdict": "direction only"},
    {"id": "lr_1e-3_steps", "where": "text on Fig 3", "quantity": "mean steps per task",
     "published": "~1400.0", "ours": "test task 807, step 1920 (3 diverged)", "spread": None,
     "prediction": "n < 3", "verdict": "diverged"},
    {"id": "fig5d_p", "where": "text on Fig 5 D", "quantity": "t-test p", "published": "0.011",
     "ours": "2.35e-08", "spread": "0.0 ± 0.1", "prediction": "inside (10^-14.68-10^7.97, n=3)",
     "verdict": "reproduced"},
])  # fmt: skip


def test_the_rows_become_points_with_their_spread_and_interval():
    frame = points(ROWS)
    first, diverged, p = (frame.iloc[i] for i in range(3))
    assert first.label == "Table 1, 5 targets: mean test" and first.panel == "steps"
    assert (first.ours, first.ours_sd) == (743.8, 185.4)
    assert (first.prediction_low, first.prediction_high) == (304.0, 1183.6)
    assert diverged.label == "Fig 3: lr 1e-3: mean steps per task" and math.isnan(diverged.ours)
    assert p.panel == "p" and (p.ours, p.ours_sd) == (2.35e-08, 0.0)  # the pooled test's p
    assert math.isnan(p.prediction_low)  # a p's interval is in log units: not drawn


def test_the_figure_has_a_panel_per_unit_and_names_its_reading():
    fig = figure(points(ROWS), "reading gravity x4 / mid")
    assert len(fig.axes) == 2  # steps and p; no % row
    assert fig.get_suptitle().endswith("reading gravity x4 / mid")
    plt.close(fig)
