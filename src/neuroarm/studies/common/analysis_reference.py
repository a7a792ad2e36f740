"""The analysis part of the configuration reference, generated: every key of
``conf/analysis.yaml`` (what ``make figures`` reads), from the one source each comes from.

- the keys and their types: the schema, :class:`~neuroarm.studies.common.settings.AnalysisSettings`;
- the defaults: ``conf/analysis.yaml`` composed as ``analysis/make_figures.py`` composes it;
- what is allowed: :data:`~neuroarm.studies.common.settings.RULES` and the energy
  constants' :data:`~neuroarm.studies.common.energy.ALLOWED`;
- what it means: the comment beside the key in ``conf/analysis.yaml``.

The docs' ``reference/configuration.md`` shows it (its mkdocs hook calls
:func:`analysis_reference_markdown`).
"""

from __future__ import annotations

import dataclasses
import typing

from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from neuroarm.config.compose import CONF
from neuroarm.config.reference import file_comments, shown
from neuroarm.studies.common import energy
from neuroarm.studies.common.settings import RULES, AnalysisSettings


def _keys(cls: type, prefix: str = "") -> list[tuple[str, str]]:
    """(dotted key, type) of every leaf of a schema dataclass, nested ones opened."""
    hints, rows = typing.get_type_hints(cls), []
    for field in dataclasses.fields(cls):
        kind = hints[field.name]
        if dataclasses.is_dataclass(kind):
            rows += _keys(kind, f"{prefix}{field.name}.")
        else:
            name = getattr(kind, "__name__", None) if typing.get_args(kind) == () else None
            rows.append((prefix + field.name, name or str(kind).replace("pathlib.", "")))
    return rows


def _allowed(key: str) -> str:
    if key.startswith("energy."):
        return energy.ALLOWED
    return RULES[key][1] if key in RULES else ""


def analysis_reference_markdown() -> str:
    """One table row per key of ``conf/analysis.yaml``."""
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("analysis")
    notes = file_comments(CONF / "analysis.yaml")
    lines = ["| key | type | default | allowed | meaning |", "|---|---|---|---|---|"]
    for key, kind in _keys(AnalysisSettings):
        value = OmegaConf.select(cfg, key)
        meaning = notes.get(key, "").replace("|", "\\|")
        kind = kind.replace("|", "or")
        lines.append(f"| `{key}` | {kind} | {shown(value)} | {_allowed(key)} | {meaning} |")
    return "\n".join(lines) + "\n"
