"""pretraining.md, pretraining.csv and pretraining.png: the pre-training comparison, with
its rule as committed before its runs (``pretraining_rule.md``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.inputs import SCALING_TITLES, reported_scalings, rows_on, stacked
from neuroarm.studies.common.labels import runs_label
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.pretraining import machine_check
from neuroarm.studies.pretraining.measure import (
    EXPECTED_SEEDS,
    OUTCOMES,
    REFERENCE,
    STRATEGIES,
    compare,
    finished_seeds,
    judged,
    outcomes,
)
from neuroarm.viz.figures import seeds_label, wrapped

UNITS = {"test_mean": "steps", "test_reach": "points"}


def protocol_label(frame: pd.DataFrame) -> str:
    """What the runs of ``frame`` (:func:`~neuroarm.studies.pretraining.measure.outcomes`) ran
    under, read from their records: reading (with its map), precision, scale and seeds."""
    if frame.empty:
        return "not run yet"
    named = runs_label(frame, {"reading": "reading", "precision": "precision", "scale": "scale"})
    return f"{named}, {seeds_label(frame.seed)}"


OFF_DESIGN = (
    "\nLeft out, their design (targets, test targets, training phase, cycles, order) none of "
    "the rule's strategies (`neuroarm.studies.pretraining.measure.DESIGNS`): "
)
MACHINES = (
    "One seed's runs share its draws, but the same code on another CPU can take other "
    "steps (the last bits of numpy's vector kernels differ; `neuroarm.recording.provenance`), so "
    "a strategy whose runs were made on another CPU than cyclic training's differs from it "
    "by that as well. The rule does not name the machine, and this report does not "
    "separate its part. The runs per strategy and machine (the CPU model, with its ISA "
    "level where the record names it):\n"
)
ONE_MACHINE = (
    "Not needed on this input: every run of the study on it was made on one machine ({}), "
    "so no strategy's difference from cyclic training includes a machine's.\n"
)


def machines(frame: pd.DataFrame) -> pd.DataFrame:
    """Runs per strategy (rows, cyclic first) and machine (columns)."""
    order = [s for s in (REFERENCE, *STRATEGIES) if s in set(frame.strategy)]
    table = pd.crosstab(frame.strategy, frame.machine).reindex(order)
    return table.reset_index().rename_axis(columns=None)


def machine_check_section(
    table: pd.DataFrame, diverged: pd.DataFrame, study: pd.DataFrame, complete: bool
) -> list[str]:
    """The machine-check rule, its reruns' state and its table
    (:func:`neuroarm.studies.pretraining.machine_check.check`); where it has no reruns and
    the ``study``'s runs (:func:`outcomes`' frame, one input's), all ``complete``, share
    one machine, that it is not needed there."""
    parts = [rule_text("pretraining", "machine_check_rule.md")]
    if table.empty:
        used = sorted(set(study.machine)) if complete and not study.empty else []
        if len(used) == 1 and used[0] != "not recorded":
            return [ONE_MACHINE.format(used[0])]
        return [*parts, "Not run yet.\n"]
    if not diverged.empty:
        parts.append("Diverged, left out: " + ", ".join(diverged.run_name) + ".\n")
    return [*parts, markdown(table)]


def figure(panels: list[tuple[str, pd.DataFrame, str]]) -> plt.Figure:
    """One row per input scaling (``panels``: scaling, :func:`compare`'s rows, what the
    runs ran under, :func:`protocol_label`): each strategy's paired difference from
    cyclic training per outcome."""
    fig = plt.figure(figsize=(10, 3.8 * len(panels)), layout="constrained")
    rows = fig.subfigures(len(panels), 1, squeeze=False)[:, 0]
    for row, (scaling, results, protocol) in zip(rows, panels, strict=True):
        row.suptitle(wrapped(f"{SCALING_TITLES[scaling]}; {protocol}", 120), fontsize=9)
        for axis, outcome in zip(row.subplots(1, len(OUTCOMES)), OUTCOMES, strict=True):
            mine = results[results.outcome == outcome] if not results.empty else results
            for i, (_, r) in enumerate(mine.iterrows()):
                mean = r["mean difference"]
                axis.errorbar([i], [mean], yerr=[[mean - r.low], [r.high - mean]],
                              fmt="o", capsize=4)  # fmt: skip
            axis.axhline(0.0, color="grey", linewidth=0.8)
            axis.set_xticks(range(len(mine)), list(mine.strategy) if not mine.empty else [])
            axis.set_title(f"{outcome}: strategy - {REFERENCE} [{UNITS[outcome]}]", fontsize=9)
            if mine.empty:
                axis.set(yticks=[])
                axis.text(0.5, 0.5, "not run yet", ha="center", va="center",
                          transform=axis.transAxes)  # fmt: skip
    fig.suptitle("Pre-training strategies against cyclic training: paired by seed, 95% t "
                 "interval, one row per input", fontsize=10)  # fmt: skip
    return fig


def section(
    scaling: str, frame: pd.DataFrame, diverged: pd.DataFrame, results: pd.DataFrame,
    checked: pd.DataFrame, check_diverged: pd.DataFrame,
) -> list[str]:  # fmt: skip
    """One input scaling's comparison, machines and machine check, in markdown."""
    finished = finished_seeds(frame, diverged)
    missing = [f"{s}: {n}" for s, n in finished.items() if n < EXPECTED_SEEDS]
    parts = [f"\n## {SCALING_TITLES[scaling]}\n"]
    if missing:
        counts = "; ".join(missing)
        parts.append(f"Not complete (seeds finished, of {EXPECTED_SEEDS}): {counts}. "
                     "Nothing is judged before every run is in.\n")  # fmt: skip
    if not diverged.empty:
        parts.append("Diverged, left out: " + ", ".join(diverged.run_name) + ".\n")
    return [
        *parts,
        "\n### Paired differences\n",
        markdown(results) if not results.empty else "Not run yet.\n",
        "\n### Machines\n",
        MACHINES,
        markdown(machines(frame)) if not frame.empty else "Not run yet.\n",
        "\n### Machine check\n",
        *machine_check_section(checked, check_diverged, frame, complete=not missing),
    ]


