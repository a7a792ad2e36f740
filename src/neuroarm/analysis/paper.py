"""Everything ``make figures`` writes into paper_figures/, from the stored runs.

fig1_block_diagram, fig2_ensemble_size, fig3_learning_rate, fig4_target_count,
fig5_training_variants, load_sensitivity        (.png and .pdf)
learning_curves_<experiment>                    (.png and .pdf)
table1.csv, table1.md, table1.tex               (Table 1, ours beside the paper's)
comparison.md, comparison.csv                   (every published number, verdicts)
readings.md, readings.csv, readings.png, sensitivity.png   (the readings study)
controllers.md, controllers.csv, controllers.png            (PD / integral / SNN)
precision.md, precision.csv                                 (32 bits against 64)
learning.md, learning.csv, learning_runs.csv, learning.png   (transient, geometry, rest)
input_map.md, input_map.csv                                 (sct against tfww, paired)
variance.md, variance.csv                                   (targets against network)
default_reading.md, default_reading.csv                     (the default on seeds 3-9)
pretraining.md, pretraining.csv, pretraining.png            (pre-training strategies)
target_sets.md, target_sets.csv, target_sets.png            (what makes a set learn faster)
steps_vs_distance.png, steps_vs_distance.csv                (steps against target geometry)
reading_<key>/                  (the paper's outputs under each further reading)
"""

from __future__ import annotations

import logging
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from neuroarm.analysis import (
    controllers_report,
    default_reading_report,
    input_map_report,
    learning_report,
    precision,
    pretraining_report,
    readings_report,
    target_sets_report,
    variance_report,
)
from neuroarm.analysis.comparison import Comparison
from neuroarm.analysis.energy import EnergyConstants
from neuroarm.analysis.geometry import distance_frame, explained
from neuroarm.analysis.readings import (
    holdout_ids,
    map_of_reading,
    reading_of,
    rule_text,
    under_reading,
)
from neuroarm.analysis.study import (
    EXPERIMENTS,
    ConditionRuns,
    collect,
    condition_label,
    experiment,
    published,
    run_choices,
)
from neuroarm.analysis.table1 import FLAG_NOTE, interval, seed_spread, table1_frame
from neuroarm.analysis.tables import booktabs, markdown
from neuroarm.analysis.verdicts import DEFAULT_MARGIN, NOT_RUN, rules_text
from neuroarm.config.validation import training_cycles
from neuroarm.runs.records import find_runs, write_text


@dataclass(frozen=True)
class AnalysisSettings:
    results_root: Path
    out_dir: Path
    n_resamples: int = 9999
    seed: int = 0
    rolling_window: int = 20
    margin: float = DEFAULT_MARGIN
    readings_root: Path | None = None
    readings_fit: tuple[str, ...] = ()
    readings_holdout_targets: tuple[int, ...] = (5, 9)
    outputs: tuple[str, ...] = ("paper", "readings")
    replace_with_empty: bool = False
    controllers_root: Path | None = None
    energy: EnergyConstants | None = None
    # (key, reading name) of each reading the paper's outputs are made for: the first
    # writes out_dir itself, each other out_dir/reading_<key>/; () counts every run
    paper_readings: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        if self.n_resamples < 100:
            raise ValueError(f"n_resamples={self.n_resamples} is not allowed: an integer >= 100")
        if self.rolling_window < 1:
            raise ValueError(f"rolling_window={self.rolling_window} is not allowed: >= 1")
        if not 0 < self.margin < 1:
            raise ValueError(f"margin={self.margin} is not allowed: a fraction in (0, 1)")
        if not set(self.outputs) <= set(OUTPUTS):
            raise ValueError(f"outputs={list(self.outputs)} is not allowed: a subset of {OUTPUTS}")


OUTPUTS = (
    "paper",
    "readings",
    "controllers",
    "precision",
    "learning",
    "input_map",
    "variance",
    "default_reading",
    "pretraining",
    "target_sets",
)
log = logging.getLogger(__name__)


class NoRuns(RuntimeError):
    """There are no runs to report on, and a report is already stored."""


