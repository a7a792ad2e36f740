"""A study's rule file, read as committed before the runs it judges."""

from __future__ import annotations

from importlib import resources


def rule_text(name: str = "readings_rule.md") -> str:
    """The rule file ``name`` of ``neuroarm/data/`` (by default the readings study's
    selection rule), as committed before the runs it judges."""
    return resources.files("neuroarm.data").joinpath(name).read_text()
