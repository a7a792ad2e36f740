"""pes_scaling.md|csv|png: the PES-scaling side test (``pes_scaling_rule.md``) and its
comparison on the same code (``pes_scaling_same_code_rule.md``), with both checks and the
judgement under each PES rule (:mod:`neuroarm.studies.pes_scaling.measure`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.drawn import drawn
from neuroarm.studies.common.stats import TInterval, mean_sd, t_interval
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.pes_scaling import measure as m
from neuroarm.viz import figures


def interval_text(interval: TInterval) -> str:
    if not interval.has_interval:
        return f"{interval.mean:.2f} ({interval.n} seed)" if interval.n else "no seeds"
    return f"{interval.mean:.2f} [{interval.low:.2f}, {interval.high:.2f}] ({interval.n} seeds)"


def judgement_frame(judged: list[m.Judged], checks: dict[str, str]) -> pd.DataFrame:
    """One row per PES rule: its deficit interval and verdict, the side test's verdict
    under each check (void where the check failed)."""
    rows = []
    for j in judged:
        row = {
            "PES rule": j.rule,
            "step": m.PES_RULES[j.rule],
            "deficit 2500 vs 5000 [%], mean [95% t CI]": interval_text(j.interval),
            "verdict": j.verdict,
        }
        if j.rule == m.SIDE:
            for rule_file, outcome in checks.items():
                row[f"as {rule_file} says"] = (
                    j.verdict if outcome == m.EQUAL else m.VOID if outcome == m.VOID else outcome
                )
        rows.append(row)
    return pd.DataFrame(rows)


def per_seed_frame(numbers: pd.DataFrame) -> pd.DataFrame:
    """Per rule and size: the seeds' mean ± sd of each number, and the finished seeds."""
    budget = f"reached in {m.BUDGET_STEPS} steps"
    rows = []
    order = numbers.assign(rank=numbers.rule.map({r: i for i, r in enumerate(m.PES_RULES)}))
    order = order.sort_values(["rank", "n_neurons"], kind="stable")
    for (rule, size), group in order.groupby(["rule", "n_neurons"], sort=False):
        rows.append(
            {
                "PES rule": rule,
                "neurons": int(size),
                "seeds": len(group),
                "diverged": int((group.status != "complete").sum()),
                "tasks reached [%]": spread(100 * group.completion, 2),
                "test mean [steps]": spread(group.test_mean, 1),
                "training mean [steps]": spread(group.train_mean, 1),
                budget: spread(group[budget], 1),
            }
        )
    return pd.DataFrame(rows)


def deficit_frame(numbers: pd.DataFrame) -> pd.DataFrame:
    """Per rule and seed: the deficits of 2500 against 5000 and of 5000 against 10000."""
    small = m.deficits(numbers, 2500, 5000).rename(columns={"deficit": "2500 vs 5000 [%]"})
    large = m.deficits(numbers, 5000, 10000).rename(columns={"deficit": "5000 vs 10000 [%]"})
    return small.merge(large, on=["rule", "seed"], how="outer").sort_values(["rule", "seed"])


def figure(deficits: pd.DataFrame) -> plt.Figure:
    """Each seed's deficit of 2500 against 5000 neurons per PES rule, with the seeds'
    mean and 95% t interval, and the paper's 10-15% as a band."""
    fig, ax = plt.subplots(figsize=(6.5, 3.2))
    rules = list(m.PES_RULES)
    ax.axhspan(*m.PAPER_DEFICIT, color="tab:red", alpha=0.15, label="the paper's 10-15%")
    ax.axhline(0.0, color="black", lw=0.8)
    for x, rule in enumerate(rules):
        values = deficits.loc[deficits.rule == rule, "2500 vs 5000 [%]"].dropna()
        ax.scatter(np.full(len(values), x), values, s=14, color="tab:blue", alpha=0.7)
        interval = t_interval(values)
        if interval.has_interval:
            error = [[interval.mean - interval.low], [interval.high - interval.mean]]
            ax.errorbar(x + 0.15, interval.mean, yerr=error, fmt="o", color="black", capsize=4)
    ax.set_xticks(range(len(rules)), [figures.wrapped(r, 18) for r in rules])
    ax.set_xlim(-0.5, len(rules) - 0.5)
    ax.set_ylabel("fewer tasks reached, 2500 vs 5000 [%]")
    ax.set_title(figures.wrapped("Fig 2's deficit per seed under each PES rule "
                                 "(black: mean, 95% t interval)", 70))  # fmt: skip
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    return fig


