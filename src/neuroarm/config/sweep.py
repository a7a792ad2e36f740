"""How Hydra launches runs: whether a run is part of a sweep, and a sweep's pre-flight."""

from __future__ import annotations

from typing import Any

from hydra import compose
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.hydra_config import HydraConfig
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig

from neuroarm.cli import exit_on_config_error
from neuroarm.config.validation import checked_arm


def multirun() -> bool:
    """One of several runs of a sweep (``-m``)?"""
    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


class CheckSweep(Callback):
    """Before a sweep launches anything, check every run of it (Hydra callback).

    Hydra itself composes each job only as its batch is launched, and our rules run
    inside each job, so a bad value in the last point of a sweep would show only after
    the others ran. This callback expands the sweep as Hydra's basic sweeper does
    (``hydra.sweeper.params`` then the command line), composes every point and checks
    it with :func:`neuroarm.config.validation.checked_arm`. The first broken rule ends the sweep
    with one line and exit status 2 (by ``SystemExit``: Hydra turns exceptions raised in
    callbacks into warnings). Sweepers other than the basic one are left to their jobs'
    own checks.
    """

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        if not str(config.hydra.sweeper.get("_target_", "")).endswith("BasicSweeper"):
            return
        params = [f"{key}={value}" for key, value in (config.hydra.sweeper.params or {}).items()]
        arguments = [*params, *config.hydra.overrides.task]
        parsed = OverridesParser.create().parse_overrides(arguments)
        with exit_on_config_error():
            for batch in BasicSweeper.split_arguments(parsed, None):
                for overrides in batch:
                    checked_arm(compose(config.hydra.job.config_name, overrides=list(overrides)))
