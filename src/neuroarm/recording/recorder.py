"""Writing one run's record as the run goes (the files :mod:`neuroarm.recording.records`
describes): the config and metadata at the start, one fsynced line per finished task, the
task table and the final status at the end."""

from __future__ import annotations

import json
import os
from dataclasses import asdict
from pathlib import Path
from typing import Any

import pandas as pd

from neuroarm.recording import schema
from neuroarm.recording.atomic_files import write_parquet, write_text
from neuroarm.recording.records import (
    CONFIG_FILE,
    METADATA_FILE,
    STATUS_COMPLETE,
    STATUS_RUNNING,
    TASK_COLUMNS,
    TASKS_LOG,
    TASKS_TABLE,
    DamagedRecord,
    TaskRecord,
    read_task_log,
    task_lines,
)
from neuroarm.recording.saturation import run_saturation


class RunRecorder:
    """Writes one run's record as the run goes.

    ``keep_tasks``: resuming, the first this many rows of the task log stay (those up to
    the checkpoint); later ones are dropped, the run computes them again.
    """

    def __init__(
        self, run_dir: Path, config_yaml: str, metadata: dict[str, Any], keep_tasks: int = 0
    ) -> None:
        self.run_dir = Path(run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        write_text(self.run_dir / CONFIG_FILE, config_yaml)
        self.max_steps = schema.max_steps_in(self.run_dir / CONFIG_FILE)
        (self.run_dir / TASKS_TABLE).unlink(missing_ok=True)
        if keep_tasks:
            self._truncate_log(keep_tasks)
        else:
            (self.run_dir / TASKS_LOG).unlink(missing_ok=True)
        self.metadata = {**metadata, "status": STATUS_RUNNING}
        self._write_metadata()
        self._log = open(self.run_dir / TASKS_LOG, "a", encoding="utf-8")

    def update_metadata(self, **values: Any) -> None:
        self.metadata.update(values)
        self._write_metadata()

    def append(self, record: TaskRecord) -> None:
        self._log.write(json.dumps(asdict(record)) + "\n")
        self._log.flush()
        os.fsync(self._log.fileno())

    def finish(self, status: str = STATUS_COMPLETE, **values: Any) -> pd.DataFrame:
        self._log.close()
        tasks = read_task_log(self.run_dir)
        self._refuse_a_broken_table(tasks)
        write_parquet(tasks, self.run_dir / TASKS_TABLE)
        n_diverged = int(tasks.diverged.sum())
        self.update_metadata(
            status=status,
            n_tasks=len(tasks),
            n_diverged=n_diverged,
            input_saturation=run_saturation(tasks),
            **values,
        )
        return tasks

    def _truncate_log(self, keep: int) -> None:
        log = self.run_dir / TASKS_LOG
        whole = [line + "\n" for line in task_lines(log)[:keep]]
        if len(whole) < keep:
            raise DamagedRecord(
                f"{log} holds {len(whole)} finished tasks but the checkpoint {keep}; "
                "rerun with checkpoint.resume=false (or force=true) to start this run over"
            )
        kept = pd.DataFrame([json.loads(line) for line in whole], columns=list(TASK_COLUMNS))
        self._refuse_a_broken_table(kept)
        partial = log.with_name(log.name + ".tmp")
        with open(partial, "w", encoding="utf-8") as file:
            file.writelines(whole)
            file.flush()
            os.fsync(file.fileno())
        partial.replace(log)

    def _refuse_a_broken_table(self, tasks: pd.DataFrame) -> None:
        """DamagedRecord (one line) if the task log's rows break the record's schema: a
        repeated or missing task, a NaN or out-of-range step, phases out of order."""
        problem = schema.table_problem(tasks, self.max_steps)
        if problem is not None:
            raise DamagedRecord(
                f"{self.run_dir / TASKS_LOG}: {problem}; repair that line and rerun, or rerun "
                "with force=true to start the run over"
            )

    def _write_metadata(self) -> None:
        write_metadata(self.run_dir, self.metadata)


def write_metadata(run_dir: Path, metadata: dict[str, Any]) -> None:
    """Write ``metadata.json`` atomically."""
    write_text(Path(run_dir) / METADATA_FILE, json.dumps(metadata, indent=2, default=str))