def write(settings: Any, out: Path) -> list[Path]:
    found = outcomes(settings.results_root)
    scalings = reported_scalings(
        pd.Series([*found.frame.get("scaling", []), *found.diverged.scaling])
    )
    parts = ["# Which pre-training helps?\n", rule_text("pretraining", "pretraining_rule.md"),
             "\nThe rule is applied to each input scaling's runs on their own."]  # fmt: skip
    if found.off_design:
        parts.append(OFF_DESIGN + ", ".join(f"`{name}`" for name in found.off_design) + ".\n")
    all_results, all_checked, panels = [], [], []
    for scaling in scalings:
        frame, diverged = rows_on(found.frame, scaling), rows_on(found.diverged, scaling)
        results = judged(compare(frame), finished_seeds(frame, diverged))
        if not results.empty:  # the machines this input's runs were made on, for the README
            results = results.assign(machines=" | ".join(sorted(set(frame.machine))))
        checked, check_diverged = machine_check.check(settings.results_root, frame, scaling)
        parts += section(scaling, frame, diverged, results, checked, check_diverged)
        all_results.append((scaling, results))
        all_checked.append((scaling, checked))
        panels.append((scaling, results, protocol_label(frame)))
    written = [
        write_text(out / "pretraining.md", "\n".join(parts) + "\n"),
        write_text(
            out / "pretraining.csv", stacked(all_results, pd.DataFrame()).to_csv(index=False)
        ),
        write_text(
            out / "machine_check.csv", stacked(all_checked, pd.DataFrame()).to_csv(index=False)
        ),
    ]
    fig = figure(panels)
    fig.savefig(out / "pretraining.png", dpi=120)
    plt.close(fig)
    return [*written, out / "pretraining.png"]
