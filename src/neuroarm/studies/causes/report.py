"""causes.md|csv|png: the causes study (``causes_rule.md``), every cell it ran and H1-H5
judged as the rule says (:mod:`neuroarm.studies.causes.judge`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.recording.records import STATUS_COMPLETE
from neuroarm.studies.causes import claims
from neuroarm.studies.causes import judge as j
from neuroarm.studies.causes import measure as m
from neuroarm.studies.common.drawn import drawn
from neuroarm.studies.common.stats import mean_sd
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.distance.measure import Law
from neuroarm.viz import figures

INTRO = [
    "# Why the numbers differ: the causes study (`causes_rule.md`)",
    "",
    "Five causes, each tested on runs made after the rule was committed, on seeds "
    f"{', '.join(map(str, m.SEEDS))} that no earlier record used: H1 distance (a reach "
    "is mostly travel at the OSC's speed limit), H2 input scaling (the clipped "
    "`calibrate` slows reaches), H3 dwell (50 steps held inside the threshold cost "
    "time), H4 ensemble size (nengo's PES divides by n, so 2500 neurons complete as many "
    "tasks as 5000), H5 learning rate (past 5e-5 it hardly changes the means). Readings: "
    "target region (mid, spec, reference) x input scaling (joint_range, calibrate) x "
    "reach (first touch, 50-step dwell), gravity x4, the sct map, 64 bits. Rows: R1, R2 "
    "Table 1 at 6 and 9 targets; R3, R4, R5 Fig 2 at 2500, 5000, 10000 neurons (R5 at "
    "first touch only); R6, R7 Fig 3 at lr 1e-3 and 1e-5. Every interval: the mean of "
    "the named units with its 95% Student's t interval; a diverged run leaves every "
    "comparison and is named below.",
    "",
]


def groups_frame(
    groups: list[j.Group], what: str, scale: str = "", digits: int = 3
) -> pd.DataFrame:
    rows = [
        {**g.keys, what: g.interval.text(digits, ratio=scale == "ratio"), "label": g.label}
        for g in groups
    ]
    return pd.DataFrame(rows)


def spread(values: pd.Series, digits: int) -> str:
    """The seeds' mean ± sd, or the one seed's value."""
    return mean_sd(values, digits) if len(values) > 1 else f"{values.iloc[0]:.{digits}f}"


# a cell's reported columns: (heading, run column, digits, scale)
CELL_COLUMNS = (
    ("test mean [steps]", "test_mean", 1, 1.0),
    ("training mean [steps]", "train_mean", 1, 1.0),
    ("test reached [%]", "test_reach", 1, 100.0),
    ("training reached [%]", "train_reach", 1, 100.0),
    ("mean reach d [m]", "mean_d", 3, 1.0),
    ("input clipped [%]", "input_clipped", 2, 100.0),
)


def cells_frame(runs: pd.DataFrame) -> pd.DataFrame:
    """Every cell (reading x row): its complete seeds and the seeds' mean ± sd."""
    rows = []
    for keys, group in m.complete(runs).groupby([*j.READING, "row"], sort=True):
        row = {**dict(zip([*j.READING, "row"], keys, strict=True)), "seeds": len(group)}
        for heading, column, digits, scale in CELL_COLUMNS:
            row[heading] = spread(scale * group[column], digits)
        rows.append(row)
    return pd.DataFrame(rows)


def progress_lines(runs: pd.DataFrame) -> list[str]:
    per_seed = ", ".join(
        f"seed {s}: {int((runs.seed == s).sum())} of {m.RUNS_PER_SEED}" for s in m.SEEDS
    )
    diverged = runs[runs.status != STATUS_COMPLETE]
    lines = [f"**Runs finished**: {len(runs)} of {m.EXPECTED_RUNS} ({per_seed}).", ""]
    names = ", ".join(f"`{name}`" for name in diverged.run_name)
    lines.append(f"**Diverged** (left out of every comparison): {names}." if names else
                 "**Diverged**: none.")  # fmt: skip
    return [*lines, ""]


def verdict_frame(hypotheses: list[j.Hypothesis]) -> pd.DataFrame:
    return pd.DataFrame([{"hypothesis": h.name, "verdict": h.verdict} for h in hypotheses])


def law_lines(laws: dict[str, Law]) -> list[str]:
    shown = "; ".join(f"{s}: steps = {w.intercept:.1f} + {w.slope:.0f} d" for s, w in laws.items())
    return [
        f"H1's laws (`distance_law.md`, fitted on the records committed before the rule): {shown}.",
        "",
    ]


def figure(cells: pd.DataFrame) -> plt.Figure:
    """H1: each first-touch cell's observed test mean against the law's prediction, per
    scaling, with the ±10% band."""
    fig, axes = figures.panel_grid(len(m.SCALINGS), width=4.5, height=4.0)
    for index, (ax, scaling) in enumerate(zip(axes, m.SCALINGS, strict=True)):
        mine = cells[cells.scaling == scaling]
        figures.letter_panel(ax, index)
        if mine.empty:
            ax.set_title(figures.panel_title(f"H1, first touch, {scaling}: not run yet", 4.5))
            continue
        for region, marker in zip(m.REGIONS, "osD", strict=True):
            shown = mine[mine.region == region]
            ax.scatter(shown.predicted, shown.observed, marker=marker, s=24, label=region)
        top = max(float(mine[["predicted", "observed"]].to_numpy().max()) * 1.1, 100.0)
        line = np.array([0.0, top])
        ax.plot(line, line, color="black", lw=0.8)
        ax.fill_between(line, line / (1 + j.H1_MARGIN), line / (1 - j.H1_MARGIN),
                        color="grey", alpha=0.2, label="prediction within ±10%")  # fmt: skip
        ax.set_xlim(0, top)
        ax.set_ylim(0, top)
        ax.set_xlabel("predicted test mean, a + b mean(d) [steps]")
        ax.set_ylabel("observed test mean [steps]")
        ax.set_title(figures.panel_title(f"H1, first touch, {scaling}", 4.5))
        ax.legend(loc="upper left", fontsize=7)
    return fig


