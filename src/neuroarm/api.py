"""Running the project from Python, without the Hydra command line.

:func:`compose` gives the config ``reproduce/run.py`` would run for the same overrides;
:func:`run` composes and runs it (checked first, resumed or skipped as on the command
line) and returns the run directory, whose record :func:`neuroarm.runs.records.load_tasks`
reads::

    from neuroarm.api import run
    run_dir = run("n_neurons=200", "task.train_cycles=2", "task.n_test_tasks=20",
                  results_root="results")
"""

from __future__ import annotations

from pathlib import Path

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from omegaconf import DictConfig

from neuroarm.config import digest, schema  # noqa: F401  (the schemas, the run_name resolvers)
from neuroarm.runs import runner

CONF = Path(__file__).resolve().parents[2] / "conf"


def compose(*overrides: str, results_root: str | Path = "results") -> DictConfig:
    """The run config for ``overrides`` (Hydra's override syntax, e.g. ``"seed=3"``,
    ``"+experiment=smoke"``), writing under ``results_root``."""
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return hydra_compose("config", overrides=[*overrides, f"results_root={results_root}"])


def run(*overrides: str, results_root: str | Path = "results") -> Path:
    """Compose and run one config; return its run directory (a finished record of the
    same config is returned as it is, an unfinished one continued)."""
    return runner.run(compose(*overrides, results_root=results_root))
