"""distance_law.md|csv|png: the distance law of ``causes_rule.md``, per input scaling
(:mod:`neuroarm.studies.distance.measure`), and the spacing each published test mean implies."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.runs.atomic_files import write_text
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.distance import measure
from neuroarm.viz import figures

TABLE1 = "fig4_target_count"
VMAX_STEPS_PER_M = 1.0 / (0.5 * 0.001)  # 1 / (vmax dt): the OSC's 0.5 m/s at dt = 1 ms


def published_test_means() -> list[tuple[str, float]]:
    """(where, value) of every published test mean: Table 1's rows, Fig 5 C and D."""
    paper = published()
    rows = [(f"Table 1, {r['targets']} targets", float(r["mean_test"]))
            for r in paper["table1"]["rows"]]  # fmt: skip
    for claim in paper["claims"]:
        if claim["kind"] == "mean" and claim.get("phase") == "test":
            rows.append((claim["where"].removeprefix("text on "), float(claim["value"])))
    return rows


def law_rows(tasks: pd.DataFrame) -> list[dict[str, Any]]:
    """One row per scaling: the law, its reached-only twin, the held-out and Table 1 R²."""
    rows = []
    for scaling, group in tasks.groupby("scaling", sort=False):
        law = measure.fit_law(group)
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
                "b x vmax dt": law.slope / VMAX_STEPS_PER_M,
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


def figure(tasks: pd.DataFrame, laws: dict[str, measure.Law]) -> plt.Figure:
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
        ax.plot(span, law.intercept + VMAX_STEPS_PER_M * span, color="black", ls=":",
                label="travel at vmax: 2000 steps per m")  # fmt: skip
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


def write(settings: Any, out: Path) -> list[Path]:
    """distance_law.md, .csv and .png from the records under ``settings.results_root``."""
    tasks = measure.test_tasks(settings.results_root)
    lines = [
        "# The distance law: steps against the reach (`causes_rule.md`)",
        "",
        "Per test task, steps = a + b d, with d the distance [m] from the previous task's "
        "target, by least squares over every test task (timeouts at 2000) of the paper-scale "
        "records of Figs 2-5 (Fig 5 D only) at lr 5e-5, 1e-4 and 1e-3, seeds 0-9, gravity x4, "
        "the mid and spec regions pooled, first touch; one law per input scaling. The OSC's "
        f"speed limit alone gives b = 1 / (vmax dt) = {VMAX_STEPS_PER_M:.0f} steps per metre. "
        "Held out: each seed's runs predicted by the law fitted on the other seeds.",
        "",
    ]
    if tasks.empty:
        lines.append("Not run yet: no record the law names is stored.")
        return [write_text(out / "distance_law.md", "\n".join(lines) + "\n")]
    rows = law_rows(tasks)
    table = pd.DataFrame(rows)
    lines += [markdown(table.map(_fmt)), ""]
    laws = {s: measure.fit_law(g) for s, g in tasks.groupby("scaling", sort=False)}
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
        *figures.save(figure(tasks, laws), out, "distance_law", formats=("png",)),
    ]
