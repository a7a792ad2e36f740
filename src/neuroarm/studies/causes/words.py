"""How the causes study names a cause: each hypothesis by its name (``causes_rule.md``),
the heads of the comparison's cause cells (:func:`~neuroarm.studies.causes.claims.cause_cell`),
and a cell in a few words for a figure."""

from __future__ import annotations

import re

NONE_EXPLAINS = "no tested cause explains it"
NONE_TESTED = "none tested"
WAITING = "causes study not finished"
REFERENCE_REPRODUCES = "reproduced under the reference region"
EXPLAINED = re.compile(r"^explained by ([^.;]+)")  # a cell's head: the causes that explain it
CAUSE_NAMES = {"H1": "distance", "H2": "input scaling", "H3": "dwell", "H4": "ensemble size",
               "H5": "learning rate", "side test": "PES side test"}  # fmt: skip


def short_cause(cell: str) -> str:
    """A cause cell in a few words, as a figure shows it: the causes that explain the row,
    by name; ``no tested cause``; ``none tested``; ``cause: not yet`` (the study
    unfinished); or "" (a reproduced row). Where the row reproduces under the reference
    region, it says so."""
    head = str(cell or "").split(". ")[0].rstrip(".")
    if not head:
        return ""
    if head.startswith(WAITING):
        return "cause: not yet"
    found = EXPLAINED.match(head)
    if found:
        named = [CAUSE_NAMES.get(c.strip(), c.strip()) for c in found[1].split(",")]
        words = "explained by " + ", ".join(named)
    elif head.startswith(NONE_EXPLAINS):
        words = "no tested cause"
    else:
        words = head
    if REFERENCE_REPRODUCES in head:
        words += "; reproduced in the reference region"
    return words
