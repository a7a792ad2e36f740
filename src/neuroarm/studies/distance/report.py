"""distance_law.md|csv|png: the distance law of ``causes_rule.md``, per input scaling
(:mod:`neuroarm.studies.distance.measure`), and the spacing each published test mean implies."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.distance import measure
from neuroarm.viz import figures

TABLE1 = "fig4_target_count"


def published_test_means() -> list[tuple[str, float]]:
    """(where, value) of every published test mean: Table 1's rows, Fig 5 C and D."""
    paper = published()
    rows = [(f"Table 1, {r['targets']} targets", float(r["mean_test"]))
            for r in paper["table1"]["rows"]]  # fmt: skip
    for claim in paper["claims"]:
        if claim["kind"] == "mean" and claim.get("phase") == "test":
            rows.append((claim["where"].removeprefix("text on "), float(claim["value"])))
    return rows


def travel_steps_per_metre(tasks: pd.DataFrame) -> float:
    """The one 1 / (vmax dt) of the law's records (refused if they differ)."""
    values = tasks.travel_steps_per_m.unique()
    if len(values) != 1:
        raise ValueError(f"distance law: its records travel at {sorted(values)} steps per m")
    return float(values[0])


def law_rows(
    tasks: pd.DataFrame, laws: dict[str, measure.Law], travel: float
) -> list[dict[str, Any]]:
    """One row per scaling: the law, its reached-only twin, the held-out and Table 1 R²."""
    rows = []
    for scaling, group in tasks.groupby("scaling", sort=False):
        law = laws[scaling]
        reached = measure.fit_law(group[group.reached])
        held = measure.held_out_predictions(group)
        table1 = held[held.experiment == TABLE1]
        rows.append(
            {
                "scaling": scaling,
                "runs": int(group.run_name.nunique()),
                "tasks": law.n_tasks,
                "a [steps]": law.intercept,
                "a 95% CI": law.intercept_ci,
                "b [steps/m]": law.slope,
                "b 95% CI": law.slope_ci,
                "b x vmax dt": law.slope / travel,
                "reached only: a": reached.intercept,
                "reached only: b": reached.slope,
                "held-out R2 (run test means)": measure.r_squared(held.test_mean, held.predicted),
                "Table 1 runs": len(table1),
                "Table 1 R2": measure.r_squared(table1.test_mean, table1.predicted),
            }
        )
    return rows


def _fmt(value: Any) -> str:
    if isinstance(value, tuple):
        return f"{value[0]:.1f} to {value[1]:.1f}"
    if isinstance(value, float):
        return f"{value:.3f}" if abs(value) < 10 else f"{value:.1f}"
    return str(value)


def figure(tasks: pd.DataFrame, laws: dict[str, measure.Law], travel: float) -> plt.Figure:
    """Per scaling: each run's test mean against its mean reach, the law, 1 / (vmax dt)
    through the law's intercept, and the published test means at the spacing they imply."""
    fig, axes = figures.panel_grid(len(laws), width=5.0, height=4.0)
    span = np.linspace(0.0, tasks.distance_m.groupby(tasks.run_name).mean().max() * 1.2, 50)
    for index, (ax, (scaling, law)) in enumerate(zip(axes, laws.items(), strict=True)):
        means = measure.run_means(tasks[tasks.scaling == scaling])
        for region, marker in (("mid", "o"), ("spec", "s")):
            shown = means[means.region == region]
            ax.scatter(shown.distance_m, shown.test_mean, s=12, marker=marker, alpha=0.6,
                       label=f"our runs, {region} region ({len(shown)})")  # fmt: skip
        ax.plot(span, law.predict(span), color="black", label="the law (every test task)")
        ax.plot(span, law.intercept + travel * span, color="black", ls=":",
                label=f"travel at vmax: {travel:.0f} steps per m")  # fmt: skip
        implied = [(measure.implied_spacing(law, value), value)
                   for _, value in published_test_means()]  # fmt: skip
        ax.scatter(*zip(*implied, strict=True), marker="*", s=90, color="tab:red", zorder=3,
                   label="published test means, at the spacing they imply")  # fmt: skip
        ax.set_ylim(0, 2000)
        ax.set_xlabel("mean reach of the run's test tasks [m]")
        ax.set_ylabel("test mean [steps]")
        ax.set_title(figures.panel_title(f"input scaling {scaling}", 5.0))
        figures.letter_panel(ax, index)
    axes[0].legend(loc="upper left", fontsize=7)
    return fig


def intro(travel: float | None) -> list[str]:
    """The report's heading and what the law is fitted on (with 1 / (vmax dt), if known)."""
    seeds = measure.SEEDS
    *rest, last = (f"{rate:.0e}".replace("e-0", "e-") for rate in measure.LEARNING_RATES)
    rates = f"{', '.join(rest)} and {last}"
    speed = (
        ""
        if travel is None
        else f" The OSC's speed limit alone gives b = 1 / (vmax dt) = {travel:.0f} steps per metre."
    )
    return [
        "# The distance law: steps against the reach (`causes_rule.md`)",
        "",
        "Per test task, steps = a + b d, with d the distance [m] from the previous task's "
        "target, by least squares over every test task (timeouts at 2000) of the paper-scale "
        f"records of Figs 2-5 (Fig 5 D only) at lr {rates}, seeds {seeds.start}-{seeds.stop - 1}, "
        "gravity x4, the mid and spec regions pooled, first touch; one law per input scaling."
        f"{speed} Held out: each seed's runs predicted by the law fitted on the other seeds.",
        "",
    ]


def write(settings: Any, out: Path) -> list[Path]:
    """distance_law.md, .csv and .png from the records under ``settings.results_root``."""
    tasks = measure.test_tasks(settings.results_root)
    if tasks.empty:
        lines = [*intro(None), "Not run yet: no record the law names is stored."]
        return [write_text(out / "distance_law.md", "\n".join(lines) + "\n")]
    travel = travel_steps_per_metre(tasks)
    lines = intro(travel)
    laws = {s: measure.fit_law(g) for s, g in tasks.groupby("scaling", sort=False)}
    table = pd.DataFrame(law_rows(tasks, laws, travel))
    lines += [markdown(table.map(_fmt)), ""]
    implied = pd.DataFrame(
        [
            {
                "published": where,
                "test mean [steps]": value,
                **{
                    f"implied d* [m], {s}": measure.implied_spacing(law, value)
                    for s, law in laws.items()
                },
            }
            for where, value in published_test_means()
        ]
    )
    spacing = tasks.groupby(["scaling", "region"]).distance_m.mean().unstack("region")
    lines += [
        "## The spacing each published test mean implies",
        "",
        "d* = (mean - a) / b. Our records' mean reach, per scaling and region: "
        + "; ".join(
            f"{s}: " + ", ".join(f"{r} {v:.3f} m" for r, v in spacing.loc[s].items())
            for s in spacing.index
        )
        + ".",
        "",
        markdown(implied.map(_fmt)),
        "",
    ]
    csv = table.assign(
        **{
            col: table[col].map(lambda t: f"{t[0]:.6g};{t[1]:.6g}")
            for col in ("a 95% CI", "b 95% CI")
        }
    )
    return [
        write_text(out / "distance_law.md", "\n".join(lines) + "\n"),
        write_text(out / "distance_law.csv", csv.to_csv(index=False)),
        *figures.save(figure(tasks, laws, travel), out, "distance_law", formats=("png",)),
    ]
