"""Run records on disk: what one run wrote, and how its files are read (later stages
find the records with :mod:`neuroarm.recording.listing`; a config is read by
:mod:`neuroarm.recording.record_configs`).

A run directory ``<results_root>/<experiment_name>/<run_name>/`` holds

- ``config.yaml``: the resolved config of the run,
- ``tasks.jsonl``: one JSON line per finished task, appended and flushed as each task
  ends, so a crash loses no finished task,
- ``tasks.parquet``: the same rows as a table, written when the run completes,
- ``metadata.json``: seed, package versions, calibration values, wall time, status
  (``running``; ``complete``; or ``diverged``: the run stopped at a diverged task),
- ``checkpoint.npz`` while the run is unfinished (:mod:`neuroarm.recording.checkpoint`),
- the run plots :data:`RUN_PLOTS` once it has finished, if its config asks for them
  (``record.plots``).

A folder whose name starts with ``.`` is not a record: a ``force=true`` run is made in
one beside the record it replaces (:mod:`neuroarm.recording.replacement`).

Task columns: phase, task, cycle, target, target_xyz [m], steps, reached, diverged,
final_error [m], wall_s [s]. A diverged task's ``steps`` is the step it diverged at.
Then the network's activity during the task (:mod:`neuroarm.adaptation.activity`; NaN
without a network), and its input's saturation (:data:`SATURATION_COLUMNS`: the
fraction of the task's steps whose scaled input had any coordinate clipped, and a
joint angle's coordinate clipped; NaN without a scaled input). Records made before
either was counted lack the columns and load with them as NaN.

This module describes the files and reads them; :mod:`neuroarm.recording.recorder` writes them.
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
import math
from dataclasses import asdict, dataclass, fields
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from neuroarm.adaptation.activity import COLUMNS as ACTIVITY_COLUMNS
from neuroarm.recording import held_tables, parsed_cache, reads, schema
from neuroarm.recording.saturation import SATURATION_COLUMNS

logger = logging.getLogger(__name__)

if TYPE_CHECKING:
    from neuroarm.task.loop import Reach
    from neuroarm.task.schedule import ScheduledTask

CONFIG_FILE = "config.yaml"
TASKS_LOG = "tasks.jsonl"
TASKS_TABLE = "tasks.parquet"
METADATA_FILE = "metadata.json"
STATUS_RUNNING = "running"
STATUS_COMPLETE = "complete"
STATUS_DIVERGED = "diverged"
FINAL_STATUSES = (STATUS_COMPLETE, STATUS_DIVERGED)
RUN_PLOTS = ("learning_curve.png", "paths.png")
RECORD_FILES = (CONFIG_FILE, METADATA_FILE, TASKS_TABLE)  # any of them: a record is there
# what a kept parse of a record file also depends on: this reader, the schema, the libraries
_READER_KEY = parsed_cache.code_key(Path(__file__), Path(schema.__file__))


@dataclass(frozen=True)
class TaskRecord:
    """One finished task as stored: where it was scheduled, what the reach gave."""

    phase: str
    task: int
    cycle: int
    target: int
    target_xyz: list[float]
    steps: int
    reached: bool
    diverged: bool
    final_error: float
    wall_s: float
    spikes_per_step: float = math.nan
    rate_hz: float = math.nan
    silent_fraction: float = math.nan
    weight_updates_per_step: float = math.nan
    synaptic_events_per_step: float = math.nan
    input_clipped_fraction: float = math.nan
    angle_clipped_fraction: float = math.nan

    @classmethod
    def of(
        cls,
        scheduled: ScheduledTask,
        target: np.ndarray,
        reach: Reach,
        wall_s: float,
        activity: dict[str, float] | None = None,
    ) -> TaskRecord:
        """The record of ``scheduled`` (to ``target`` [m]) after its ``reach``, with the
        network's ``activity`` columns if it has one."""
        outcome = asdict(reach)
        clipped = outcome.pop("clipped_steps"), outcome.pop("angle_clipped_steps")
        fractions = [math.nan if n is None else n / max(reach.steps, 1) for n in clipped]
        return cls(
            **asdict(scheduled),
            target_xyz=target.tolist(),
            **outcome,
            wall_s=wall_s,
            **(activity or {}),
            input_clipped_fraction=fractions[0],
            angle_clipped_fraction=fractions[1],
        )


