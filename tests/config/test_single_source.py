"""Each parameter is declared once: where a class gives a default for a key the config
also holds, the two are the same value (the config's is what a run uses)."""

import importlib
import inspect
import pkgutil

import pytest
from omegaconf import DictConfig, OmegaConf

from neuroarm.adaptation import DynamicsAdaptation, InterceptTriangle
from neuroarm.adaptation.scaling import InputScaling
from neuroarm.control.osc import OSC
from neuroarm.plant.loads import ExtraGravity, PointMass


def defaults(callable_) -> dict:
    """Every parameter of ``callable_`` that has a default, and the default."""
    return {name: p.default for name, p in inspect.signature(callable_).parameters.items()
            if p.default is not inspect.Parameter.empty}  # fmt: skip


# a class parameter that shares a config key's name but not its meaning: the network's
# ``intercepts`` are drawn values per ensemble; the config's are the triangle they are
# drawn from (``intercept_triangle``, tested below)
NOT_THE_KEY = {(DynamicsAdaptation, "intercepts")}


def shared(callable_, node) -> list[tuple[str, object, object]]:
    """(key, class default, config value) for each defaulted parameter the config has."""
    return [(k, v, node[k]) for k, v in defaults(callable_).items()
            if k in node and (callable_, k) not in NOT_THE_KEY]  # fmt: skip


# (the class, the overrides that select its config group, the config node it reads)
CASES = [
    (DynamicsAdaptation, [], "adaptation"),
    (InputScaling, [], "adaptation"),
    (OSC, [], "controller"),
    (ExtraGravity, ["load=extra_gravity"], "load"),
    (PointMass, ["load=point_mass"], "load"),
]


@pytest.mark.parametrize(
    ("cls", "overrides", "node"), CASES, ids=lambda c: getattr(c, "__name__", "")
)
def test_a_class_default_is_the_configs(compose_config, cls, overrides, node):
    cfg = compose_config(*overrides)
    pairs = shared(cls, cfg[node])
    assert pairs, f"{cls.__name__} shares no defaulted key with {node}: the case tests nothing"
    assert [(k, a) for k, a, b in pairs if a != b] == []


def test_the_networks_learning_rate_default_is_the_configs(compose_config):
    assert defaults(DynamicsAdaptation)["learning_rate"] == compose_config().learning_rate


def test_the_intercept_triangles_default_is_the_configs(compose_config):
    assert defaults(InterceptTriangle) == dict(compose_config().adaptation.intercepts)


def test_a_differing_default_is_caught():
    """By hand: a class default that is not the config's value is found."""

    def made_up(kp: float = 100.0, vmax: float = 0.5) -> None: ...

    assert [(k, a) for k, a, b in shared(made_up, {"kp": 200.0, "vmax": 0.5}) if a != b] == [
        ("kp", 100.0)
    ]


def test_every_declared_parameter_defaults_to_its_declaration():
    """An object's Python default for a declared parameter is the declaration's default,
    for every object that declares its parameters."""
    from neuroarm.adaptation import dynamics, network_params
    from neuroarm.adaptation.network import INTERCEPT_PARAMS
    from neuroarm.checks import defaults_of
    from neuroarm.control import osc
    from neuroarm.task import loop

    cases = [
        (osc.OSC, osc.PARAMS),
        (dynamics.DynamicsAdaptation, network_params.PARAMS),
        (InterceptTriangle, INTERCEPT_PARAMS),
        (ExtraGravity, ExtraGravity.PARAMS),
        (PointMass, PointMass.PARAMS),
        (loop.ClosedLoop, loop.PARAMS),
        (loop.ClosedLoop.reach, loop.REACH_PARAMS),
    ]
    for callable_, params in cases:
        given = defaults(callable_)
        assert {k: given[k] for k in params if k in given} == defaults_of(params), callable_


def test_the_backend_defaults_to_its_declaration():
    """The simulator a network uses when none is named is the declared one, the config's."""
    from neuroarm.adaptation.network_params import PARAMS

    assert defaults(DynamicsAdaptation)["backend"] == PARAMS["backend"].default == "fused"


# the packages whose functions and classes a run's config feeds (the studies read their
# own analysis config; neuroarm.config.schema declares the keys, MISSING in each)
RUN_LAYERS = ("plant", "control", "adaptation", "task", "recording", "config", "viz")
SCHEMA_MODULE = "neuroarm.config.schema"


def config_leaves(cfg: DictConfig) -> dict[str, set[str]]:
    """Every leaf key of a composed config (by its last name), with the values it takes
    anywhere in it (as text)."""
    leaves: dict[str, set[str]] = {}

    def walk(node: dict) -> None:
        for key, value in node.items():
            if isinstance(value, dict):
                walk(value)
            else:
                leaves.setdefault(key, set()).add(repr(value))

    walk(OmegaConf.to_container(cfg, resolve=True))
    return leaves


def public_callables(package: str):
    """(qualified name, callable) of every public function, class and public method
    defined in the modules of ``neuroarm.<package>``."""
    root = importlib.import_module(f"neuroarm.{package}")
    names = [root.__name__]
    if hasattr(root, "__path__"):
        names += [m.name for m in pkgutil.walk_packages(root.__path__, f"{root.__name__}.")]
    for name in names:
        if name == SCHEMA_MODULE:
            continue
        module = importlib.import_module(name)
        for attribute, obj in vars(module).items():
            if attribute.startswith("_") or getattr(obj, "__module__", None) != name:
                continue
            if inspect.isfunction(obj):
                yield f"{name}.{attribute}", obj
            elif inspect.isclass(obj):
                yield f"{name}.{attribute}", obj
                for method, function in vars(obj).items():
                    if inspect.isfunction(function) and not method.startswith("_"):
                        yield f"{name}.{attribute}.{method}", function


def drifted(callables, leaves: dict[str, set[str]]) -> list[tuple[str, str, object, set]]:
    """(callable, parameter, its default, the config's values) for each defaulted
    parameter named as a config key whose default is none of the key's values."""
    found = []
    for qualified, callable_ in callables:
        try:
            found_defaults = defaults(callable_)
        except (TypeError, ValueError):  # a builtin's signature (an exception class)
            continue
        for name, default in found_defaults.items():
            values = leaves.get(name)
            if values is None or (callable_, name) in NOT_THE_KEY:
                continue
            shown = list(default) if isinstance(default, tuple) else default
            same = repr(shown) in values or (
                isinstance(default, int | float)
                and not isinstance(default, bool)
                and repr(float(default)) in values
            )
            if not same:
                found.append((qualified, name, default, values))
    return found


def test_no_function_or_class_default_disagrees_with_the_config(compose_config):
    """Every public function and class of the run's layers: a parameter named as a config
    key, with a default, defaults to a value the key has in the composed config."""
    callables = [c for package in RUN_LAYERS for c in public_callables(package)]
    assert len(callables) > 200, "the scan finds the package's callables"
    assert drifted(callables, config_leaves(compose_config())) == []


def test_the_scan_catches_a_drifted_default_in_a_function(compose_config):
    """By hand: a function whose range_margin default is not the config's 0.1, and a
    class whose max_joint_speed is not its 50."""

    def scaling(home, range_margin: float = 0.0, n_std: float = 2.0): ...

    class Loop:
        def __init__(self, arm, max_joint_speed: float = float("inf")): ...

    found = drifted([("scaling", scaling), ("Loop", Loop)], config_leaves(compose_config()))
    assert [(q, n) for q, n, _, _ in found] == [
        ("scaling", "range_margin"),
        ("Loop", "max_joint_speed"),
    ]