INTRO = [
    "# The PES-scaling side test (`pes_scaling_rule.md`, `pes_scaling_same_code_rule.md`)",
    "",
    "nengo's PES steps a decoder by -lr dt / n · error · activity, so the decoded output "
    "learns at a speed that does not depend on the ensemble's size n. The side test builds "
    "PES with lr · n / 5000 (`adaptation.pes_reference_neurons=5000`), a rule not divided "
    "by n: a hypothesis test, never the paper's method. Default reading, 3 targets, "
    "lr 5e-5, paper scale, seeds 0-9. Deficit = 100 (c_large - c_small) / c_large, c the "
    "fraction of all tasks reached; a diverged run leaves the deficits and is counted.",
    "",
]


def answer(judged: list[m.Judged], checks: dict[str, str]) -> str:
    """The side test's answer in one sentence, as the rule that stands gives it."""
    side = next(j for j in judged if j.rule == m.SIDE)
    stands = checks["pes_scaling_same_code_rule.md"]
    if stands != m.EQUAL:
        return f"Not answered yet: the same-code check is {stands}."
    return (
        f"**Answer**: with PES not divided by the ensemble's size, 2500 neurons complete "
        f"{side.interval.mean:.2f}% fewer tasks than 5000 "
        f"(95% t interval {side.interval.low:.2f} to {side.interval.high:.2f}, "
        f"{side.interval.n} seeds): **{side.verdict}** (the paper: 10-15%). The option "
        "equals nengo's rule task for task at 5000 neurons on all seeds; "
        "`pes_scaling_rule.md`'s own check, against records of another machine and code, "
        "is void."
    )


def spread(values: pd.Series, digits: int) -> str:
    """The seeds' mean ± sd, or the one seed's value."""
    return mean_sd(values, digits) if len(values) > 1 else f"{values.iloc[0]:.{digits}f} (1 seed)"


def check_lines(name: str, against: str, problems: dict[int, list[str] | None]) -> list[str]:
    outcome = m.check_outcome(problems)
    lines = [f"- **{name}** (the side test's 5000-neuron runs against {against}): {outcome}."]
    lines += [f"  - seed {seed}: {'; '.join(found)}" for seed, found in problems.items() if found]
    missing = [str(seed) for seed, found in problems.items() if found is None]
    if missing:
        lines.append(
            f"  - not yet compared (no record to compare with): seeds {', '.join(missing)}"
        )
    return lines


def write(settings: Any, out: Path) -> list[Path]:
    """pes_scaling.md, .csv and .png from the records under ``settings.results_root``."""
    reading = next(iter(settings.paper_readings.values()))
    runs = m.side_test_runs(settings.results_root, reading) + m.fig2_runs(
        settings.results_root, reading
    )
    if not any(run.rule == m.SIDE for run in runs):
        lines = [*INTRO, "Not run yet: no record of the side test is stored."]
        return [write_text(out / "pes_scaling.md", "\n".join(lines) + "\n")]
    numbers = m.numbers(runs)
    own = m.equality_problems(runs, m.FIG2)
    same_code = m.equality_problems(runs, m.SAME_CODE)
    checks = {"pes_scaling_rule.md": m.check_outcome(own),
              "pes_scaling_same_code_rule.md": m.check_outcome(same_code)}  # fmt: skip
    judged = m.judge(numbers)
    deficits = deficit_frame(numbers)
    lines = [
        *INTRO,
        f"Reading: {reading}.",
        "",
        "## Checks: at 5000 neurons the option must change nothing",
        "",
        *check_lines("pes_scaling_rule.md", "Fig 2's records", own),
        *check_lines("pes_scaling_same_code_rule.md", "nengo's rule on the same code", same_code),
        "",
        "## Judgement: the deficit of 2500 against 5000 neurons",
        "",
        answer(judged, checks),
        "",
        "`supports the hypothesis`: the interval lies above 0 and overlaps 10-15; "
        "`direction only`: above 0, missing 10-15; `does not support it`: the interval "
        "contains 0 or lies below it.",
        "",
        markdown(judgement_frame(judged, checks)),
        "## Per rule and size (the seeds' mean ± sd)",
        "",
        markdown(per_seed_frame(numbers)),
        "## Per seed",
        "",
        markdown(deficits.round(3)),
    ]
    return [
        write_text(out / "pes_scaling.md", "\n".join(lines) + "\n"),
        write_text(out / "pes_scaling.csv", numbers.to_csv(index=False)),
        *drawn(out, "pes_scaling", figure, deficits, formats=("png",)),
    ]
