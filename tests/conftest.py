"""Shared fixtures: composing the project's Hydra configs the way reproduce/run.py does."""

from collections.abc import Callable
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf

import neuroarm.config.digest
import neuroarm.config.schema  # noqa: F401  (registers the schemas with Hydra)
from neuroarm.studies.common.settings import AnalysisSettings

ROOT = Path(__file__).resolve().parents[1]
CONF_DIR = ROOT / "conf"

# A closed loop that finishes in about a second: few neurons, few short tasks.
TINY = [
    "n_neurons=50",
    "adaptation.n_ensembles=2",
    "task.train_cycles=1",
    "task.n_test_tasks=2",
    "task.max_steps=300",
]


@pytest.fixture
def compose_config() -> Callable[..., DictConfig]:
    def _compose(*overrides: str, return_hydra_config: bool = False) -> DictConfig:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(
                "config", overrides=list(overrides), return_hydra_config=return_hydra_config
            )

    return _compose


@pytest.fixture
def sweep_overrides(compose_config) -> Callable[..., list[list[str]]]:
    """Every point of ``reproduce/run.py -m <arguments>`` as Hydra's basic sweeper expands
    it, each a list of overrides: the experiment's own sweep params first, then the
    command line."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    from neuroarm.sweep import sweep_points

    def _points(*arguments: str) -> list[list[str]]:
        experiment = next(a for a in arguments if a.startswith("+experiment="))
        hydra = compose_config(experiment, return_hydra_config=True).hydra
        sweep = [f"{k}={v}" for k, v in hydra.sweeper.params.items()]
        parsed = OverridesParser.create().parse_overrides([*sweep, *arguments])
        return list(sweep_points(parsed))

    return _points


@pytest.fixture
def sweep_configs(compose_config, sweep_overrides) -> Callable[..., list[DictConfig]]:
    """Every run of ``reproduce/run.py -m <arguments>`` composed as Hydra's basic sweeper
    composes it (:func:`sweep_overrides`)."""

    def _sweep(*arguments: str) -> list[DictConfig]:
        return [compose_config(*point) for point in sweep_overrides(*arguments)]

    return _sweep


@pytest.fixture
def tiny_config(compose_config, tmp_path) -> Callable[..., DictConfig]:
    """A composed config at tiny scale whose results go to a temporary directory."""

    def _tiny(*overrides: str) -> DictConfig:
        return compose_config(*TINY, f"results_root={tmp_path / 'results'}", *overrides)

    return _tiny


TEST_BUILD = {
    "outputs": ["paper", "readings"],
    "jobs": 1,  # in this process, where a test's monkeypatch reaches
    "paper_readings": {},
    "readings": {"results_root": None},
    "controllers": {"results_root": None},
}
GROUPS = ("readings", "controllers", "energy")


def analysis_settings(results_root: Path, out_dir: Path, **values):
    """``conf/analysis.yaml`` composed as ``make figures`` composes it, then
    :data:`TEST_BUILD` and ``values`` set over it (a group as a dict of its keys:
    ``readings={"fit": [...]}``), as AnalysisSettings.

    TEST_BUILD: a test build writes the paper's outputs and the readings report only,
    in this process, counts every run whatever its reading, and never reads the committed records by
    accident (the readings and controllers roots are None, not written), unless
    ``values`` says otherwise."""
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("analysis")
    given = {**TEST_BUILD, "results_root": results_root, "out_dir": out_dir, **values}
    for key, value in given.items():
        OmegaConf.update(cfg, key, value, merge=key in GROUPS)
    return AnalysisSettings.from_config(cfg)