TASK_COLUMNS = tuple(field.name for field in fields(TaskRecord))
# what every task record has held since the first one (the activity and saturation
# came later)
LATER_COLUMNS = (*ACTIVITY_COLUMNS, *SATURATION_COLUMNS)
REQUIRED_COLUMNS = tuple(c for c in TASK_COLUMNS if c not in LATER_COLUMNS)


class DamagedRecord(RuntimeError):
    """A run record that cannot be read as written (edited, or damaged on disk)."""


def task_lines(log: Path) -> list[str]:
    """The task log's records, one JSON text each, in order.

    Blank lines are skipped and so is a torn last line (a kill mid-write leaves one). Any
    other line that is not a task record raises :class:`DamagedRecord` naming the file
    and line: a damaged log never silently shrinks a run.
    """
    if not log.exists():
        return []
    text = log.read_text(encoding="utf-8")
    lines = text.split("\n")
    torn = len(lines) - 1 if lines[-1] else None  # the last line lacks its newline
    records = []
    for number, line in enumerate(lines, start=1):
        if not line.strip() or number - 1 == torn:
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            record = None
        if not isinstance(record, dict) or not set(REQUIRED_COLUMNS) <= set(record):
            raise DamagedRecord(
                f"{log}:{number}: not a task record; repair or delete that line and rerun, "
                "or rerun with force=true to start the run over"
            )
        records.append(line)
    return records


def read_task_log(run_dir: Path) -> pd.DataFrame:
    """The finished tasks of a run, complete or not (see :func:`task_lines`)."""
    rows = [json.loads(line) for line in task_lines(Path(run_dir) / TASKS_LOG)]
    return pd.DataFrame(rows, columns=list(TASK_COLUMNS))


def diverged_mask(tasks: pd.DataFrame) -> pd.Series:
    """Which tasks diverged (all False for a table without the column)."""
    if "diverged" not in tasks.columns:
        return pd.Series(False, index=tasks.index)
    return tasks["diverged"].fillna(False).astype(bool)


def read_metadata(run_dir: Path) -> dict[str, Any]:
    """A record's ``metadata.json`` (noted by :mod:`neuroarm.recording.reads`)."""
    content = (Path(run_dir) / METADATA_FILE).read_bytes()
    reads.note_file(Path(run_dir) / METADATA_FILE, content)
    return json.loads(content)


METADATA_MISSING = "is missing"  # metadata_problem's word for a record without the file


def metadata_problem(run_dir: Path) -> tuple[str | None, dict[str, Any]]:
    """What keeps ``metadata.json`` from being a run's metadata, and what it holds.

    The problem is one of :data:`METADATA_MISSING`, "cannot be read", "is not valid
    JSON" (a write cut short, merge conflict markers), "is not a run's metadata" (not a
    JSON object) and "has no status"; None with the metadata where it is a run's. The
    run (whether to start over) and the reports (whether a record is damaged) both
    judge a record by it."""
    try:
        metadata = read_metadata(run_dir)
    except FileNotFoundError:
        return METADATA_MISSING, {}
    except ValueError:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        return "is not valid JSON", {}
    except OSError:
        return "cannot be read", {}
    if not isinstance(metadata, dict):
        return "is not a run's metadata", {}
    if "status" not in metadata:
        return "has no status", metadata
    return None, metadata


