"""Generated blocks: every number in README.md and docs/ comes from a generated file.

A block is a region of a Markdown file between

    <!-- block: NAME -->
    ...
    <!-- end block -->

whose text :data:`BLOCKS` ``[NAME]`` computes from generated files only (paper_figures/,
the committed run records, benchmarks/results/). ``make figures`` rewrites every block
(:func:`refresh`); ``tests/test_docs.py`` fails while any block differs from what its
files give (:func:`stale`), so a number in the prose cannot outlive its source.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

from neuroarm.benchmarking import durations
from neuroarm.studies.controllers import blocks as controllers_blocks
from neuroarm.studies.default_reading import blocks as default_reading_blocks
from neuroarm.studies.input_map import blocks as input_map_blocks
from neuroarm.studies.input_scaling import report as input_scaling_report
from neuroarm.studies.learning import blocks as learning_blocks
from neuroarm.studies.paper import blocks as paper_blocks
from neuroarm.studies.paper import plain_words
from neuroarm.studies.prediction import blocks as prediction_blocks
from neuroarm.studies.readings import blocks as readings_blocks
from neuroarm.studies.target_sets import blocks as follow_on_blocks
from neuroarm.studies.variance import blocks as variance_blocks

ROOT = Path(__file__).resolve().parents[3]
PATTERN = re.compile(r"(<!-- block: (?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- end block -->)", re.S)


BLOCKS: dict[str, Callable[[Path], str]] = {
    "answer": paper_blocks.answer,
    "claims": paper_blocks.claims,
    "plain-words": plain_words.plain_words,
    "verdicts": paper_blocks.verdicts,
    "input-map": input_map_blocks.input_map,
    "input-scaling": input_scaling_report.block,
    "learning": learning_blocks.learning,
    "default-run": paper_blocks.default_run,
    "durations": durations.block,
    "follow-on": follow_on_blocks.follow_on,
    "holdout": readings_blocks.holdout,
    "default-reading": default_reading_blocks.default_reading,
    "prediction": prediction_blocks.prediction,
    "variance": variance_blocks.variance,
    "controllers": controllers_blocks.controllers,
}


def rendered(text: str, root: Path = ROOT) -> str:
    """``text`` with every block's body computed anew."""

    def body(match: re.Match) -> str:
        name = match["name"]
        if name not in BLOCKS:
            raise KeyError(f"unknown generated block {name!r}; known: {sorted(BLOCKS)}")
        return match[1] + BLOCKS[name](root) + match[4]

    return PATTERN.sub(body, text)


def stale(path: Path, root: Path = ROOT) -> list[str]:
    """The names of the blocks of ``path`` whose text is not what their files give."""
    text = path.read_text()
    fresh = rendered(text, root)
    old = {m["name"]: m["body"] for m in PATTERN.finditer(text)}
    new = {m["name"]: m["body"] for m in PATTERN.finditer(fresh)}
    return [name for name in old if old[name] != new[name]]


def documents(root: Path = ROOT) -> list[Path]:
    """README.md and every Markdown page of docs/."""
    return [root / "README.md", *sorted((root / "docs").rglob("*.md"))]


def refresh(root: Path = ROOT) -> list[Path]:
    """Rewrite every block of every document; return the files that changed."""
    changed = []
    for path in documents(root):
        text = path.read_text()
        fresh = rendered(text, root)
        if fresh != text:
            path.write_text(fresh)
            changed.append(path)
    return changed
