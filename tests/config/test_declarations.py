"""Each parameter is declared once (neuroarm.checks.Param): the schema's fields, the
validation's rules and the reference's meanings come from the declarations, and a
conf/ file holds a key only where its value differs from the declared default."""

import dataclasses

import yaml
from conftest import ROOT

from neuroarm.checks import REQUIRED
from neuroarm.config import schema
from neuroarm.config.own_params import OWN
from neuroarm.config.reference import meanings
from neuroarm.config.validation import CHECKED_TOGETHER, KEYED_RULES

CONF = ROOT / "conf"
# conf/ file -> where its keys sit in a run's config
GROUP_FILES = {
    "config.yaml": "",
    **{f"{group}/{path.name}": f"{group}." for group in ("arm", "adaptation", "controller",
                                                        "load", "task")
       for path in sorted((CONF / group).glob("*.yaml"))},
}  # fmt: skip


def leaves(node: dict, prefix: str = "") -> dict[str, object]:
    found = {}
    for key, value in node.items():
        if key in ("defaults", "hydra"):
            continue
        if isinstance(value, dict) and value:
            found |= leaves(value, f"{prefix}{key}.")
        else:
            found[f"{prefix}{key}"] = value
    return found


def repeats(path, prefix: str) -> list[str]:
    """The keys of one conf/ file whose value is its declared default."""
    declared = schema.declarations(schema.RunConfig)
    values = leaves(yaml.safe_load(path.read_text()) or {}, prefix)
    return [key for key, value in values.items()
            if key in declared and declared[key].default not in (REQUIRED,)
            and value == declared[key].default]  # fmt: skip


def test_no_conf_file_repeats_a_declared_default():
    found = {name: repeats(CONF / name, prefix) for name, prefix in GROUP_FILES.items()}
    assert {name: keys for name, keys in found.items() if keys} == {}


def test_a_repeated_default_is_caught(tmp_path):
    """By hand: a controller file that states kp = 200 again."""
    path = tmp_path / "osc.yaml"
    path.write_text("defaults: [base_controller, _self_]\nkp: 200.0\nvmax: 1.0\n")
    assert repeats(path, "controller.") == ["controller.kp"]


def test_every_declared_key_has_its_rule_and_meaning():
    declared = schema.declarations(schema.RunConfig)
    assert len(declared) >= 80
    ruled = {k for k, p in declared.items() if p.rule is not None}
    assert ruled - set(KEYED_RULES) == {k for k in ruled if k.startswith(CHECKED_TOGETHER)}
    notes = meanings()
    assert [key for key in declared if not notes.get(key)] == []


def test_every_own_declaration_is_a_field_of_the_schema():
    declared = schema.declarations(schema.RunConfig)
    assert set(OWN) - {"load"} <= set(declared)
    for cls in (schema.RunConfig, schema.AdaptationConfig, schema.TaskConfig):
        for field in dataclasses.fields(cls):
            assert schema.PARAM in field.metadata or field.name in (
                "arm", "load", "controller", "adaptation", "task", "record", "checkpoint",
                "divergence", "guards", "intercepts"), (cls.__name__, field.name)  # fmt: skip
