"""comparison.md|csv and table1.md|csv|tex: every published number beside ours, with the
verdict rules, the prediction rule, the runs used and the choices they depend on."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.config.validation import training_cycles
from neuroarm.recording.atomic_files import write_text
from neuroarm.recording.records import STATUS_DIVERGED
from neuroarm.recording.saturation import SATURATED, input_line
from neuroarm.studies.common.comparison import Comparison
from neuroarm.studies.common.experiments import (
    EXPERIMENTS,
    UNPAIRED,
    ConditionRuns,
    condition_label,
    experiment,
    run_choices,
)
from neuroarm.studies.common.reading_names import reading_of
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.stats import mean_sd
from neuroarm.studies.common.tables import booktabs, markdown
from neuroarm.studies.common.verdicts import NOT_RUN, rules_text
from neuroarm.studies.input_scaling.measure import saturation_of
from neuroarm.studies.paper.table1 import FLAG_NOTE, seed_spread, table1_frame


def write_table1(comparison: Comparison, out: Path) -> list[Path]:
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


def spread_over_seeds(values: list[float], digits: int) -> str:
    """The seeds' mean ± sd (n - 1) of one number, its value alone with "(one seed)" for
    one seed, "" for none."""
    if not values:
        return ""
    if len(values) == 1:
        return f"{values[0]:.{digits}f} (one seed)"
    return mean_sd(values, digits)


def load_sensitivity_markdown(study, comparison: Comparison) -> str:
    """The load-sensitivity table: per load and learning rate, its runs' seeds, statuses,
    scale and input saturation, and the seeds' mean ± sd of each phase's mean [steps] and
    completed fraction. A diverged run's numbers are not computed, as in Table 1."""
    exp = experiment("load_sensitivity")
    records = []
    for value in exp.values:
        condition = study[exp.name].get(value)
        if condition is None or condition.partial():
            status = NOT_RUN if condition is None else f"partial: {condition.partial()}"
            records.append({"load": value[0], "lr": value[1], "status": status})
            continue
        diverged = [s for s in condition.seeds if condition.status[s] == STATUS_DIVERGED]
        finished = [comparison.stats(exp.name, value, s) for s in condition.seeds
                    if s not in diverged]  # fmt: skip
        saturated = [saturation_of(condition.runs[s])[1] == SATURATED for s in condition.seeds]
        records.append(
            {
                "load": value[0],
                "lr": value[1],
                "seeds": ", ".join(str(s) for s in condition.seeds),
                "status": f"diverged: seed {', '.join(map(str, diverged))}"
                if diverged
                else "complete",
                "scale": condition.profile,
                "input saturated": f"{sum(saturated)} of {len(saturated)}",
                "mean training [steps]": spread_over_seeds([c.train.value for c in finished], 1),
                "mean test [steps]": spread_over_seeds([c.test.value for c in finished], 1),
                "completed training": spread_over_seeds([c.completion_train for c in finished], 3),
                "completed test": spread_over_seeds([c.completion_test for c in finished], 3),
            }
        )
    return markdown(pd.DataFrame(records))


RUNS_FILE = "comparison_runs.md"  # the run list, beside comparison.md


def runs_markdown(study) -> str:
    """comparison_runs.md: every run the comparison used, one line each (experiment,
    condition, seed, scale, status, its numbers, reading and directory)."""
    lines = _runs_used(study)
    body = "\n".join(lines) + "\n" if lines else "No runs stored yet.\n"
    return f"# The runs behind comparison.md\n\n{len(lines)} runs.\n\n{body}"


def _runs_used(study) -> list[str]:
    lines = []
    for exp in (*EXPERIMENTS, UNPAIRED):
        for value, condition in study.get(exp.name, {}).items():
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


def _input_line(study) -> str:
    """Which input scaling the runs had, and how many were input saturated."""
    runs = [
        (str(condition.config(seed).arm.input_scaling.mode), saturation_of(condition.runs[seed])[1])
        for exp in EXPERIMENTS
        for condition in study[exp.name].values()
        for seed in condition.seeds
    ]
    return input_line(runs)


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
    n_runs = len(_runs_used(study))
    parts = [
        "# Does the paper hold? Published numbers beside ours\n",
        f"{len(rows)} published numbers and claims; {summary}.\n",
        _readings_line(study),
        _input_line(study),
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
        rule_text("prediction", "prediction_rule.md"),
        "\nFig 2's deficit has a second interval, `prediction_unpaired`, from draws whose two "
        "ensemble sizes do not share their targets, by the amendment committed before its "
        "runs:\n",
        rule_text("prediction", "prediction_unpaired_rule.md"),
        "\n## Numbers\n",
        markdown(rows),
        "\n## Runs used\n",
        f"{n_runs} runs, one line each with its numbers and directory: `{RUNS_FILE}`.\n",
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