def load_tasks(run_dir: Path) -> pd.DataFrame:
    """The task table of a run: the parquet file if complete, else the live log, checked
    against the record's schema (:mod:`neuroarm.recording.schema`).

    Raises :class:`DamagedRecord` (one line naming the run and the remedy) when neither
    exists (a finished record whose table was lost: the committed layout keeps no log),
    the table cannot be read (truncated, not parquet), or it breaks the schema (a NaN,
    negative or repeated task, a gap, phases out of order).

    A table is parsed once per content across processes (:mod:`neuroarm.recording.parsed_cache`)
    and held once per content in a process; each call gives its own copy."""
    run_dir = Path(run_dir)
    max_steps = schema.max_steps_in(run_dir / CONFIG_FILE)
    table = run_dir / TASKS_TABLE
    if not table.exists():  # a live log grows: read and checked every time
        return _checked(run_dir, max_steps)
    digest = reads.digest_now(table)
    if not held_tables.holds(_table_key(digest, max_steps)):
        content = table.read_bytes()  # the bytes parsed are the bytes noted
        digest = hashlib.sha256(content).hexdigest()
        parse = partial(_checked, run_dir, max_steps, content)
        held_tables.hold(_table_key(digest, max_steps), parse)
    reads.note_file(table, digest=digest)
    return held_tables.copy_of(_table_key(digest, max_steps))


def _table_key(digest: str, max_steps: int | None) -> str:
    """What a parsed table is kept by: its bytes' digest, the schema's bound, the reader."""
    return f"{digest[:32]}-{max_steps}-{_READER_KEY}"


def _checked(run_dir: Path, max_steps: int | None, content: bytes | None = None) -> pd.DataFrame:
    """The task table read (from ``content``, the table's bytes, where given) and checked
    against the schema; DamagedRecord where it breaks it."""
    source, tasks = _read_tasks(run_dir, content)
    if (problem := schema.checked_problem(source, tasks, max_steps)) is not None:
        raise DamagedRecord(f"{source}: {problem}; repair it, or rerun with force=true")
    return tasks


def table_problem_of(run_dir: Path) -> str | None:
    """What in a record's task table breaks the schema, in one phrase, or None (the
    table must be readable: :func:`load_tasks` says when it is not); a table already
    found valid is not read again (:func:`~neuroarm.recording.schema.checked_problem`)."""
    run_dir = Path(run_dir)
    table = run_dir / TASKS_TABLE
    source = table if table.exists() else run_dir / TASKS_LOG
    max_steps = schema.max_steps_in(run_dir / CONFIG_FILE)
    return schema.checked_problem(source, lambda: _read_tasks(run_dir)[1], max_steps)


def _read_tasks(run_dir: Path, content: bytes | None = None) -> tuple[Path, pd.DataFrame]:
    """(the file read, the task table with every column a record has held); ``content``:
    the table's bytes, where the caller has read them."""
    table = run_dir / TASKS_TABLE
    if table.exists():
        if content is None:
            content = table.read_bytes()
            reads.note_file(table, content)
        try:
            tasks = pd.read_parquet(io.BytesIO(content))
        except (OSError, ValueError) as error:  # ArrowInvalid is a ValueError
            first = str(error).strip().splitlines()[0] if str(error).strip() else "unreadable"
            raise DamagedRecord(
                f"{table}: cannot be read ({first}); rerun with force=true to compute the run again"
            ) from None
    elif (run_dir / TASKS_LOG).exists():
        reads.note_file(run_dir / TASKS_LOG)
        tasks = read_task_log(run_dir)
    else:
        raise DamagedRecord(
            f"{run_dir}: neither {TASKS_TABLE} nor {TASKS_LOG} is there, so its tasks are "
            "lost; rerun with force=true to compute the run again"
        )
    mask = diverged_mask(tasks)  # a record from before divergence was detected has none
    tasks = tasks.drop(columns="diverged", errors="ignore")
    tasks.insert(tasks.columns.get_loc("reached") + 1, "diverged", mask)
    for column in LATER_COLUMNS:  # a record from before these were counted
        if column not in tasks.columns:
            tasks[column] = math.nan
    return (table if table.exists() else run_dir / TASKS_LOG), tasks


def readable(run_dir: Path) -> bool:
    """Can the run's task table be read? If not, say so in one line and return False."""
    try:
        load_tasks(run_dir)
    except (OSError, ValueError, DamagedRecord) as error:  # ArrowInvalid is a ValueError
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        logger.warning("skipping %s: damaged run record (%s)", run_dir, first)
        return False
    return True


def holds_record(run_dir: Path) -> bool:
    """Whether ``run_dir`` holds any of :data:`RECORD_FILES` (finished or not)."""
    return any((Path(run_dir) / name).exists() for name in RECORD_FILES)
