"""What ``make figures`` is asked to write, and how: :class:`AnalysisSettings`, the typed
schema of ``conf/analysis.yaml``.

The schema is registered in Hydra's ConfigStore as ``analysis_schema``, which
``conf/analysis.yaml`` names first in its defaults list, so Hydra type-checks every value
and refuses an unknown key while it composes. The schema holds types only; every value,
with its comment, is in the YAML. :meth:`AnalysisSettings.from_config` turns the composed
config into the object (OmegaConf builds it); what a type cannot say (ranges, known
outputs) its ``__post_init__`` checks, before any report is written.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, OmegaConf

from neuroarm.studies.common.energy import EnergyConstants

SCHEMA_NAME = "analysis_schema"

# every study with outputs, in the order make figures writes them (studies.registry)
OUTPUTS = (
    "paper",
    "readings",
    "controllers",
    "precision",
    "learning",
    "input_map",
    "input_scaling",
    "variance",
    "default_reading",
    "pretraining",
    "target_sets",
    "distance",
    "pes_scaling",
    "causes",
)


# what a type cannot say: key -> (the check, what is allowed), for __post_init__ and the
# configuration reference
RULES: dict[str, tuple[Callable[[Any], bool], str]] = {
    "n_resamples": (lambda value: value >= 100, "an integer >= 100"),
    "rolling_window": (lambda value: value >= 1, "an integer >= 1"),
    "margin": (lambda value: 0 < value < 1, "a fraction in (0, 1)"),
    "outputs": (lambda value: set(value) <= set(OUTPUTS), f"a subset of {list(OUTPUTS)}"),
    "jobs": (lambda value: value >= 1, "an integer >= 1"),
}


@dataclass
class ReadingsSettings:
    """The readings study (``readings_rule.md``): where its records are (None: not
    written), the claims its rule fits, and the hold-out's Table 1 target counts."""

    results_root: Path | None = MISSING
    fit: tuple[str, ...] = MISSING
    holdout_targets: tuple[int, ...] = MISSING


@dataclass
class ControllersSettings:
    """The controller comparison: where the runs of ``+experiment=controllers`` are
    (None: not written)."""

    results_root: Path | None = MISSING


@dataclass
class AnalysisSettings:
    """``conf/analysis.yaml``, key for key (each key's meaning is its comment there)."""

    results_root: Path = MISSING
    out_dir: Path = MISSING
    n_resamples: int = MISSING
    seed: int = MISSING
    rolling_window: int = MISSING
    margin: float = MISSING
    outputs: tuple[str, ...] = MISSING
    replace_with_empty: bool = MISSING
    skip_damaged: bool = MISSING
    jobs: int = MISSING
    only_stale: bool = MISSING
    # reading key -> reading name; the first writes out_dir itself, each other
    # out_dir/reading_<key>/; empty counts every run
    paper_readings: dict[str, str] = MISSING
    readings: ReadingsSettings = MISSING
    controllers: ControllersSettings = MISSING
    energy: EnergyConstants = MISSING

    @classmethod
    def from_config(cls, cfg: Any) -> AnalysisSettings:
        """The settings of a composed ``conf/analysis.yaml``; a value out of range, or a
        key the schema does not declare, is a ValueError naming its key."""
        added = added_keys(cfg, cls)
        if added:
            raise ValueError(
                f"{added[0]} is not a key of the analysis config (a + override adds a key "
                "past the schema; conf/analysis.yaml lists the keys)"
            )
        return OmegaConf.to_object(cfg)

    def __post_init__(self) -> None:
        for key, (allowed, words) in RULES.items():
            value = getattr(self, key)
            if not allowed(value):
                shown = list(value) if isinstance(value, list | tuple) else value
                raise ValueError(f"{key}={shown} is not allowed: {words}")
        # OmegaConf builds the sequences as lists; the settings hold them as tuples
        self.outputs = tuple(self.outputs)
        self.readings.fit = tuple(self.readings.fit)
        self.readings.holdout_targets = tuple(self.readings.holdout_targets)


def added_keys(node: Any, schema: type, prefix: str = "") -> list[str]:
    """The keys of a composed ``node`` that the dataclass ``schema`` does not declare,
    dotted, nested schemas opened. Hydra's ``+key=value`` adds such a key past a
    structured config, and OmegaConf would carry it into the object unread."""
    hints = typing.get_type_hints(schema)
    declared = [field.name for field in dataclasses.fields(schema)]
    found = [f"{prefix}{key}" for key in node if key not in declared]
    for name in declared:
        if name in node and dataclasses.is_dataclass(hints[name]):
            found += added_keys(node[name], hints[name], f"{prefix}{name}.")
    return found


def register() -> None:
    """Store the schema in Hydra's ConfigStore (idempotent)."""
    ConfigStore.instance().store(name=SCHEMA_NAME, node=AnalysisSettings)


# conf/analysis.yaml starts from this schema: importing this module (make_figures and the
# tests do) makes it available to Hydra
register()


def reading_folders(root: Path) -> dict[str, str]:
    """Which paper_figures folder holds each paper reading's comparison, from
    conf/analysis.yaml's ``paper_readings``: the first writes paper_figures/ itself, each
    other ``reading_<key>/`` (as :mod:`neuroarm.studies.paper.outputs` writes them)."""
    keys = list(OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings)
    return {key: "" if i == 0 else f"reading_{key}" for i, key in enumerate(keys)}
