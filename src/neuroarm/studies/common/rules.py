"""A study's rule file, read as committed before the runs it judges.

Each study keeps its rules in its own folder, ``src/neuroarm/studies/<study>/``, beside
the code that applies them, under the name its rule texts cite each other by (e.g.
``readings_holdout_rule.md``)."""

from __future__ import annotations

from importlib import resources


def rule_text(study: str, name: str) -> str:
    """The rule file ``name`` of the study ``study`` (its folder under
    ``neuroarm/studies/``), as committed before the runs it judges."""
    return resources.files(f"neuroarm.studies.{study}").joinpath(name).read_text()
