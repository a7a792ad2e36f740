"""``force=true`` replaces a record only once the new run has finished.

The new run is made in a staging folder beside the record,
``<experiment>/.<run_name>.replacing/``, and swapped in when it has finished: the old
record moves aside to ``.<run_name>.replaced/``, the staging folder takes its name, and the
old record is deleted. An interrupted forced run therefore leaves the old record whole
(its staging folder is started again by the next ``force=true``). A kill between the
swap's two renames is undone at the next start of that run (:func:`recover`). Folders
whose names start with ``.`` are never records (:func:`neuroarm.recording.listing.record_dirs`).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from neuroarm.recording.lock import remove_if_free
from neuroarm.recording.records import FINAL_STATUSES, TASKS_TABLE, holds_record, read_metadata


def staging_dir(run_dir: Path) -> Path:
    """Where a forced run of ``run_dir`` is made."""
    return run_dir.parent / f".{run_dir.name}.replacing"


def aside_dir(run_dir: Path) -> Path:
    """Where the old record waits, during a swap, to be deleted."""
    return run_dir.parent / f".{run_dir.name}.replaced"


def fresh_staging(run_dir: Path) -> Path:
    """An empty staging folder for a forced run of ``run_dir`` (an interrupted forced
    run's is deleted: a forced run starts over)."""
    staging = staging_dir(run_dir)
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    return staging


def swap_in(staging: Path, run_dir: Path) -> Path:
    """Put the finished run in ``staging`` in the place of the record in ``run_dir``;
    return ``run_dir``."""
    aside = aside_dir(run_dir)
    shutil.rmtree(aside, ignore_errors=True)
    run_dir.rename(aside)
    staging.rename(run_dir)
    shutil.rmtree(aside)
    return run_dir


def recover(run_dir: Path) -> None:
    """Finish or undo a swap that a kill cut between its two renames.

    With the old record aside and ``run_dir`` empty (Hydra makes it before a job starts):
    the staging folder goes in place if its run has finished, else the old record goes
    back. With ``run_dir`` holding a record, the swap had finished and only the aside
    copy is deleted. Nothing is touched while another process holds ``run_dir``.
    """
    aside = aside_dir(run_dir)
    if not aside.is_dir():
        return
    if holds_record(run_dir):
        shutil.rmtree(aside)
        return
    if run_dir.is_dir():
        if not remove_if_free(run_dir):
            return
        try:
            run_dir.rmdir()
        except OSError:  # it holds something after all: leave both as they are
            return
    staging = staging_dir(run_dir)
    (staging if _finished(staging) else aside).rename(run_dir)
    shutil.rmtree(aside, ignore_errors=True)


def _finished(run_dir: Path) -> bool:
    try:
        status = read_metadata(run_dir).get("status")
    except (OSError, ValueError, AttributeError):  # none, or not JSON, or not a mapping
        return False
    return status in FINAL_STATUSES and (run_dir / TASKS_TABLE).is_file()
