"""What ``make figures`` is asked to write, and how: :class:`AnalysisSettings`, built from
``conf/analysis.yaml`` by ``analysis/make_figures.py``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from neuroarm.studies.common.verdicts import DEFAULT_MARGIN
from neuroarm.studies.controllers.energy import EnergyConstants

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
)


@dataclass(frozen=True)
class AnalysisSettings:
    results_root: Path
    out_dir: Path
    n_resamples: int = 9999
    seed: int = 0
    rolling_window: int = 20
    margin: float = DEFAULT_MARGIN
    readings_root: Path | None = None
    readings_fit: tuple[str, ...] = ()
    readings_holdout_targets: tuple[int, ...] = (5, 9)
    outputs: tuple[str, ...] = ("paper", "readings")
    replace_with_empty: bool = False
    controllers_root: Path | None = None
    energy: EnergyConstants | None = None
    # (key, reading name) of each reading the paper's outputs are made for: the first
    # writes out_dir itself, each other out_dir/reading_<key>/; () counts every run
    paper_readings: tuple[tuple[str, str], ...] = ()

    @classmethod
    def from_config(cls, cfg: Any) -> AnalysisSettings:
        """The settings of a composed ``conf/analysis.yaml`` (each of its keys but
        ``skip_damaged``, which the entry point reads, and Hydra's own)."""
        return cls(
            results_root=Path(cfg.results_root),
            out_dir=Path(cfg.out_dir),
            n_resamples=cfg.n_resamples,
            seed=cfg.seed,
            rolling_window=cfg.rolling_window,
            margin=cfg.margin,
            readings_root=Path(cfg.readings.results_root),
            readings_fit=tuple(cfg.readings.fit),
            readings_holdout_targets=tuple(cfg.readings.holdout_targets),
            outputs=tuple(cfg.outputs),
            replace_with_empty=cfg.replace_with_empty,
            controllers_root=Path(cfg.controllers.results_root),
            energy=EnergyConstants(**cfg.energy),
            paper_readings=tuple(cfg.paper_readings.items()),
        )

    def __post_init__(self) -> None:
        if self.n_resamples < 100:
            raise ValueError(f"n_resamples={self.n_resamples} is not allowed: an integer >= 100")
        if self.rolling_window < 1:
            raise ValueError(f"rolling_window={self.rolling_window} is not allowed: >= 1")
        if not 0 < self.margin < 1:
            raise ValueError(f"margin={self.margin} is not allowed: a fraction in (0, 1)")
        if not set(self.outputs) <= set(OUTPUTS):
            raise ValueError(f"outputs={list(self.outputs)} is not allowed: a subset of {OUTPUTS}")


def reading_folders(root: Path) -> dict[str, str]:
    """Which paper_figures folder holds each paper reading's comparison, from
    conf/analysis.yaml's ``paper_readings``: the first writes paper_figures/ itself, each
    other ``reading_<key>/`` (as :mod:`neuroarm.studies.paper.outputs` writes them)."""
    keys = list(OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings)
    return {key: "" if i == 0 else f"reading_{key}" for i, key in enumerate(keys)}
