"""Each parameter is declared once: where a class gives a default for a key the config
also holds, the two are the same value (the config's is what a run uses)."""

import inspect

import pytest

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


def test_the_backend_has_no_second_default():
    """The simulator a network uses comes from the config (or the caller), never from a
    class default that could disagree with it."""
    assert "backend" not in defaults(DynamicsAdaptation)
