"""variance.md and variance.csv: the variance components of targets against network,
with the rule as committed before its runs (``variance_rule.md``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.common.verdicts import NOT_JUDGED
from neuroarm.studies.variance.measure import (
    NETWORK,
    TARGETS,
    components,
    design_frame,
    paper_half_width,
)

EXPECTED = 10  # runs per design and reading


def _interval(e) -> str:
    return f"{e.value:.0f} [{e.low:.0f}, {e.high:.0f}]"


def table(found, complete: set[str], half: float) -> pd.DataFrame:
    """One row per reading and number; the verdict only for the readings in ``complete``
    (both designs at ``EXPECTED`` runs, :func:`complete_readings`), ``NOT_JUDGED``
    for the others; one new draw's sd against ``half``, the mean half-width of the
    paper's Table 1 test CIs [steps]."""
    return pd.DataFrame(
        [
            {
                "reading": c.reading,
                "number": c.number,
                "runs (network, targets)": f"{c.n_network}, {c.n_targets}",
                "s2 network [steps^2]": _interval(c.network),
                "s2 targets [steps^2]": _interval(c.targets),
                "ratio targets / network": (
                    f"{c.ratio.value:.2f} [{c.ratio.low:.2f}, {c.ratio.high:.2f}]"
                ),
                "targets' share": f"{c.share_targets:.2f}",
                "verdict": c.verdict if c.reading in complete else NOT_JUDGED,
                "sd of a new draw [steps]": f"{c.draw_sd:.0f}",
                "against the paper's mean CI half-width": f"{c.draw_sd / half:.1f} x",
            }
            for c in found
        ]
    )


def implication(found, complete: set[str], half: float) -> str:
    """What the judged components say of the paper's CIs as a target, per reading and
    number: one new draw's sd against ``half`` (the mean half-width of the paper's Table 1
    test CIs [steps]) and the targets' share of its variance."""
    judged = [c for c in found if c.reading in complete]
    if not judged:
        return "No reading is judged yet.\n"
    lines = [
        f"- {c.reading}, {c.number}: one new draw's sd {c.draw_sd:.0f} steps, "
        f"{c.draw_sd / half:.1f} times the half-width ({half:.1f} steps); the targets' "
        f"share {c.share_targets:.2f} ({c.verdict})."
        for c in judged
    ]
    return (
        "The paper's 95% CIs are over the tasks of its one draw of targets and network; "
        "their mean half-width is set beside the spread of a new draw of both:\n\n"
        + "\n".join(lines)
        + "\n\nA published mean lying several of its own half-widths from ours is what "
        "another draw of this method gives; a CI of one run measures that run's target "
        "set, and is a target for a rerun of the same draw only.\n"
    )


def design_counts(frame: pd.DataFrame) -> dict[tuple[str, str], int]:
    """Per reading of ``frame`` (:func:`~neuroarm.studies.variance.measure.design_frame`) and
    design, its finished runs (0 for a design with none)."""
    counts = frame.groupby(["reading", "design"]).size() if not frame.empty else pd.Series()
    readings = sorted(set(frame.reading)) if not frame.empty else []
    return {(r, d): int(counts.get((r, d), 0)) for r in readings for d in (NETWORK, TARGETS)}


def complete_readings(counts: dict[tuple[str, str], int]) -> set[str]:
    """The readings whose two designs both have ``EXPECTED`` runs: the rule judges them."""
    readings = {r for r, _ in counts}
    return {r for r in readings if all(counts[r, d] >= EXPECTED for d in (NETWORK, TARGETS))}


def write(settings: Any, out: Path) -> list[Path]:
    frame = design_frame(settings.results_root)
    found = components(frame)
    counts = design_counts(frame)
    incomplete = [f"{r} / {d}: {n}" for (r, d), n in counts.items() if n < EXPECTED]
    parts = ["# Targets against network: where the seeds' spread comes from\n",
             rule_text("variance", "variance_rule.md")]  # fmt: skip
    if not found:
        parts.append("\nNot run yet.\n")
    else:
        if incomplete:
            listed = "; ".join(incomplete)
            parts.append(f"\nNot complete (runs of {EXPECTED}): {listed}. A reading is judged "
                         "once both its designs are complete.\n")  # fmt: skip
        complete, half = complete_readings(counts), paper_half_width()
        parts += ["\n## Components\n", markdown(table(found, complete, half))]
        parts += ["\n## What this means for the paper's CIs\n",
                  implication(found, complete, half)]  # fmt: skip
    text = "\n".join(parts) + "\n"
    return [
        write_text(out / "variance.md", text),
        write_text(out / "variance.csv", frame.to_csv(index=False)),
    ]
