"""A reading's name: the factor levels a stored run's config is under, and the name they
give ("gravity x4 / mid / scaling calibrate").

A name is ``load / geometry`` plus every other factor whose level differs from the spec's
(:data:`SPEC_LEVELS`), so a name that says nothing of the input map or the input scaling
is on the spec's (sct, joint_range).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import yaml
from omegaconf.errors import OmegaConfBaseException

from neuroarm.config.compose import CONF
from neuroarm.recording.record_configs import record_config_digest
from neuroarm.studies.common.experiments import EXPERIMENTS


def _region_key(targets: Any) -> tuple[float, float, float | None]:
    """(perturbation [rad], min_separation [m], box half-width [m] or None) of a region."""
    box = targets.get("box_half_width")
    return (
        float(targets["perturbation"]),
        float(targets["min_separation"]),
        None if box is None else float(box),
    )


# a region's key -> its conf/geometry/ name
GEOMETRIES = {
    _region_key(yaml.safe_load(path.read_text())): path.stem
    for path in sorted((CONF / "geometry").glob("*.yaml"))
}


# the spec's value of each factor beyond load and geometry (conf/ defaults): a reading's
# name lists the factors where it differs, so "/ scaling calibrate" marks the records of
# the calibrated, clipped input that every study used before joint_range became the default
SPEC_LEVELS = {
    "kv": "sqrt(2 kp)",
    "vmax": 0.5,
    "ensembles": 5,
    "radius": "sqrt(d)",
    "scaling": "joint_range",
    "threshold": 0.02,
    "dwell": 0,
    "map": "sct",
}


# the input map of the records made before adaptation.input_map existed
EARLIER_MAP = "tfww"


def load_level(cfg: Any) -> str:
    if cfg.load.name == "extra_gravity":
        return f"gravity x{cfg.load.factor:g}"
    if cfg.load.name == "point_mass":
        return f"point mass {cfg.load.mass_kg:g} kg"
    return cfg.load.name


def region_words(perturbation: float, separation: float, box: float | None) -> str:
    """A target region that has no name: its numbers."""
    words = f"±{perturbation:g} rad, >= {separation:g} m"
    return words if box is None else f"{words}, box ±{box:g} m"


def factor_levels(cfg: Any) -> dict[str, Any]:
    """The reading a run's config is under: one value per factor of the study (worked
    out once per record's config in a process, by
    :func:`~neuroarm.recording.record_configs.record_config_digest`)."""
    digest = record_config_digest(cfg)
    if digest is None:
        return _factor_levels(cfg)
    if digest not in _LEVELS:
        _LEVELS[digest] = _factor_levels(cfg)
    return dict(_LEVELS[digest])


_LEVELS: dict[str, dict[str, Any]] = {}  # a record config's digest -> its factor levels


def _factor_levels(cfg: Any) -> dict[str, Any]:
    region = _region_key(cfg.arm.targets)
    c, a = cfg.controller, cfg.adaptation
    return {
        "load": load_level(cfg),
        "geometry": GEOMETRIES.get(region, region_words(*region)),
        "kv": "sqrt(2 kp)" if c.kv is None else float(c.kv),
        "vmax": float(c.vmax),
        "ensembles": int(a.n_ensembles),
        "radius": "sqrt(d)" if a.radius is None else float(a.radius),
        "scaling": scaling_of(cfg),
        "threshold": float(cfg.task.threshold),
        "dwell": int(cfg.task.get("dwell_steps", 0)),  # the records before the key: 0
        "map": input_map_of(cfg),
    }


def input_map_of(cfg: Any) -> str:
    """The network's input map of a stored config (``tfww`` for the records made before
    the key existed); the spec's level for the other adaptive terms, which have none."""
    if cfg.adaptation.get("name", "network") != "network":
        return SPEC_LEVELS["map"]
    return str(cfg.adaptation.get("input_map", EARLIER_MAP))


def scaling_of(cfg: Any) -> str:
    """The network's input scaling mode of a stored config; the spec's level for the
    other adaptive terms, which scale no input (their records' mode is not theirs)."""
    if cfg.adaptation.get("name", "network") != "network":
        return SPEC_LEVELS["scaling"]
    return str(cfg.arm.input_scaling.mode)


def factors_of_reading(name: str) -> str:
    """A reading's name without its input parts (``map ...``, ``scaling ...``), for a
    label that names the input apart: "gravity x4 / mid / scaling calibrate" ->
    "gravity x4 / mid"."""
    return " / ".join(p for p in name.split(" / ") if not p.startswith(("map ", "scaling ")))


def scaling_of_reading(name: str) -> str:
    """The input scaling a reading's name says (``... / scaling calibrate``), else the
    spec's."""
    for part in name.split(" / "):
        if part.startswith("scaling "):
            return part.removeprefix("scaling ")
    return SPEC_LEVELS["scaling"]


def map_of_reading(name: str) -> str:
    """The input map a reading's name says (``... / map tfww``), else the spec's."""
    for part in name.split(" / "):
        if part.startswith("map "):
            return part.removeprefix("map ")
    return SPEC_LEVELS["map"]


def spec_reading(input_map: str = SPEC_LEVELS["map"], scaling: str = SPEC_LEVELS["scaling"]) -> str:
    """The spec reading's name with the input map ``input_map`` and input ``scaling``."""
    levels = {**SPEC_LEVELS, "load": "gravity x4", "geometry": "spec"}
    return reading_name({**levels, "map": input_map, "scaling": scaling})


def reading_name(levels: dict[str, Any]) -> str:
    """``load / geometry`` plus every other factor that differs from the spec."""
    changed = [f"{k} {levels[k]}" for k, spec in SPEC_LEVELS.items() if levels[k] != spec]
    return " / ".join([levels["load"], levels["geometry"], *changed])


def reading_of(cfg: Any, load: str | None = None) -> str:
    """The reading name of a stored config, or "not recorded" if it lacks a factor's key;
    with ``load``, the name it would have with that load level in place of its own."""
    try:
        levels = factor_levels(cfg)
    except OmegaConfBaseException:
        return "not recorded"
    return reading_name(levels if load is None else {**levels, "load": load})


def under_reading(name: str) -> Callable[[Any], bool]:
    """Whether a stored config counts for the reading ``name``: it is under that reading,
    or it belongs to an experiment whose own factor is the load (the load sensitivity,
    point_mass beside the reading's load) and is under the reading in everything else."""
    reading_load = name.split(" / ")[0]  # reading_name puts the load first
    varies_load = {e.name for e in EXPERIMENTS if "load" in e.keys}

    def counts(cfg: Any) -> bool:
        own_factor = cfg.get("experiment_name") in varies_load
        return reading_of(cfg, reading_load if own_factor else None) == name

    return counts
