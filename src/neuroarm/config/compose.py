"""A run config from Hydra overrides, composed from ``conf/`` as ``reproduce/run.py``
composes it.

``conf/`` is found inside the package: ``src/neuroarm/conf`` links to the checkout's
top-level ``conf/``, and a built wheel carries its files as package data
(``pyproject.toml``), so an installed neuroarm composes the same configs.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import DictConfig

from neuroarm.config import digest, schema  # noqa: F401  (the schemas, the run_name resolvers)

CONF = Path(str(resources.files("neuroarm") / "conf")).resolve()


def compose(*overrides: str, results_root: str | Path = "results") -> DictConfig:
    """The run config for ``overrides`` (Hydra's override syntax, e.g. ``"seed=3"``,
    ``"+experiment=smoke"``), writing under ``results_root``; also from inside a running
    Hydra app (``make figures``), whose own state is left as it was."""
    with _beside_a_running_app(), initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return hydra_compose("config", overrides=[*overrides, f"results_root={results_root}"])


@contextmanager
def _beside_a_running_app() -> Iterator[None]:
    """Hydra's compose API refuses to start while an app has set its global state; the
    running app's is set aside for the block and put back after it."""
    running = GlobalHydra.instance().hydra if GlobalHydra.instance().is_initialized() else None
    if running is not None:
        GlobalHydra.instance().clear()
    try:
        yield
    finally:
        if running is not None:
            GlobalHydra.instance().clear()
            GlobalHydra.instance().initialize(running)
