"""The run record's schema, described once (pandera) and checked wherever a record is
read: the run's resume and finish, ``make verify``, ``make figures`` and every study.

A task table (``tasks.parquet``, or ``tasks.jsonl`` read as a table) holds one row per
finished task, in the schedule's order:

- ``phase`` is ``train`` or ``test``, every training task before every test task;
- ``task`` counts 0, 1, 2, ... within its phase, with no gap and no repeat;
- ``cycle`` is a training task's cycle (>= 0) and -1 in test, ``target`` a count (>= 0),
  ``target_xyz`` three finite coordinates [m];
- ``steps`` is finite and in [1, max_steps] (the record's ``task.max_steps``);
- ``reached`` and ``diverged`` are booleans; ``final_error`` [m] is finite and >= 0
  unless the task diverged; ``wall_s`` [s] is >= 0;
- the activity counts are >= 0 and the fractions in [0, 1], or NaN where not counted.

``metadata.json`` must agree with ``config.yaml`` on what the record is (its seed, its
size, its targets, its experiment and name) and with the task table on how many tasks
it holds: the reports read the config, so a metadata field edited against it would
mislead whoever reads the metadata. :func:`table_problem` and :func:`metadata_problem`
say what is wrong in one phrase, or None.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pandera.pandas as pa
import yaml
from pandera.errors import SchemaError

from neuroarm.recording import parsed_cache

PHASES = ("train", "test")  # the schedule's order (neuroarm.task.schedule)
COUNT_COLUMNS = ("spikes_per_step", "rate_hz", "weight_updates_per_step",
                 "synaptic_events_per_step")  # fmt: skip
FRACTION_COLUMNS = ("silent_fraction", "input_clipped_fraction", "angle_clipped_fraction")


def _whole(values: pd.Series) -> pd.Series:
    numbers = pd.to_numeric(values, errors="coerce").astype(float)
    return np.isfinite(numbers) & (numbers == np.round(numbers))


def _finite(values: pd.Series) -> pd.Series:
    return np.isfinite(pd.to_numeric(values, errors="coerce").astype(float))


def _three_finite(values: pd.Series) -> bool:
    """Every value is three finite coordinates."""
    try:
        array = np.array(values.tolist(), dtype=float)
    except (TypeError, ValueError):  # ragged, or not numbers
        return False
    return array.shape == (len(values), 3) and bool(np.isfinite(array).all())


def _counts_within_phase(tasks: pd.DataFrame) -> bool:
    """Each phase's ``task`` runs 0, 1, 2, ... in the table's order."""
    for _, group in tasks.groupby("phase", sort=False):
        if not np.array_equal(group.task.to_numpy(dtype=float), np.arange(len(group))):
            return False
    return True


def _phases_in_order(tasks: pd.DataFrame) -> bool:
    rank = tasks.phase.map({phase: i for i, phase in enumerate(PHASES)})
    return bool(rank.is_monotonic_increasing)


def _cycle_of_phase(tasks: pd.DataFrame) -> pd.Series:
    test = tasks.phase == "test"
    cycle = pd.to_numeric(tasks.cycle, errors="coerce")
    return (test & (cycle == -1)) | (~test & (cycle >= 0))


def _error_finite_unless_diverged(tasks: pd.DataFrame) -> pd.Series:
    error = pd.to_numeric(tasks.final_error, errors="coerce").astype(float)
    return tasks.diverged.astype(bool) | (np.isfinite(error) & (error >= 0))


def _count_checks(name: str) -> list[pa.Check]:
    return [pa.Check(_whole, error=f"{name}: a whole number"), pa.Check.ge(0)]


@cache
def task_schema(max_steps: int | None) -> pa.DataFrameSchema:
    """The task table's schema for a record whose tasks time out at ``max_steps`` (None:
    no upper bound known)."""
    steps = [pa.Check(_finite, error="steps: a finite number"), pa.Check.ge(1)]
    if max_steps is not None:
        steps.append(pa.Check.le(max_steps))
    xyz = pa.Check(_three_finite, error="target_xyz: three finite coordinates")
    cycle = [pa.Check(_whole, error="cycle: a whole number"), pa.Check.ge(-1)]
    columns = {
        "phase": pa.Column(checks=pa.Check.isin(PHASES)),
        "task": pa.Column(checks=_count_checks("task")),
        "cycle": pa.Column(checks=cycle),
        "target": pa.Column(checks=_count_checks("target")),
        "target_xyz": pa.Column(checks=xyz),
        "steps": pa.Column(checks=steps),
        "reached": pa.Column(bool),
        "diverged": pa.Column(bool),
        "final_error": pa.Column(nullable=True),
        "wall_s": pa.Column(checks=pa.Check.ge(0)),
    }
    for column in COUNT_COLUMNS:
        columns[column] = pa.Column(nullable=True, required=False, checks=pa.Check.ge(0))
    for column in FRACTION_COLUMNS:
        columns[column] = pa.Column(nullable=True, required=False, checks=pa.Check.in_range(0, 1))
    table_checks = [
        pa.Check(_counts_within_phase, error="task counts 0, 1, 2, ... within each phase"),
        pa.Check(_phases_in_order, error="every training task comes before every test task"),
        pa.Check(_cycle_of_phase, error="a training task's cycle is >= 0, a test task's -1"),
        pa.Check(_error_finite_unless_diverged,
                 error="final_error is finite and >= 0 unless the task diverged"),
    ]  # fmt: skip
    return pa.DataFrameSchema(columns, checks=table_checks, unique=["phase", "task"])


def table_problem(tasks: pd.DataFrame, max_steps: int | None) -> str | None:
    """What keeps ``tasks`` from being a run's task table, in one phrase, or None."""
    try:
        task_schema(max_steps).validate(tasks)
    except SchemaError as error:
        return _phrase(error)
    return None


