"""The configuration reference, generated: every key of a run's config, its default, what
is allowed and what it means, from the one source each comes from.

- the keys and their types: the structured schema (:mod:`neuroarm.config.schema`);
- the defaults: ``conf/config.yaml`` composed as ``reproduce/run.py`` composes it (a
  key's declared default unless the default reading's files choose another value);
- what is allowed: the rule the key is checked with
  (:data:`neuroarm.config.validation.KEYED_RULES`);
- what it means: the key's declaration (:class:`neuroarm.checks.Param`), declared with
  the object that takes it.

The docs site's ``reference/configuration.md`` is this module's output (its mkdocs hook
calls :func:`reference_markdown`), so the page cannot drift from the code.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Any

from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf

from neuroarm.config import digest, schema  # noqa: F401  (digest: the run_name resolvers)
from neuroarm.config.compose import CONF
from neuroarm.config.validation import KEYED_RULES
from neuroarm.plant.loads import LOADS

COMMENT = re.compile(r"^(?P<indent>\s*)(?P<key>[\w+-]+):[^#\n]*#\s?(?P<comment>.*)$")


def meanings() -> dict[str, str]:
    """Dotted key -> what it means: its declaration's doc (the loads' keys from each
    load's own declarations)."""
    found = {key: param.doc for key, param in schema.declarations(schema.RunConfig).items()}
    found["load"] = schema.LOAD_PARAM.doc
    for load in LOADS.values():
        found |= {f"load.{name}": param.doc for name, param in getattr(load, "PARAMS", {}).items()}
    return found


def file_comments(path: Path, group: str = "") -> dict[str, str]:
    """Dotted key (under ``group``) -> the comment beside it in one YAML file, its
    continuation lines joined: the comment-only lines right below it, indented deeper
    than its key, up to a blank line (a comment at the key's depth or less is a block
    comment of what follows)."""
    found: dict[str, str] = {}
    stack: list[tuple[int, str]] = []
    last, last_indent = None, 0
    for line in path.read_text().splitlines():
        if not line.strip():  # a blank line ends a comment
            last = None
            continue
        match = COMMENT.match(line)
        if match is None:
            key_only = re.match(r"^(\s*)([\w+-]+):", line)
            if key_only:
                indent = len(key_only[1])
                stack = [(i, k) for i, k in stack if i < indent] + [(indent, key_only[2])]
                last = None
            elif last and line.strip().startswith("#") and _indent(line) > last_indent:
                found[last] += " " + line.strip().lstrip("#").strip()  # a comment's next line
            continue
        indent = last_indent = len(match["indent"])
        stack = [(i, k) for i, k in stack if i < indent] + [(indent, match["key"])]
        dotted = ".".join(filter(None, [group, *[k for _, k in stack]]))
        found[dotted] = match["comment"].strip()
        last = dotted
    return found


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def default_config() -> DictConfig:
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config")


def _keys(cls: type, prefix: str = "") -> list[tuple[str, str]]:
    """(dotted key, type) of every leaf of a schema dataclass."""
    rows = []
    for field in dataclasses.fields(cls):
        dotted = f"{prefix}{field.name}"
        kind = field.type if isinstance(field.type, str) else getattr(field.type, "__name__", "")
        target = getattr(schema, str(kind), None)
        if dataclasses.is_dataclass(target):
            rows += _keys(target, dotted + ".")
        else:
            rows.append((dotted, str(kind)))
    return rows


def shown(value: Any) -> str:
    """A default as the reference shows it: `null`, `[a, b]`, `text`."""
    if isinstance(value, DictConfig):
        value = OmegaConf.to_container(value, resolve=True)
    text = "null" if value is None else str(value)
    return f"`{text}`"


def reference_markdown() -> str:
    """The reference page: one table row per key."""
    cfg = default_config()
    notes = meanings()
    lines = [
        "| key | type | default | allowed | meaning |",
        "|---|---|---|---|---|",
    ]
    for key, kind in _keys(schema.RunConfig):
        if key == "load":  # a group whose keys depend on its choice
            rule = KEYED_RULES.get("load")
            allowed = rule.allowed if rule is not None else ""
            lines.append(f"| `load` | group | `{cfg.load.name}` | {allowed} | {notes['load']} |")
            for sub in cfg.load:
                value = OmegaConf.select(cfg, f"load.{sub}")
                meaning = notes.get(f"load.{sub}", "")
                lines.append(f"| `load.{sub}` | | {shown(value)} | | {meaning} |")
            continue
        value = OmegaConf.select(cfg, key, throw_on_missing=False)
        rule = KEYED_RULES.get(key)
        allowed = rule.allowed if rule is not None else ""
        meaning = notes.get(key, "").replace("|", "\\|")
        kind = kind.replace("|", "or")
        lines.append(f"| `{key}` | {kind} | {shown(value)} | {allowed} | {meaning} |")
    return "\n".join(lines) + "\n"
