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
     "prediction": "not a plausible draw (304.0-1183.6, n=10)", "verdict": "direction only"},
    {"id": "lr_1e-3_steps", "where": "text on Fig 3", "quantity": "mean steps per task",
     "published": "~1400.0", "ours": "test task 807, step 1920 (3 diverged)", "spread": None,
     "prediction": "n < 3", "verdict": "diverged"},
    {"id": "fig5d_p", "where": "text on Fig 5 D", "quantity": "t-test p", "published": "0.011",
     "ours": "2.35e-08", "spread": "0.0 ± 0.1",
     "prediction": "uninformative (3 seeds) (2.1e-15-1, n=3)", "verdict": "reproduced"},
])  # fmt: skip


def test_the_rows_become_points_with_their_spread_and_interval():
    frame = points(ROWS, max_steps=2000)
    first, diverged, p = (frame.iloc[i] for i in range(3))
    assert first.label == "Table 1, 5 targets: mean test" and first.panel == "steps"
    assert (first.ours, first.ours_low, first.ours_high) == (743.8, 743.8 - 185.4, 743.8 + 185.4)
    assert (first.prediction_low, first.prediction_high) == (304.0, 1183.6)
    assert not first.uninformative
    assert diverged.label == "Fig 3: lr 1e-3: mean steps per task" and math.isnan(diverged.ours)
    assert p.panel == "p" and (p.ours, p.ours_low, p.ours_high) == (2.35e-08,) * 3  # pooled p
    assert (p.prediction_low, p.prediction_high) == (2.1e-15, 1.0) and p.uninformative


@pytest.mark.parametrize(
    ("quantity", "ours", "sd", "low", "high"),
    [
        ("mean test [steps]", 300.0, 250.0, 50.0, 550.0),  # inside: untouched
        ("mean test [steps]", 200.0, 250.0, 1.0, 450.0),  # cut at 1 step
        ("mean train [steps]", 1900.0, 250.0, 1650.0, 2000.0),  # cut at the timeout
        ("timeouts [%]", 98.9, 1.6, 97.3, 100.0),  # Fig 5 B: cut at 100%
        ("timeouts [%]", 1.0, 2.0, 0.0, 3.0),  # cut at 0%
        ("speed-up [%]", -20.0, 30.0, -50.0, 10.0),  # a relative difference may be < 0
        ("fewer tasks [%]", 95.0, 10.0, 85.0, 100.0),  # but never above 100%
    ],
)
def test_our_spread_is_cut_at_what_the_quantity_can_be(quantity, ours, sd, low, high):
    row = {
        "id": "x",
        "where": "w",
        "quantity": quantity,
        "published": "1",
        "ours": str(ours),
        "spread": f"{ours} ± {sd}",
        "prediction": "n < 3",
        "verdict": "reproduced",
    }
    got = points(pd.DataFrame([row]), max_steps=2000).iloc[0]
    assert (got.ours_low, got.ours_high) == pytest.approx((low, high))


def test_every_drawn_interval_lies_in_what_its_quantity_can_be():
    """The committed comparison: every band and every spread bar inside its range."""
    from conftest import ROOT

    rows = pd.read_csv(ROOT / "paper_figures" / "comparison.csv", dtype=str)
    frame = points(rows, max_steps=2000)
    for row, quantity in zip(frame.itertuples(), rows.quantity, strict=True):
        bottom, top = {"steps": (1, 2000), "p": (0, 1)}.get(row.panel, (-math.inf, 100))
        if "timeouts" in quantity:
            bottom = 0
        for end in (row.prediction_low, row.prediction_high, row.ours_low, row.ours_high):
            assert math.isnan(end) or bottom <= end <= top, (row.label, end)


def test_the_figure_has_a_panel_per_unit_and_names_its_reading():
    fig = figure(points(ROWS, max_steps=2000), "reading gravity x4 / mid")
    assert len(fig.axes) == 2  # steps and p; no % row
    assert fig.get_suptitle().endswith("reading gravity x4 / mid")
    plt.close(fig)


@pytest.mark.parametrize(
    ("cell", "words"),
    [
        ("", ""),
        ("none tested", "none tested"),
        ("causes study not finished (206 of 234 runs)", "cause: not yet"),
        ("no tested cause explains it. H4 refuted (x1.02)", "no tested cause"),
        ("explained by H1. H1 confirmed: reference x1.31, towards the paper",
         "explained by distance"),
        ("explained by H1, H3; reproduced under the reference region. H1 confirmed: ...",
         "explained by distance, dwell; reproduced in the reference region"),
        ("no tested cause explains it; reproduced under the reference region. H2 ...",
         "no tested cause; reproduced in the reference region"),
    ],
)  # fmt: skip
def test_a_cause_cell_in_a_few_words(cell, words):
    from neuroarm.studies.causes.words import short_cause

    assert short_cause(cell) == words


def test_the_causes_stand_right_of_their_rows_only_where_the_rows_carry_them():
    with_causes = ROWS.assign(cause=["explained by H1. H1 confirmed", "none tested", ""])
    fig = figure(points(with_causes, max_steps=2000), "t")
    right = [ax for ax in fig.axes if ax.yaxis.get_label_position() == "right"
             or ax.get_yaxis().get_ticks_position() == "right"]  # fmt: skip
    shown = {t.get_text() for ax in right for t in ax.get_yticklabels()}
    assert {"explained by distance", "none tested"} <= shown
    plt.close(fig)
    fig = figure(points(ROWS, max_steps=2000), "t")
    assert len(fig.axes) == len({p for p in points(ROWS, 2000).panel}), "no cause axis"
    plt.close(fig)
