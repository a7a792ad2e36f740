"""Every rule a config must follow, checked before the first simulation step.

The schemas of :mod:`neuroarm.config.schema` give each key its type while Hydra composes;
this module checks what types cannot: ranges, known names, keys that must agree. Each
key's rule is part of its one declaration (:class:`neuroarm.checks.Param`, declared with
the object that takes the parameter, or in the schema for a key only a config has):
:data:`KEYED_RULES` is read from the schema, so each rule is stated once. The rules
between keys are stated here. Each broken rule is one
:class:`ConfigError` whose message is one line naming the key, the value and what is
allowed. :func:`neuroarm.config.arm_checks.checked_arm` adds the rules that need the arm
model (loaded, not simulated); the sweep check runs it for every point of a sweep.
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf

from neuroarm.adaptation import integral
from neuroarm.adaptation.network import InterceptTriangle
from neuroarm.checks import Rule, is_int
from neuroarm.config.schema import LOAD_PARAM, RunConfig, declarations
from neuroarm.plant.loads import LOADS
from neuroarm.task.schedule import TEST_PHASE_TARGETS

# keys checked as a whole below: the intercept triangle (its three values together) and
# the integral term's gains (only when it runs)
CHECKED_TOGETHER = ("adaptation.intercepts.", "adaptation.integral.")
# config key -> the rule its value must follow: every declared key's own rule (each
# object's parameters are declared with the object; :mod:`neuroarm.config.schema`), and
# the load's name; the load's own parameters are checked by the load chosen
KEYED_RULES: dict[str, Rule] = {
    key: param.rule
    for key, param in {**declarations(RunConfig), "load": LOAD_PARAM}.items()
    if param.rule is not None and not key.startswith(CHECKED_TOGETHER)
}
KEY_OF_VALUE = {"load": "load.name"}  # where a rule's value lives, if not at its key
# a name that becomes one directory of a run's path
DIRECTORY_NAME = Rule(
    lambda v: (
        isinstance(v, str)
        and v not in ("", ".", "..")
        and "/" not in v
        and "\0" not in v
        and len(v.encode()) <= 255
    ),
    "one directory name: not empty, no '/', at most 255 bytes",
)
# bytes per neuron of a built network (nengo's signals and build-time copies: encoders,
# scaled encoders, decoders, LIF and filter state). Measured here: the peak resident
# memory of building and stepping a fused network grows by 0.79 kB per neuron from
# 5 x 2000 to 5 x 10000 neurons; rounded up, so only networks that surely do not fit
# are refused.
BYTES_PER_NEURON = 1024


class ConfigError(ValueError):
    """A config value that cannot run; the message is one line naming key, value, rule."""


def training_cycles(cfg: DictConfig) -> int:
    """Training cycles the run does: 0 when the training phase is off (Fig 5 C)."""
    return int(cfg.task.train_cycles) if cfg.task.train_phase else 0


def _plain(value: Any) -> Any:
    if isinstance(value, DictConfig | ListConfig):
        return OmegaConf.to_container(value, resolve=True)
    return value


def require(ok: bool, key: str, value: Any, rule: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={_plain(value)!r} is not allowed: {rule}")


def check_key(key: str, value: Any, rule: Rule) -> None:
    require(rule.holds(_plain(value)), key, value, rule.allowed)


def _unknown_keys(node: DictConfig, prefix: str = "") -> None:
    """Keys added with ``+key=...`` that no schema declares (a typo would go unnoticed)."""
    schema = OmegaConf.get_type(node)
    if dataclasses.is_dataclass(schema):
        declared = {f.name for f in dataclasses.fields(schema)}
        for key in node:
            if key == "hydra" and not prefix:
                continue  # Hydra's own config, present when composed with it
            require(
                key in declared,
                f"{prefix}{key}",
                node[key],
                f"not a key of this config; allowed keys here: {', '.join(sorted(declared))}",
            )
    for key in node:
        child = node._get_node(key)
        if isinstance(child, DictConfig):
            _unknown_keys(child, f"{prefix}{key}.")


def validate(cfg: DictConfig) -> None:
    """Check every value that does not need the arm model; raise one ConfigError line."""
    _unknown_keys(cfg)
    for key, rule in KEYED_RULES.items():
        check_key(key, OmegaConf.select(cfg, KEY_OF_VALUE.get(key, key)), rule)
    for name, rule in LOADS[cfg.load.name].RULES.items():
        check_key(f"load.{name}", cfg.load[name], rule)
    try:
        InterceptTriangle(**cfg.adaptation.intercepts)
    except (TypeError, ValueError) as error:
        raise ConfigError(f"adaptation.intercepts: {error}") from error
    for key in ("experiment_name", "run_name"):
        check_key(key, cfg[key], DIRECTORY_NAME)
    _check_integral(cfg)
    if cfg.adaptation.name == "network":
        _check_memory(cfg)
    t = cfg.task
    require(
        training_cycles(cfg) + t.n_test_tasks > 0,
        "task.n_test_tasks",
        t.n_test_tasks,
        "a run needs tasks: no training cycles and task.n_test_tasks is 0",
    )
    if t.n_test_tasks > 0:
        check_key("n_targets", cfg.n_targets, TEST_PHASE_TARGETS)
    test_targets = t.get("test_targets")
    if test_targets is not None:
        require(
            is_int(test_targets) and 2 <= test_targets <= cfg.n_targets,
            "task.test_targets",
            test_targets,
            f"null or an integer from 2 to n_targets ({cfg.n_targets})",
        )
    require(
        cfg.n_targets <= cfg.arm.targets.max_draws,
        "n_targets",
        cfg.n_targets,
        f"at most arm.targets.max_draws ({cfg.arm.targets.max_draws}): every target is one "
        "accepted draw",
    )


def _check_integral(cfg: DictConfig) -> None:
    """The integral term's gains exist exactly when it runs, and follow its rules."""
    gains = cfg.adaptation.integral
    if cfg.adaptation.name != "integral":
        require(
            gains is None,
            "adaptation.integral",
            gains,
            "only with adaptation=integral (null otherwise)",
        )
        return
    require(gains is not None, "adaptation.integral", gains, "ki and limit (adaptation=integral)")
    for key in ("ki", "limit"):
        check_key(f"adaptation.integral.{key}", gains[key], integral.RULES[key])


def _check_memory(cfg: DictConfig) -> None:
    """Refuse a network that cannot fit in this machine's memory, before building it."""
    needed = cfg.n_neurons * cfg.adaptation.n_ensembles * BYTES_PER_NEURON
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    require(
        needed < total,
        "n_neurons",
        cfg.n_neurons,
        f"{cfg.adaptation.n_ensembles} ensembles of it need about {needed / 2**30:.0f} GiB, "
        f"more than this machine's {total / 2**30:.0f} GiB",
    )