def decision_lines(
    runs: pd.DataFrame, hypotheses: list[j.Hypothesis], laws: dict[str, Law], settings: Any
) -> list[str]:
    """The default reading decided again: each reading's score on the 13 numbers of
    seeds 200-202 pooled, and the decision, once every run has finished."""
    lines = [
        "## The default reading, decided again",
        "",
        "Each reading's score: how many of Table 1's five numbers and the speed-up at 6 and "
        "at 9 targets, and Fig 2's deficit, are `reproduced` on seeds 200-202 pooled, with "
        "the comparison's seeds rule. A reading replaces best_fit (mid / joint_range / first "
        f"touch) only if its score exceeds best_fit's by at least {claims.REPLACE_BY}.",
        "",
    ]
    if len(runs) < m.EXPECTED_RUNS:
        return [*lines, claims.decision(pd.DataFrame(), finished=False), ""]
    named = {h.name.split()[0]: h for h in hypotheses}
    scores = claims.reading_scores(claims.Evidence(runs, named, laws, None, settings))
    return [*lines, markdown(scores), claims.decision(scores, finished=True), ""]


def write(settings: Any, out: Path) -> list[Path]:
    """causes.md, .csv and .png from the records under ``settings.results_root``."""
    runs = m.study_runs(settings.results_root)
    if runs.empty:
        lines = [*INTRO, "Not run yet: no record of the study is stored."]
        empty = j.h1_cells(runs, {}, m.FIRST_TOUCH, j.H1_ROWS)
        return [
            write_text(out / "causes.md", "\n".join(lines) + "\n"),
            *drawn(out, "causes", figure, empty, formats=("png",)),
        ]
    laws = claims.laws_of(settings.results_root)
    hypotheses = j.all_hypotheses(runs, laws)
    h1_cells = j.h1_cells(runs, laws, m.FIRST_TOUCH, j.H1_ROWS)
    lines = [*INTRO, *progress_lines(runs), "## Verdicts", "", markdown(verdict_frame(hypotheses))]
    h1, h2, h3, h4, h5 = hypotheses
    lines += [
        "## H1, distance",
        "",
        *law_lines(laws),
        "Per cell, e = mean(predicted) / mean(observed) - 1 over its seeds; per region and "
        "scaling, the interval of e over its cells (R1-R6). `distance explains the "
        "region`: inside ±0.10; `does not explain`: wholly outside. Confirmed if it "
        "explains all three regions under joint_range.",
        "",
        markdown(groups_frame(h1.groups, "e")),
        markdown(h1_cells.round(3)),
    ]
    for name, groups in j.h1_secondary(runs, laws).items():
        lines += [f"Reported, not judged: {name}.", "", markdown(groups_frame(groups, "e"))]
    lines += [
        "## H2, input scaling",
        "",
        "Per region and reach, over the (seed, row) pairs under both scalings: the ratio "
        "calibrate / joint_range of the test means, exp(mean ln) with its interval.",
        "",
        markdown(groups_frame(h2.groups, "ratio", scale="ratio")),
        "## H3, dwell",
        "",
        "Per region and scaling, over the (seed, row) pairs of R1-R4, R6, R7 under both "
        "reaches: D = dwell - first touch [steps].",
        "",
        markdown(groups_frame(h3.groups, "D [steps]", digits=1)),
        "## H4, ensemble size",
        "",
        "Over the (reading, seed) pairs: the completion deficit of R3 (2500 neurons) "
        "against R4 (5000), 100 (c5000 - c2500) / c5000 [%], c the fraction of all tasks "
        "reached. Confirmed if its interval lies inside ±5 points.",
        "",
        markdown(groups_frame(h4.groups, "deficit [%]", digits=2)),
    ]
    units = j.h4_units(runs)
    per_reading = units.groupby(j.READING, as_index=False, sort=False).agg(
        seeds=("seed", "nunique"), deficit=("deficit", "mean"),
        **{"R3/R4": ("R3/R4", "mean"), "R5/R4": ("R5/R4", "mean")},
    )  # fmt: skip
    lines += ["Reported, not judged: per reading (seed means).", "", markdown(per_reading.round(3))]
    lines += [
        "## H5, learning rate",
        "",
        "Over the (reading, seed) pairs: the ratio R6 (lr 1e-3) / R4 (lr 5e-5) of the "
        "test means, exp(mean ln). Confirmed if its interval lies inside [0.9, 1.1].",
        "",
        markdown(groups_frame(h5.groups, "ratio", scale="ratio")),
        "Reported, not judged: R6 near the paper's ~1400 steps (within ±15%), per reading.",
        "",
        markdown(j.near_1400(runs).round(1)),
        "Reported, not judged: R7's share of test tasks not reached (the paper's \"not "
        'completed" at lr 1e-5), per reading.',
        "",
        markdown(j.not_completed(runs).round(3)),
        *decision_lines(runs, hypotheses, laws, settings),
        "## Every cell",
        "",
        markdown(cells_frame(runs)),
    ]
    return [
        write_text(out / "causes.md", "\n".join(lines) + "\n"),
        write_text(out / "causes.csv", runs.drop(columns="run_dir").to_csv(index=False)),
        *drawn(out, "causes", figure, h1_cells, formats=("png",)),
    ]
