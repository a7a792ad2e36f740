"""Tables as text: GitHub-flavoured Markdown and LaTeX booktabs, with no extra dependency."""

from __future__ import annotations

import math

import pandas as pd


def cell(value: object) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.4g}"
    return str(value).replace("|", "/")


def markdown(frame: pd.DataFrame) -> str:
    header = "| " + " | ".join(str(c) for c in frame.columns) + " |"
    rule = "|" + "|".join("---" for _ in frame.columns) + "|"
    body = ["| " + " | ".join(cell(v) for v in row) + " |" for row in frame.itertuples(False)]
    return "\n".join([header, rule, *body]) + "\n"


def booktabs(frame: pd.DataFrame, caption: str) -> str:
    columns = " & ".join(str(c).replace("_", r"\_") for c in frame.columns)
    lines = [
        r"\begin{table}[t]",
        r"\centering",
        rf"\caption{{{caption}}}",
        r"\begin{tabular}{" + "l" + "r" * (len(frame.columns) - 1) + "}",
        r"\toprule",
        columns + r" \\",
        r"\midrule",
        *(" & ".join(cell(v).replace("%", r"\%") for v in row) + r" \\"
          for row in frame.itertuples(False)),
        r"\bottomrule",
        r"\end{tabular}",
        r"\end{table}",
    ]  # fmt: skip
    return "\n".join(lines) + "\n"
