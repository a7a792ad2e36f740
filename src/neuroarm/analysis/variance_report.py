"""variance.md and variance.csv: the variance components of targets against network,
with the rule as committed before its runs (``src/neuroarm/data/variance_rule.md``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.analysis.readings import rule_text
from neuroarm.analysis.tables import markdown
from neuroarm.analysis.variance import components, design_frame, paper_half_width
from neuroarm.runs.records import write_text

EXPECTED = 10  # runs per design and reading


def _interval(e) -> str:
    return f"{e.value:.0f} [{e.low:.0f}, {e.high:.0f}]"


def table(found) -> pd.DataFrame:
    half = paper_half_width()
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
                "verdict": c.verdict,
                "sd of a new draw [steps]": f"{c.draw_sd:.0f}",
                "against the paper's mean CI half-width": f"{c.draw_sd / half:.1f} x",
            }
            for c in found
        ]
    )


def write(settings: Any, out: Path) -> list[Path]:
    frame = design_frame(settings.results_root)
    found = components(frame)
    counts = frame.groupby(["reading", "design"]).size() if not frame.empty else pd.Series()
    incomplete = [f"{r} / {d}: {n}" for (r, d), n in counts.items() if n < EXPECTED]
    parts = ["# Targets against network: where the seeds' spread comes from\n",
             rule_text("variance_rule.md")]  # fmt: skip
    if not found:
        parts.append("\nNot run yet.\n")
    else:
        if incomplete:
            parts.append(f"\nNot complete (runs of {EXPECTED}): " + "; ".join(incomplete) + ".\n")
        parts += ["\n## Components\n", markdown(table(found))]
    text = "\n".join(parts) + "\n"
    return [
        write_text(out / "variance.md", text),
        write_text(out / "variance.csv", frame.to_csv(index=False)),
    ]
