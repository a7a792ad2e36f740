"""Everything ``make figures`` writes into paper_figures/, from whatever runs are stored.

fig1_block_diagram, fig2_ensemble_size, fig3_learning_rate, fig4_target_count,
fig5_training_variants, load_sensitivity        (.png and .pdf)
learning_curves_<experiment>                    (.png and .pdf)
table1.csv, table1.md, table1.tex               (Table 1, ours beside the paper's)
comparison.md, comparison.csv                   (every published number, verdicts)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.analysis.report import RULES, Comparison, run_choices
from neuroarm.analysis.study import EXPERIMENTS, collect, condition_label, published
from neuroarm.viz import figures


@dataclass(frozen=True)
class AnalysisSettings:
    results_root: Path
    out_dir: Path
    n_resamples: int = 9999
    seed: int = 0
    rolling_window: int = 20

    def __post_init__(self) -> None:
        if self.n_resamples < 100:
            raise ValueError(f"n_resamples={self.n_resamples} is not allowed: an integer >= 100")
        if self.rolling_window < 1:
            raise ValueError(f"rolling_window={self.rolling_window} is not allowed: >= 1")


def _markdown(frame: pd.DataFrame) -> str:
    """A GitHub-flavoured Markdown table (no extra dependency)."""
    header = "| " + " | ".join(str(c) for c in frame.columns) + " |"
    rule = "|" + "|".join("---" for _ in frame.columns) + "|"
    body = ["| " + " | ".join(_cell(v) for v in row) + " |" for row in frame.itertuples(False)]
    return "\n".join([header, rule, *body]) + "\n"


def _cell(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.4g}"
    return str(value).replace("|", "/")


def _booktabs(frame: pd.DataFrame, caption: str) -> str:
    columns = " & ".join(str(c).replace("_", r"\_") for c in frame.columns)
    lines = [
        r"\begin{table}[t]",
        r"\centering",
        rf"\caption{{{caption}}}",
        r"\begin{tabular}{" + "l" + "r" * (len(frame.columns) - 1) + "}",
        r"\toprule",
        columns + r" \\",
        r"\midrule",
        *(" & ".join(_cell(v).replace("%", r"\%") for v in row) + r" \\"
          for row in frame.itertuples(False)),
        r"\bottomrule",
        r"\end{tabular}",
        r"\end{table}",
    ]  # fmt: skip
    return "\n".join(lines) + "\n"


def table1_frame(comparison: Comparison) -> pd.DataFrame:
    """Table 1 in the paper's columns: published beside ours."""
    ours = comparison.table1().set_index("targets")
    rows = []
    for entry in comparison.published["table1"]["rows"]:
        n = entry["targets"]
        mine = ours.loc[n] if n in ours.index else pd.Series(dtype=float)

        def get(key: str, mine=mine) -> float:
            value = mine.get(key, float("nan"))
            return float(value) if value is not None else float("nan")

        rows.append(
            {
                "targets": n,
                "mean test (paper)": entry["mean_test"],
                "mean test (ours)": get("mean_test"),
                "mean training (paper)": entry["mean_train"],
                "mean training (ours)": get("mean_train"),
                "test 95% CI (paper)": "{}-{}".format(*entry["test_ci"]),
                "test 95% CI (ours)": _interval(get("test_ci_low"), get("test_ci_high")),
                "training 95% CI (paper)": "{}-{}".format(*entry["train_ci"])
                + (" *" if "flag" in entry else ""),
                "training 95% CI (ours)": _interval(get("train_ci_low"), get("train_ci_high")),
                "t-test p (paper)": entry["p_value"],
                "t-test p (ours)": get("p_value"),
                "completed test (ours)": get("completion_test"),
                "completed training (ours)": get("completion_train"),
                "speed-up % (ours)": get("speedup_percent"),
            }
        )
    return pd.DataFrame(rows)


def _interval(low: float, high: float) -> str:
    return "" if math.isnan(low) else f"{low:.1f}-{high:.1f}"