def read_config(config: Path) -> Any:
    """A record's ``config.yaml`` as plain data, parsed once per version of the file in a
    process (libyaml's safe loader); yaml.YAMLError if it is not YAML, OSError if it
    cannot be read."""
    stat = config.stat()
    return _parsed(str(config.resolve()), stat.st_size, stat.st_mtime_ns)


@cache
def _parsed(path: str, size: int, mtime_ns: int) -> Any:
    """The file's YAML, parsed once per content across processes (a parse is ~2 ms, a
    kept one ~0.05 ms: the damage scan reads every record's config in each process)."""
    content = Path(path).read_bytes()
    key = f"{hashlib.sha256(content).hexdigest()[:32]}-{_YAML_KEY}"
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return parsed_cache.kept("plain_configs", key, lambda: yaml.load(content, Loader=loader))


_YAML_KEY = parsed_cache.code_key(libraries=("pyyaml",))


def max_steps_in(config: Path) -> int | None:
    """``task.max_steps`` of a record's ``config.yaml`` (None if it has none)."""
    try:
        return int(read_config(config)["task"]["max_steps"])
    except (OSError, TypeError, KeyError, ValueError, yaml.YAMLError):
        return None


_CHECKED: dict[tuple[str, int, int, int | None], str | None] = {}
# where tables found valid are remembered across processes, by content
CACHE = parsed_cache.ROOT / "valid_tables"
_SCHEMA_SOURCE = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()


def checked_problem(
    source: Path, tasks: pd.DataFrame | Callable[[], pd.DataFrame], max_steps: int | None
) -> str | None:
    """:func:`table_problem` of the table read from ``source``, once per version of that
    file in a process (keyed by its path, size and modification time), and once per
    content for a valid ``tasks.parquet`` across processes: a marker under :data:`CACHE`
    named by the SHA-256 of the file's bytes, ``max_steps`` and this module's source, so
    an edited table or a changed schema is checked again. A broken table is never
    remembered. ``tasks``: the table, or a function that reads it (only if needed)."""
    stat = source.stat()
    key = (str(source.resolve()), stat.st_size, stat.st_mtime_ns, max_steps)
    if key not in _CHECKED:
        _CHECKED[key] = _content_checked(source, tasks, max_steps)
    return _CHECKED[key]


def _content_checked(
    source: Path, tasks: pd.DataFrame | Callable[[], pd.DataFrame], max_steps: int | None
) -> str | None:
    read = tasks if callable(tasks) else (lambda: tasks)
    if source.suffix != ".parquet":  # a live log grows: checked every time
        return table_problem(read(), max_steps)
    content = hashlib.sha256(source.read_bytes())
    content.update(f"{max_steps}|{_SCHEMA_SOURCE}".encode())
    marker = CACHE / content.hexdigest()
    if marker.exists():
        return None
    problem = table_problem(read(), max_steps)
    if problem is None:
        try:
            CACHE.mkdir(parents=True, exist_ok=True)
            marker.touch()
        except OSError:  # a read-only home: check again next time
            pass
    return problem


def _phrase(error: SchemaError) -> str:
    """One line from pandera's error: the column (if any), the check, the first case."""
    found = getattr(error, "check", None)
    check = str(getattr(found, "error", None) or found or "").strip()
    column = getattr(getattr(error, "schema", None), "name", None)
    cases = getattr(error, "failure_cases", None)
    first = f": {cases!r}" if isinstance(cases, str) else ""
    if isinstance(cases, pd.DataFrame) and not cases.empty and "failure_case" in cases:
        row = cases.iloc[0]
        where = f" at row {row['index']}" if "index" in cases and pd.notna(row["index"]) else ""
        first = f" (first failure: {row['failure_case']!r}{where})"
    if check == "multiple_fields_uniqueness":
        check = "a task appears twice in its phase (phase, task repeated)"
    elif check == "column_in_dataframe":
        check = "a column every record holds is missing"
    elif check == "not_nullable":
        check = "a value is missing (NaN)"
    text = str(error).strip().splitlines()[0] if not check else check
    named = f"column {column!r}: " if isinstance(column, str) and column not in text else ""
    return f"{named}{text}{first}"


# metadata key -> the config key it must equal (a key either lacks is not compared)
AGREEING_KEYS = {
    "seed": "seed",
    "n_targets": "n_targets",
    "n_neurons": "n_neurons",
    "experiment_name": "experiment_name",
    "learning_rate": "learning_rate",
    "profile": "profile",
}


def metadata_problem(metadata: dict[str, Any], config: Any, run_name: str,
                     n_tasks: int | None) -> str | None:  # fmt: skip
    """What in ``metadata.json`` disagrees with the record's ``config.yaml``, its folder
    name or its task table (``n_tasks``: the table's rows, None if not read), or None."""
    for meta_key, config_key in AGREEING_KEYS.items():
        if meta_key not in metadata or config.get(config_key) is None:
            continue
        mine, theirs = metadata[meta_key], config.get(config_key)
        same = (np.isclose(float(mine), float(theirs), rtol=1e-12, atol=0.0)
                if isinstance(theirs, float) else mine == theirs)  # fmt: skip
        if not same:
            return f"metadata.json has {meta_key}={mine!r} where config.yaml has {theirs!r}"
    if metadata.get("run_name", run_name) != run_name:
        return f"metadata.json names the run {metadata['run_name']!r}, its folder {run_name!r}"
    if n_tasks is not None and "n_tasks" in metadata and metadata["n_tasks"] != n_tasks:
        return f"metadata.json has n_tasks={metadata['n_tasks']} where the task table has {n_tasks}"
    return None
