"""How Hydra launches runs: whether a run is part of a sweep, and a sweep's pre-flight."""

from __future__ import annotations

import collections
import itertools
import os
import sys
from collections.abc import Iterator
from typing import Any

from hydra import compose
from hydra.core.hydra_config import HydraConfig
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from hydra.errors import HydraException
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException

from neuroarm.cli import EXIT_INVALID_CONFIG, PREFIX, describe, exit_on_config_error, plan_sweep
from neuroarm.config.arm_checks import checked_arm
from neuroarm.recording.progress import SWEEP_SIZE
from neuroarm.recording.runner import FINISHED, REUSED, TO_RUN, planned
from neuroarm.recording.size import refuse_huge


def multirun() -> bool:
    """One of several runs of a sweep (``-m``)?"""
    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def task_overrides() -> list[str]:
    """The command line's overrides of this job (empty outside Hydra)."""
    return list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []


class CheckSweep(Callback):
    """Before a sweep launches anything, check every run of it (Hydra callback).

    Hydra itself composes each job only as its batch is launched, and our rules run
    inside each job, so a bad value in the last point of a sweep would show only after
    the others ran. This callback expands the sweep as Hydra's basic sweeper does
    (``hydra.sweeper.params`` then the command line), composes every point and checks
    it with :func:`neuroarm.config.arm_checks.checked_arm`. The first broken rule ends the sweep
    with one line and exit status 2 (by ``SystemExit``: Hydra turns exceptions raised in
    callbacks into warnings). Sweepers other than the basic one are left to their jobs'
    own checks. It also tells the jobs the sweep's size, so each run's lines say its
    place in it (``run (3 of 8) ...``).
    """

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        if not str(config.hydra.sweeper.get("_target_", "")).endswith("BasicSweeper"):
            return
        params = [f"{key}={value}" for key, value in (config.hydra.sweeper.params or {}).items()]
        arguments = [*params, *config.hydra.overrides.task]
        parsed = OverridesParser.create().parse_overrides(arguments)
        plans: collections.Counter[str] = collections.Counter()
        points = list(sweep_points(parsed))
        with exit_on_config_error():
            for overrides in points:
                cfg = _composed(config.hydra.job.config_name, overrides)
                checked_arm(cfg)
                refuse_huge(cfg)
                plans[planned(cfg)] += 1
        plan_sweep(points)
        os.environ[SWEEP_SIZE] = str(len(points))  # each job's "run (k of n)" line
        print(
            f"neuroarm: {plans.total()} runs in this sweep: {plans[FINISHED]} finished "
            f"(skipped), {plans[REUSED]} reuse another experiment's finished run of the same "
            f"config, {plans[TO_RUN]} to run",
            flush=True,
        )


def _composed(config_name: str, overrides: list[str]) -> DictConfig:
    """One point of the sweep; a composition error is one line and exit status 2 (Hydra
    would turn it into a many-line warning about the callback)."""
    try:
        return compose(config_name, overrides=overrides)
    except (HydraException, OmegaConfBaseException) as error:
        line = describe(error)
        if line is None:
            raise
        print(PREFIX + line, file=sys.stderr)
        sys.exit(EXIT_INVALID_CONFIG)


def sweep_points(overrides: list[Override]) -> Iterator[list[str]]:
    """Every point of a sweep, as the basic sweeper expands it: the Cartesian product of
    each key's values, in order; a key given twice (a sweep param, then the command line)
    keeps its first place and its last values (public override API only)."""
    choices: dict[str, list[str]] = {}
    for override in overrides:
        key = override.get_key_element()
        if override.is_sweep_override():
            choices[key] = [f"{key}={value}" for value in override.sweep_string_iterator()]
        else:
            choices[key] = [f"{key}={override.get_value_element_as_str()}"]
    for point in itertools.product(*choices.values()):
        yield list(point)
