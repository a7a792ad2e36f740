"""Which run records under a results root cannot be read as written, so that a report
never passes over one in silence (``analysis/make_figures.py`` refuses to write while
there is one, unless ``skip_damaged=true``)."""

from __future__ import annotations

from pathlib import Path

import pyarrow.parquet as pq
import yaml

from neuroarm.recording import schema
from neuroarm.recording.listing import record_dirs
from neuroarm.recording.records import (
    CONFIG_FILE,
    FINAL_STATUSES,
    METADATA_FILE,
    METADATA_MISSING,
    TASKS_TABLE,
    DamagedRecord,
    holds_record,
    metadata_problem,
    table_problem_of,
)


def damage_of(run_dir: Path) -> str | None:
    """Why the record in ``run_dir`` cannot be read as written, or None if it can.

    Damaged: a ``metadata.json`` that is not a run's metadata
    (:func:`~neuroarm.recording.records.metadata_problem`, as a run judges it); a finished
    record (complete or diverged) without a readable ``tasks.parquet`` or with an empty
    or missing ``config.yaml``; a ``tasks.parquet`` without ``metadata.json``; a finished
    record whose task table breaks the schema, or whose metadata disagrees with its
    config, folder name or task count (:mod:`neuroarm.recording.schema`). An unfinished run
    (``running``) is not damaged: it is not in any report yet.
    """
    table = run_dir / TASKS_TABLE
    problem, meta = metadata_problem(run_dir)
    if problem == METADATA_MISSING:
        return f"{TASKS_TABLE} without {METADATA_FILE}" if table.exists() else None
    if problem is not None:
        return f"{METADATA_FILE} {problem}"
    if meta["status"] not in FINAL_STATUSES:
        return None
    config = run_dir / CONFIG_FILE
    if not config.exists() or not config.read_text().strip():
        return f"a finished record with an empty or missing {CONFIG_FILE}"
    if not table.exists():
        return f"a finished record without its {TASKS_TABLE}"
    try:
        n_tasks = pq.ParquetFile(table).metadata.num_rows
        problem = table_problem_of(run_dir)
    except (OSError, ValueError, DamagedRecord) as error:  # ArrowInvalid is a ValueError
        return f"{TASKS_TABLE} cannot be read ({type(error).__name__})"
    if problem is not None:
        return f"{TASKS_TABLE}: {problem}"
    try:
        config = schema.read_config(config)
    except yaml.YAMLError:
        return f"{CONFIG_FILE} is not valid YAML"
    if not isinstance(config, dict):
        return f"{CONFIG_FILE} is not a run's config"
    return schema.metadata_problem(meta, config, run_dir.name, n_tasks)


def damaged_records(results_root: Path) -> list[tuple[Path, str]]:
    """(run directory, why) for every damaged record under ``results_root``
    (``<experiment>/<run>/``), in path order."""
    found = []
    for run_dir in record_dirs(results_root):
        if holds_record(run_dir):
            why = damage_of(run_dir)
            if why is not None:
                found.append((run_dir, why))
    return found


def damage_line(damaged: list[tuple[Path, str]]) -> str:
    """One line naming the first damaged record, how many more there are, and the remedy."""
    (first, why), more = damaged[0], len(damaged) - 1
    others = f" (and {more} more)" if more else ""
    return (f"damaged run record {first}: {why}{others}; repair or remove it, or "
            "skip_damaged=true leaves damaged records out of the report")  # fmt: skip
