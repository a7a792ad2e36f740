"""conf/analysis.yaml, composed as make figures composes it, becomes AnalysisSettings:
every key is read, and a bad value is refused before any report is written."""

import dataclasses

import pytest
from conftest import CONF_DIR
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from neuroarm.studies.common.settings import AnalysisSettings

# read by analysis/make_figures.py itself, or Hydra's
NOT_SETTINGS = {"skip_damaged", "hydra"}


def analysis_config(*overrides: str):
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return compose("analysis", overrides=list(overrides))


def test_every_key_of_the_analysis_config_is_a_setting():
    cfg = analysis_config()
    settings = AnalysisSettings.from_config(cfg)
    fields = {f.name for f in dataclasses.fields(AnalysisSettings)}
    # the nested groups give settings of their own names: readings.fit -> readings_fit
    flat = {key for key in OmegaConf.to_container(cfg) if key not in NOT_SETTINGS}
    grouped = {"readings", "controllers", "energy"}
    assert flat - grouped <= fields
    assert {"readings_root", "readings_fit", "readings_holdout_targets"} <= fields
    assert settings.paper_readings[0] == ("best_fit", "gravity x4 / mid")
    assert settings.readings_fit == tuple(cfg.readings.fit)
    assert settings.energy.synaptic_op_pj == cfg.energy.synaptic_op_pj


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("n_resamples=99", "n_resamples=99 is not allowed"),
        ("margin=1.0", "margin=1.0 is not allowed"),
        ("outputs=[paper,nothing]", "is not allowed: a subset of"),
    ],
)
def test_a_bad_analysis_value_is_refused(override, message):
    with pytest.raises(ValueError, match=message):
        AnalysisSettings.from_config(analysis_config(override))


def test_a_value_just_inside_is_taken():
    settings = AnalysisSettings.from_config(analysis_config("n_resamples=100", "margin=0.99"))
    assert (settings.n_resamples, settings.margin) == (100, 0.99)