def build(settings: AnalysisSettings) -> list[Path]:
    """Write every figure, Table 1 and the comparison report; return the files written."""
    figures.set_style()
    out = settings.out_dir
    study = collect(settings.results_root)
    comparison = Comparison(study, published(), settings.n_resamples, settings.seed)
    written = figures.save(figures.block_diagram(), out, "fig1_block_diagram")

    for exp in EXPERIMENTS:
        conditions = study[exp.name]
        panels = []
        for value in exp.values:
            condition = conditions.get(value)
            tasks = condition.tasks(condition.seeds[0]) if condition else None
            label = condition_label(exp, value)
            if condition and condition.profile != "paper":
                label += f" [{condition.profile}]"
            panels.append((label, tasks))
        title = f"{exp.figure}: time to target by {exp.label}"
        written += figures.save(figures.histograms(title, panels), out, exp.name)
        written += figures.save(
            figures.learning_curves(f"{exp.figure}: learning over time", panels,
                                    window=settings.rolling_window),
            out, f"learning_curves_{exp.name}",
        )  # fmt: skip

    table = table1_frame(comparison)
    out.mkdir(parents=True, exist_ok=True)
    table.to_csv(out / "table1.csv", index=False)
    note = "\n\\* printed in the paper as 854.61-853.07: the upper bound is below the mean.\n"
    (out / "table1.md").write_text(
        "# Table 1: time to target [steps], test vs training phase\n\n" + _markdown(table)
        + note
    )  # fmt: skip
    (out / "table1.tex").write_text(
        _booktabs(table, "Time to target [steps]: test vs training phase, paper and ours.")
    )
    written += [out / "table1.csv", out / "table1.md", out / "table1.tex"]

    rows = pd.DataFrame([r.as_dict() for r in comparison.rows()])
    rows.to_csv(out / "comparison.csv", index=False)
    (out / "comparison.md").write_text(_comparison_markdown(rows, study, comparison))
    written += [out / "comparison.csv", out / "comparison.md"]
    return written


def _run_summary(run_dir: Path) -> str:
    cfg = OmegaConf.load(run_dir / "config.yaml")
    return (
        f"{cfg.n_neurons}x{cfg.adaptation.n_ensembles} neurons, lr {cfg.learning_rate:g}, "
        f"{cfg.n_targets} targets, {cfg.task.train_cycles if cfg.task.train_phase else 0} "
        f"cycles, {cfg.task.n_test_tasks} test tasks, load {cfg.load.name}"
    )


def _load_sensitivity_markdown(study, comparison: Comparison) -> str:
    exp = next(e for e in EXPERIMENTS if e.name == "load_sensitivity")
    records = []
    for value in exp.values:
        condition = study[exp.name].get(value)
        if condition is None:
            records.append({"load": value[0], "lr": value[1], "status": "not run yet"})
            continue
        _, c = comparison.stats(exp.name, value, condition.seeds[0])
        records.append(
            {
                "load": value[0],
                "lr": value[1],
                "status": condition.profile,
                "mean training [steps]": c.train.value,
                "mean test [steps]": c.test.value,
                "test 95% CI": _interval(c.test.low, c.test.high),
                "completed training": c.completion_train,
                "completed test": c.completion_test,
            }
        )
    return _markdown(pd.DataFrame(records))


def _comparison_markdown(rows: pd.DataFrame, study, comparison: Comparison) -> str:
    counts = rows.verdict.value_counts().to_dict()
    summary = ", ".join(f"{v}: {counts[v]}" for v in sorted(counts))
    parts = [
        "# Does the paper hold? Published numbers beside ours\n",
        f"{len(rows)} published numbers and claims; {summary}.\n",
        RULES,
        "\n## Numbers\n",
        _markdown(rows),
        "\n## Runs used\n",
    ]
    run_lines = []
    for exp in EXPERIMENTS:
        for value, condition in study[exp.name].items():
            for seed in condition.seeds:
                state = condition.status[seed] if condition.complete[seed] else "partial"
                run_lines.append(
                    f"- {exp.name} / {condition_label(exp, value)} / seed {seed} "
                    f"[{condition.profile}, {state}, {_run_summary(condition.runs[seed])}]: "
                    f"`{condition.runs[seed]}`"
                )
    parts.append("\n".join(run_lines) + "\n" if run_lines else "No runs stored yet.\n")
    parts.append("\n## Load sensitivity (no published numbers: our runs side by side)\n")
    parts.append(_load_sensitivity_markdown(study, comparison))
    parts.append("\n## Choices the runs depend on (REPRODUCTION.md)\n")
    choices = {}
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
