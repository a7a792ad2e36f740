"""The tables ``benchmarks/`` writes, read back: a results file's header and its tables.

A results file (``benchmarks/results/<name>[.<host>].md``, written by the scripts'
``Recorder``) is a header of ``- key: value`` lines, then pipe tables, each under a caption
(a ``### `` heading or a plain line). :func:`parse` reads one; :func:`load` the files of
one machine that the speed targets (:mod:`neuroarm.benchmarking.targets`) are judged from.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

SOURCES = ("step_time", "roofline", "kernel_passes", "rare_pass", "loop_profile",
           "loop_profile_32", "grid_time", "grid_time_32", "grid_e2e", "grid_e2e_32",
           "busy_machine", "busy_machine_long")  # fmt: skip
LOAD = "other processes' CPU use while measuring"  # results.Recorder's header field


@dataclass
class Result:
    """One results file: its header fields and its tables, keyed by caption."""

    header: dict[str, str]
    tables: dict[str, list[dict[str, str]]]
    lines: list[str]  # its plain lines (captions and sentences)

    def caption(self, caption_start: str) -> str:
        """The whole caption of the first table whose caption starts with ``caption_start``."""
        for caption in self.tables:
            if caption.startswith(caption_start):
                return caption
        raise KeyError(f"no table captioned {caption_start!r}")

    def table(self, caption_start: str) -> list[dict[str, str]]:
        """The rows of the first table whose caption starts with ``caption_start``."""
        return self.tables[self.caption(caption_start)]


def number(cell: str) -> float:
    """The leading number of a cell: ``"0.327 (0.69x)"`` -> 0.327, ``"9.8x"`` -> 9.8."""
    found = re.match(r"\s*(-?\d+(?:\.\d+)?(?:e-?\d+)?)", cell)
    if found is None:
        raise ValueError(f"no number in the cell {cell!r}")
    return float(found.group(1))


def grouped(columns: list[str]) -> list[str]:
    """Column names with their group: after ``"network: nengo"``, ``"fused"`` is
    ``"network: fused"`` (step_time's and kernel_passes' tables repeat names per group)."""
    named, group = [], ""
    for column in columns:
        if ": " in column:
            group = column.partition(": ")[0]
            named.append(column)
        else:
            named.append(f"{group}: {column}" if group else column)
    return named


def parse(text: str) -> Result:
    """A results file's header (``- key: value`` lines) and its pipe tables, each under
    the last caption line before it (a ``### `` heading or a plain line)."""
    header: dict[str, str] = {}
    tables: dict[str, list[dict[str, str]]] = {}
    caption, columns, lines = "", None, []
    for line in text.splitlines():
        if line.startswith("|"):
            cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
            if columns is None:
                columns, tables[caption] = grouped(cells), []
            elif not all(set(cell) <= {"-"} for cell in cells):
                tables[caption].append(dict(zip(columns, cells, strict=True)))
            continue
        columns = None
        if line.startswith("- ") and not tables:
            key, _, value = line[2:].partition(": ")
            header[key] = value
        elif line.strip():
            caption = line.removeprefix("### ").strip()
            lines.append(caption)
    return Result(header, tables, lines)


def load(results: Path, host: str | None) -> dict[str, Result]:
    """The source files of one machine; a missing one is left out (its targets say so)."""
    found = {}
    for name in SOURCES:
        path = results / (f"{name}.{host}.md" if host else f"{name}.md")
        if path.exists():
            found[name] = parse(path.read_text())
    return found
