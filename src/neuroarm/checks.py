"""Rules a parameter value must follow, each stated once.

An object checks its own parameters with these rules when it is built (as nengo's
parameters do), and :mod:`neuroarm.config.validation` checks a config's keys with the
same rule objects before anything is built, naming the config key instead of the
parameter. Both say the same thing in one line::

    OSC: kp=-1.0 is not allowed: a finite number > 0
    neuroarm: invalid config: controller.kp=-1.0 is not allowed: a finite number > 0

Every number rule rejects NaN and infinities.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any


def is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def is_finite_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class Rule:
    """A test a value must pass and the words that say what is allowed."""

    test: Callable[[Any], bool]
    allowed: str

    def holds(self, value: Any) -> bool:
        try:
            return bool(self.test(value))
        except (TypeError, ValueError):
            return False

    def check(self, name: str, value: Any, owner: str = "") -> None:
        """Raise ValueError ``"<owner>: <name>=<value> is not allowed: <allowed>"``."""
        if not self.holds(value):
            prefix = f"{owner}: " if owner else ""
            raise ValueError(f"{prefix}{name}={value!r} is not allowed: {self.allowed}")


def finite_number(unit: str = "a number") -> Rule:
    return Rule(is_finite_number, f"{unit}, finite")


def number_above(bound: float, unit: str = "a number") -> Rule:
    return Rule(lambda v: is_finite_number(v) and v > bound, f"{unit} > {bound:g}, finite")


def number_at_least(bound: float, unit: str = "a number") -> Rule:
    return Rule(lambda v: is_finite_number(v) and v >= bound, f"{unit} >= {bound:g}, finite")


def integer_at_least(bound: int) -> Rule:
    return Rule(lambda v: is_int(v) and v >= bound, f"an integer >= {bound}")


def integer_in(low: int, high: int) -> Rule:
    return Rule(lambda v: is_int(v) and low <= v <= high, f"an integer from {low} to {high}")


def one_of(names: Iterable[str]) -> Rule:
    names = tuple(names)
    return Rule(lambda v: v in names, f"one of {names}")


def boolean() -> Rule:
    return Rule(lambda v: isinstance(v, bool), "true or false")


def optional(rule: Rule, null_means: str) -> Rule:
    """``rule``, or None (which means ``null_means``)."""
    return Rule(lambda v: v is None or rule.holds(v), f"null ({null_means}) or {rule.allowed}")


def finite_numbers(count: Callable[[int], bool] | None = None, what: str = "") -> Rule:
    """A list of finite numbers (its length passing ``count``, if given)."""

    def test(values: Any) -> bool:
        values = list(values)
        return all(is_finite_number(v) for v in values) and (count is None or count(len(values)))

    return Rule(test, f"{what} finite numbers".strip())


def check_all(owner: str, rules: dict[str, Rule], **values: Any) -> None:
    """Check each named value against its rule (``owner`` names the object)."""
    for name, value in values.items():
        rules[name].check(name, value, owner)


@dataclass(frozen=True)
class Param:
    """One parameter, declared once, as nengo declares a ``Parameter``: its default
    (:data:`REQUIRED` where each config file must give it), the rule its value follows
    and one line saying what it is, with its unit.

    The object that takes the parameter uses ``default`` as its Python default and
    ``rule`` to check it; :mod:`neuroarm.config.schema` makes the config field (type
    and default) from it, :mod:`neuroarm.config.validation` checks the config key with
    its rule, and the configuration reference prints its doc. A config file holds the
    key only where its value differs from the default.
    """

    default: Any
    rule: Rule | None  # None: its type alone (checked by the schema)
    doc: str


REQUIRED = "???"  # OmegaConf's MISSING: a parameter each config file must set


def rules_of(params: dict[str, Param]) -> dict[str, Rule]:
    """Each parameter's rule, by name (those with one)."""
    return {name: param.rule for name, param in params.items() if param.rule is not None}


def defaults_of(params: dict[str, Param]) -> dict[str, Any]:
    """Each parameter's default, by name (those with one)."""
    return {name: p.default for name, p in params.items() if p.default != REQUIRED}