def build(settings: AnalysisSettings) -> list[Path]:
    """Write the outputs asked for: ``paper`` (every figure, Table 1, the comparison),
    ``readings`` (the readings report, from ``settings.readings_root``), ``controllers``
    (the controller comparison, from ``settings.controllers_root``).

    All or nothing: every file is written into a staging folder inside ``out_dir`` first
    and moved into place (each move atomic) only once all of them are written, so an
    error leaves the stored outputs as they were, never old and new mixed.
    """
    from neuroarm.viz import figures

    figures.set_style()
    if "paper" in settings.outputs:
        _refuse_an_empty_report(settings)
    settings.out_dir.mkdir(parents=True, exist_ok=True)
    remove_dead_staging(settings.out_dir)
    staging = Path(tempfile.mkdtemp(prefix=f"{STAGING}{os.getpid()}-", dir=settings.out_dir))
    try:
        staged = []
        if "paper" in settings.outputs:
            staged += _paper_outputs(settings, staging)
        if "readings" in settings.outputs and settings.readings_root is not None:
            staged += readings_report.write(settings, staging)
        if "controllers" in settings.outputs and settings.controllers_root is not None:
            staged += controllers_report.write(settings, staging)
        for output, write in STUDY_REPORTS.items():
            if output in settings.outputs:
                staged += write(settings, staging)
        return [_move(path, settings.out_dir / path.relative_to(staging)) for path in staged]
    finally:
        shutil.rmtree(staging, ignore_errors=True)


# the outputs that are one study's report each: output name -> its writer (settings, folder)
STUDY_REPORTS = {
    "precision": precision.write,
    "learning": learning_report.write,
    "input_map": input_map_report.write,
    "variance": variance_report.write,
    "default_reading": default_reading_report.write,
    "pretraining": pretraining_report.write,
    "target_sets": target_sets_report.write,
}
STAGING = ".staging-"  # <out_dir>/.staging-<pid>-<random>/: a build's files before the move


