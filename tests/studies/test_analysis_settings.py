"""conf/analysis.yaml, composed as make figures composes it, becomes AnalysisSettings:
the schema types every key, the YAML holds every value, and a bad value is refused
before any report is written."""

import dataclasses
import subprocess
import sys
import typing

import pytest
from conftest import CONF_DIR, ROOT
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from neuroarm.studies.common.settings import AnalysisSettings
from neuroarm.studies.common.verdicts import DEFAULT_MARGIN


def analysis_config(*overrides: str):
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return compose("analysis", overrides=list(overrides))


def _keys(node) -> set[str]:
    """Every key of a nested mapping, dotted: {"readings.fit", "seed", ...}."""
    found = set()
    for key, value in node.items():
        if isinstance(value, dict) and key != "paper_readings":
            found |= {f"{key}.{inner}" for inner in _keys(value)}
        else:
            found.add(key)
    return found


def _fields(cls, prefix: str = "") -> set[str]:
    """Every field of a schema, dotted, nested schemas opened."""
    hints, found = typing.get_type_hints(cls), set()
    for field in dataclasses.fields(cls):
        if dataclasses.is_dataclass(hints[field.name]):
            found |= _fields(hints[field.name], f"{prefix}{field.name}.")
        else:
            found.add(prefix + field.name)
    return found


def test_the_yaml_gives_a_value_to_every_key_of_the_schema_and_no_other():
    raw = OmegaConf.to_container(OmegaConf.load(CONF_DIR / "analysis.yaml"))
    raw.pop("defaults"), raw.pop("hydra")
    assert _keys(raw) == _fields(AnalysisSettings)


def test_the_composed_config_is_the_settings_object():
    settings = AnalysisSettings.from_config(analysis_config())
    assert isinstance(settings, AnalysisSettings)
    assert next(iter(settings.paper_readings.items())) == ("best_fit", "gravity x4 / mid")
    assert settings.readings.fit[0] == "fig5a_all_timeouts"
    assert settings.readings.holdout_targets == (5, 9)
    assert settings.controllers.results_root == settings.results_root  # ${results_root}
    assert settings.energy.synaptic_op_pj == 23.6


def test_the_verdicts_default_margin_is_the_configs():
    assert OmegaConf.load(CONF_DIR / "analysis.yaml").margin == DEFAULT_MARGIN


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("n_resamples=99", "n_resamples=99 is not allowed"),
        ("margin=1.0", "margin=1.0 is not allowed"),
        ("margin=0.0", "margin=0.0 is not allowed"),
        ("rolling_window=0", "rolling_window=0 is not allowed"),
        ("outputs=[paper,nothing]", "is not allowed: a subset of"),
        ("energy.mac_pj=-0.1", "energy.mac_pj=-0.1 is not allowed"),
    ],
)
def test_a_bad_analysis_value_is_refused(override, message):
    with pytest.raises(ValueError, match=message):
        AnalysisSettings.from_config(analysis_config(override))


@pytest.mark.parametrize("override", ["n_resamples=many", "readings.fit=3", "no_such_key=1"])
def test_a_wrong_type_or_unknown_key_is_refused_while_composing(override):
    with pytest.raises(ConfigCompositionException):
        analysis_config(override)


@pytest.mark.parametrize(
    ("override", "key"),
    [("+no_such_key=1", "no_such_key"), ("+readings.no_such_key=1", "readings.no_such_key"),
     ("+energy.no_such_key=1", "energy.no_such_key")],
)  # fmt: skip
def test_a_key_added_past_the_schema_is_refused(override, key):
    """Hydra's + adds a key a structured config does not declare; the settings refuse it."""
    with pytest.raises(ValueError, match=rf"^{key} is not a key of the analysis config"):
        AnalysisSettings.from_config(analysis_config(override))


def test_a_new_reading_key_is_no_added_key():
    """paper_readings maps free names to readings: a new key there is a value, not a key."""
    settings = AnalysisSettings.from_config(analysis_config("+paper_readings.mine=x"))
    assert settings.paper_readings["mine"] == "x"


def test_a_value_just_inside_is_taken():
    settings = AnalysisSettings.from_config(
        analysis_config("n_resamples=100", "margin=0.99", "rolling_window=1", "energy.mac_pj=0")
    )
    assert (settings.n_resamples, settings.margin, settings.rolling_window) == (100, 0.99, 1)


def test_make_figures_refuses_a_bad_value_in_one_line_with_status_2(tmp_path):
    done = subprocess.run(
        [sys.executable, "analysis/make_figures.py", "margin=2", f"out_dir={tmp_path}"],
        cwd=ROOT, capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "neuroarm: invalid analysis config: margin=2.0 is not allowed: a fraction in (0, 1)"
    ]
    assert not any(tmp_path.iterdir()), "nothing written"
