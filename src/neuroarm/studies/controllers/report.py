"""The controller comparison's outputs: controllers.md, controllers.csv, controllers.png."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd

from neuroarm.config.compose import compose
from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.controllers.measure import (
    CONTROLLERS,
    SCALES,
    ControllerRun,
    collect,
    findings,
    gain_sweep,
    grouped,
    summary,
)
from neuroarm.viz import figures, histograms

COMMANDS = (
    "python reproduce/run.py -m +experiment=controllers seed=0 results_root=runs",
    "python reproduce/run.py -m +experiment=controllers seed=0,1,2 profile=quick "
    "task.train_cycles=5 task.n_test_tasks=50 results_root=runs",
)
SHOWN = {
    "reading": "reading",
    "scale": "scale",
    "controller": "controller",
    "seeds": "seeds",
    "reached_pct": "reached [%]",
    "reached_pct_by_seed": "reached by seed [%]",
    "train_mean": "train mean [steps]",
    "train_ci": "train 95% CI",
    "test_mean": "test mean [steps]",
    "test_ci": "test 95% CI",
    "test_mean_by_seed": "test mean by seed",
    "speedup_pct": "speed-up [%]",
    "spikes_per_step": "spikes / step",
    "synaptic_events_per_step": "synaptic events / step",
    "energy_neuromorphic_uj": "energy Loihi [uJ/step]",
    "energy_dense_uj": "energy dense [uJ/step]",
    "energy_neuromorphic_frozen_uj": "Loihi, no learning",
    "energy_dense_frozen_uj": "dense, no learning",
}


def write(settings: Any, out: Path) -> list[Path]:
    """Write the comparison from ``settings.controllers.results_root`` (none without one) into
    ``out``."""
    root = settings.controllers.results_root
    if root is None:
        return []
    runs = collect(root)
    table = summary(runs, settings.energy, settings.n_resamples, settings.seed)
    figure = controller_figure(runs)
    written = figures.save(figure, out, "controllers", formats=("png",))
    written.append(write_text(out / "controllers.csv", table.to_csv(index=False)))
    sweep = gain_sweep(root)
    written.append(write_text(out / "controllers.md", report(table, settings, sweep)))
    return written


def controller_figure(runs: list[ControllerRun]) -> plt.Figure:
    """One row per (reading, scale) that ran more than one controller, one column per
    controller: a reading's controllers side by side, each cell its seeds' tasks pooled.
    A reading run with one controller only is in the table, not the figure."""
    groups = grouped(runs)
    ran: dict[str, list[str]] = {}
    for reading, scale, controller in groups:
        ran.setdefault(f"{reading}, {SCALES.get(scale, scale)}", []).append(controller)
    rows = [row for row, controllers in ran.items() if len(controllers) > 1]
    columns = [name for key, name in CONTROLLERS.items() if any(k[2] == key for k in groups)]
    cells = {
        (f"{reading}, {SCALES.get(scale, scale)}", CONTROLLERS.get(c, c)): (
            figures.seeds_label([r.seed for r in group]),
            pd.concat([r.tasks for r in group], ignore_index=True),
        )
        for (reading, scale, c), group in groups.items()
    }
    timeout = max(int(r.config.task.max_steps) for r in runs) if runs else None
    return histograms.histogram_grid(
        "Time to target by controller: a row per reading and scale that ran more than one "
        "controller (the rest: controllers.md)\neach cell: its seeds' tasks pooled",
        rows or ["no runs"],
        columns or ["controllers"],
        cells,
        timeout or int(compose().task.max_steps),
    )


def report(table: pd.DataFrame, settings: Any, sweep: pd.DataFrame | None = None) -> str:
    lines = [
        "# What the spiking network buys: PD only, PD + integral term, PD + SNN",
        "",
        "The same load (extra gravity), targets, seeds and protocol for three controllers: "
        "the OSC alone (`adaptation=none`), the OSC plus the classical "
        "integral term u_I = ki * integral(u_train) dt clamped to +-limit "
        "(`adaptation=integral`, ki chosen by `+experiment=integral_gain`), and the "
        "OSC plus the paper's spiking network. Reach rate over all tasks; means over the "
        "tasks that did not diverge, seeds pooled, with 95% bootstrap CIs; each seed's "
        "value beside. Made by:",
        "",
        *[f"    {command}" for command in COMMANDS],
        "",
        "(each under `reading=spec` and the default `reading=best_fit`).",
        "",
        "PD only is no adaptive term at all. It is not Fig 5 A's learning rate 0: there "
        "the network runs, but its decoders stay at their initial zeros, so it adds "
        "exactly 0 N m. Its reaches are therefore identical to PD only's "
        "(`tests/studies/test_controllers.py`); the zero comes from the initial weights, not "
        "from having no network.",
        "",
    ]
    if table.empty:
        return "\n".join([*lines, "No runs of `+experiment=controllers` found: not run yet.\n"])
    lines += ["## What the numbers say", "", *[f"- {s}" for s in findings(table)], ""]
    lines += ["## The table", "", markdown(table[list(SHOWN)].rename(columns=SHOWN)), ""]
    if sweep is not None and not sweep.empty:
        lines += [
            "## The integral gain (`+experiment=integral_gain`)",
            "",
            "The rule, fixed before the sweep ran: the ki with the highest reach rate over "
            "all tasks, ties broken by the fewer mean steps; quick scale, seed 0, best-fit "
            "reading (`conf/experiment/integral_gain.yaml`).",
            "",
            markdown(sweep),
            "",
        ]
    constants = "\n".join(f"- `{k}`: {v} pJ" for k, v in asdict(settings.energy).items())
    lines += [
        "## The energy estimate (an estimate, not a measurement)",
        "",
        "Per step of 1 ms (so uJ/step is also the average power in mW) of the adaptive "
        "term alone, from the stored activity counts and the per-operation energies of "
        "`conf/analysis.yaml` (`energy`, each cited there; "
        "`neuroarm/studies/common/energy.py` has the formulas):",
        "",
        "- Loihi-class hardware: every neuron updates each step, each spike is one "
        "synaptic operation per decoded output, each PES weight update one synaptic "
        "update. PES changes every weight every step while learning, so learning "
        "dominates the estimate; in a frozen test phase only neuron updates and spikes "
        "remain.",
        "- Dense float32 arithmetic: N (d + n_output + 2) multiply-accumulates per step "
        "plus one per PES weight update, each with one operand loaded from cache. The "
        "integral term is one MAC per joint.",
        "",
        constants,
        "",
    ]
    return "\n".join(lines)