def remove_dead_staging(out_dir: Path) -> None:
    """Remove the staging folders of builds whose process is gone (killed mid-build); a
    live build's folder is left alone."""
    for folder in out_dir.glob(f"{STAGING}*"):
        pid = folder.name.removeprefix(STAGING).split("-", 1)[0]
        if not pid.isdigit() or not _alive(int(pid)):
            shutil.rmtree(folder, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def _move(staged: Path, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    return staged.replace(target)


def _refuse_an_empty_report(settings: AnalysisSettings) -> None:
    runs = find_runs(settings.results_root)
    names = {exp.name for exp in EXPERIMENTS}
    n_runs = int(runs.experiment.isin(names).sum()) if not runs.empty else 0
    log.info("found %d runs of the paper's experiments under %s", n_runs, settings.results_root)
    stored = settings.out_dir / "comparison.md"
    if n_runs == 0 and stored.exists() and not settings.replace_with_empty:
        raise NoRuns(
            f"no runs of the paper's experiments under {settings.results_root}: not "
            f"replacing the stored report {stored} and its figures with empty ones "
            "(replace_with_empty=true does; "
            "outputs=[readings] writes the readings report alone)"
        )


def _paper_outputs(settings: AnalysisSettings, out: Path) -> list[Path]:
    """Figs 1-5, Table 1 and the comparison for each of ``settings.paper_readings`` (its
    runs only), the first into ``out``, every other into ``out/reading_<key>/``; the first
    comparison.md also gives every reading's verdict counts."""
    if not settings.paper_readings:
        return _outputs_of(settings, collect(settings.results_root), out, {}, "every run")[0]
    studies = {
        key: collect(settings.results_root, keep=under_reading(name))
        for key, name in settings.paper_readings
    }
    (main, _), *others = settings.paper_readings
    written, counts = _geometry_outputs(settings, out), {}
    for key, name in others:
        if any(studies[key][exp.name] for exp in EXPERIMENTS):
            where = out / f"reading_{key}"
            files, counts[name] = _outputs_of(settings, studies[key], where, {}, _label(name))
            written += files
    main_name = dict(settings.paper_readings)[main]
    return written + _outputs_of(settings, studies[main], out, counts, _label(main_name))[0]


def _label(reading: str) -> str:
    """A figure's line naming its reading and input map."""
    factors = " / ".join(p for p in reading.split(" / ") if not p.startswith("map "))
    return f"reading {factors}, input map {map_of_reading(reading)}"


def _geometry_outputs(settings: AnalysisSettings, out: Path) -> list[Path]:
    """steps_vs_distance.png and .csv over every finished run of the paper's experiments."""
    from neuroarm.viz import figures

    frame = distance_frame(settings.results_root)
    # R^2 over Table 1's runs, whose conditions differ in nothing but their targets
    table1 = frame[frame.experiment == "fig4_target_count"]
    r2 = {column: explained(table1, column) for column in ("train_mean", "test_mean")}
    figure = figures.steps_against_distance(frame, r2)
    written = figures.save(figure, out, "steps_vs_distance", formats=("png",))
    return [*written, write_text(out / "steps_vs_distance.csv", frame.to_csv(index=False))]


def claim_set(row_id: str, settings: AnalysisSettings) -> str:
    """Which set of the readings study a published number belongs to: ``fit`` (chose the
    reading), ``hold-out`` (judged only after the choice) or '' (neither)."""
    if row_id in settings.readings_fit:
        return "fit"
    return "hold-out" if row_id in holdout_ids(settings.readings_holdout_targets) else ""


def _outputs_of(
    settings: AnalysisSettings,
    study,
    out: Path,
    other_readings: dict[str, pd.DataFrame],
    label: str,
) -> tuple[list[Path], pd.DataFrame]:
    """The paper's outputs of one study into ``out``, and its comparison's rows; ``label``
    names the reading and input map in every figure's title."""
    from neuroarm.viz import block_diagram, figures

    comparison = Comparison(
        study, published(), settings.n_resamples, settings.seed, settings.margin
    )
    written = figures.save(block_diagram.block_diagram(), out, "fig1_block_diagram")
    for exp in EXPERIMENTS:
        panels = [_panel(exp, value, study[exp.name].get(value)) for value in exp.values]
        ran = any(study[exp.name].values())
        shown = "one run per panel (its condition's seeds in brackets)" if ran else "not run yet"
        title = f"{exp.figure}: time to target by {exp.label}\n{label}\n{shown}"
        written += figures.save(figures.histograms(title, panels), out, exp.name)
        curves = figures.learning_curves(
            f"{exp.figure}: learning over time\n{label}\n{shown}",
            panels,
            window=settings.rolling_window,
        )
        written += figures.save(curves, out, f"learning_curves_{exp.name}")
    written += _write_table1(comparison, out)
    rows = pd.DataFrame([r.as_dict() for r in comparison.rows()])
    rows.insert(1, "set", [claim_set(i, settings) for i in rows.id])
    markdown_text = comparison_markdown(rows, study, comparison, other_readings)
    written += [
        write_text(out / "comparison.csv", rows.to_csv(index=False)),
        write_text(out / "comparison.md", markdown_text),
    ]
    return written, rows


def _panel(exp, value, condition: ConditionRuns | None) -> tuple[str, pd.DataFrame | None]:
    tasks = condition.tasks(condition.seeds[0]) if condition else None
    label = condition_label(exp, value)
    if condition:
        from neuroarm.viz.figures import shown_of

        label += f"\n[{shown_of(condition.seeds)}, {condition.profile} scale]"
    return label, tasks


def _write_table1(comparison: Comparison, out: Path) -> list[Path]:
    table = table1_frame(comparison)
    spread = seed_spread(comparison)
    title = "# Table 1: time to target [steps], test vs training phase (seeds pooled)\n\n"
    spread_text = (
        "\n## Is the paper's CI a meaningful target?\n\n"
        "The standard deviation of each mean over seeds (each seed a new set of random "
        "targets and a new network) beside the half-width of the paper's 95% CI:\n\n"
        + markdown(spread)
        if not spread.empty
        else ""
    )
    caption = "Time to target [steps]: test vs training phase, paper and ours."
    return [
        write_text(out / "table1.csv", table.to_csv(index=False)),
        write_text(out / "table1.md", title + markdown(table) + "\n" + FLAG_NOTE + spread_text),
        write_text(out / "table1.tex", booktabs(table, caption)),
    ]


def _run_summary(condition: ConditionRuns, seed: int) -> str:
    cfg = condition.config(seed)
    return (
        f"{cfg.n_neurons}x{cfg.adaptation.n_ensembles} neurons, lr {cfg.learning_rate:g}, "
        f"{cfg.n_targets} targets, {training_cycles(cfg)} cycles, "
        f"{cfg.task.n_test_tasks} test tasks, load {cfg.load.name}"
    )


def load_sensitivity_markdown(study, comparison: Comparison) -> str:
    exp = experiment("load_sensitivity")
    records = []
    for value in exp.values:
        condition = study[exp.name].get(value)
        if condition is None or condition.partial():
            status = NOT_RUN if condition is None else f"partial: {condition.partial()}"
            records.append({"load": value[0], "lr": value[1], "status": status})
            continue
        c = comparison.stats(exp.name, value, condition.seeds[0])
        records.append(
            {
                "load": value[0],
                "lr": value[1],
                "status": condition.profile,
                "mean training [steps]": c.train.value,
                "mean test [steps]": c.test.value,
                "test 95% CI": interval(c.test.low, c.test.high),
                "completed training": c.completion_train,
                "completed test": c.completion_test,
            }
        )
    return markdown(pd.DataFrame(records))


def _runs_used(study) -> list[str]:
    lines = []
    for exp in EXPERIMENTS:
        for value, condition in study[exp.name].items():
            for seed in condition.seeds:
                state = condition.status[seed] if condition.complete[seed] else "partial"
                lines.append(
                    f"- {exp.name} / {condition_label(exp, value)} / seed {seed} "
                    f"[{condition.profile}, {state}, {_run_summary(condition, seed)}, "
                    f"reading {_reading_of(condition, seed)}]: `{condition.runs[seed]}`"
                )
    return lines


def _reading_of(condition: ConditionRuns, seed: int) -> str:
    """The reading of the paper's silent choices a run was made under (readings study)."""
    return reading_of(condition.config(seed))


def _readings_line(study) -> str:
    """Which readings produced the numbers, with how many runs each."""
    counts: dict[str, int] = {}
    for exp in EXPERIMENTS:
        for condition in study[exp.name].values():
            for seed in condition.seeds:
                name = _reading_of(condition, seed)
                counts[name] = counts.get(name, 0) + 1
    if not counts:
        return ""
    listed = ", ".join(f"**{name}** ({n} runs)" for name, n in sorted(counts.items()))
    return f"Runs under the reading(s): {listed} (see `readings.md`).\n"


def verdict_counts(rows: pd.DataFrame) -> pd.DataFrame:
    """Verdict counts of a comparison: all numbers, the fit set, the hold-out."""
    sets = {
        "all": rows,
        "fit set": rows[rows.set == "fit"],
        "hold-out": rows[rows.set == "hold-out"],
    }
    return (
        pd.DataFrame({name: part.verdict.value_counts() for name, part in sets.items()})
        .fillna(0)
        .astype(int)
    )


def comparison_markdown(
    rows: pd.DataFrame,
    study,
    comparison: Comparison,
    other_readings: dict[str, pd.DataFrame] | None = None,
) -> str:
    counts = rows.verdict.value_counts().to_dict()
    summary = ", ".join(f"{v}: {counts[v]}" for v in sorted(counts))
    run_lines = _runs_used(study)
    parts = [
        "# Does the paper hold? Published numbers beside ours\n",
        f"{len(rows)} published numbers and claims; {summary}.\n",
        _readings_line(study),
    ]
    if other_readings:
        tables = [("this report's reading", rows), *other_readings.items()]
        parts.append(
            "\n## Verdicts under each reading (set: the readings study's fit set and hold-out)\n"
        )
        for name, table in tables:
            counted = verdict_counts(table).reset_index(names="verdict")
            parts += [f"**{name}**\n", markdown(counted)]
        parts.append("Each other reading's full report: `reading_<key>/comparison.md`.\n")
    parts += [
        rules_text(comparison.margin),
        "\n## The `prediction` column answers another question\n",
        'Not "does our number land near theirs?" (the verdict, unchanged by it) but "could '
        "the published number have come from this method with another draw of the targets "
        'and the network?", by the rule committed before the runs it needs:\n',
        rule_text("prediction_rule.md"),
        "\n## Numbers\n",
        markdown(rows),
        "\n## Runs used\n",
        "\n".join(run_lines) + "\n" if run_lines else "No runs stored yet.\n",
        "\n## Load sensitivity (no published numbers: our runs side by side)\n",
        load_sensitivity_markdown(study, comparison),
        "\n## Choices the runs depend on (docs/explanation/the-paper.md)\n",
    ]
    choices: dict[str, set[str]] = {}
    for exp in EXPERIMENTS:
        for condition in study[exp.name].values():
            for key, value in run_choices(condition).items():
                choices.setdefault(key, set()).add(str(value))
    if choices:
        parts.append("\n".join(f"- {k}: {', '.join(sorted(v))}" for k, v in choices.items()))
        parts.append("\n")
    else:
        parts.append("No runs stored yet.\n")
    context = comparison.published.get("context", [])
    if context:
        parts.append("\n## Context (not a claim about the algorithm)\n")
        parts.extend(f"- {c['where']}: {c['text']}\n" for c in context)
    return "\n".join(parts)
