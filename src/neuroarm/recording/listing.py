"""How later stages find the run records under a results root: the record folders, and
one row per record with its metadata. Each folder listed is noted by
:mod:`neuroarm.recording.reads` with the names it held."""

from __future__ import annotations

import logging
from pathlib import Path

import pandas as pd

from neuroarm.recording import reads
from neuroarm.recording.records import METADATA_FILE, read_metadata

logger = logging.getLogger(__name__)


def record_dirs(results_root: Path, experiment: str | None = None) -> list[Path]:
    """Every ``<experiment>/<run>/`` folder under ``results_root`` (optionally one
    experiment's), in path order; a folder whose name starts with ``.`` is none."""
    if experiment:
        folders = [Path(results_root) / experiment]
    else:
        folders = [Path(results_root) / name for name in reads.listed(results_root)]
        reads.note_listing(Path(results_root), [folder.name for folder in folders])
    found = []
    for folder in folders:
        names = reads.listed(folder)
        reads.note_listing(folder, names)
        found += [folder / name for name in names]
    return sorted(found)


def find_runs(results_root: Path, experiment: str | None = None) -> pd.DataFrame:
    """One row per run under ``results_root`` (optionally one experiment's), in path order.

    Columns: experiment, run_name, run_dir, status, plus the metadata's flat summary.
    The rows are made once per set of metadata files and their contents in a process
    (a study lists its records several times); each call gives its own copy and notes
    every file as read."""
    paths = [d / METADATA_FILE for d in record_dirs(results_root, experiment)]
    present = []
    for path in paths:
        if not path.is_file():
            continue
        try:
            present.append((path, reads.digest_now(path)))
        except OSError as error:
            logger.warning("skipping %s: its metadata.json cannot be read (%s)", path.parent, error)
    for path, digest in present:
        reads.note_file(path, digest=digest)
    key = tuple((str(path), digest) for path, digest in present)
    if key not in _FOUND:
        if len(_FOUND) >= LISTINGS_HELD:
            _FOUND.pop(next(iter(_FOUND)))  # the one held longest
        _FOUND[key] = _rows([path for path, _ in present])
    return _FOUND[key].copy()


# find_runs' rows per set of metadata files it read (their paths and digests): at most
# LISTINGS_HELD sets (a results root's, and each of its experiments')
_FOUND: dict[tuple[tuple[str, str], ...], pd.DataFrame] = {}
LISTINGS_HELD = 64


def _rows(paths: list[Path]) -> pd.DataFrame:
    rows = []
    for path in paths:
        try:
            meta = read_metadata(path.parent)
        except (OSError, ValueError) as error:  # JSONDecodeError is a ValueError
            logger.warning("skipping %s: its metadata.json cannot be read (%s)", path.parent, error)
            continue
        rows.append(
            {
                "experiment": path.parent.parent.name,
                "run_name": path.parent.name,
                "run_dir": path.parent,
                **{k: v for k, v in meta.items() if not isinstance(v, dict | list)},
            }
        )
    return pd.DataFrame(rows)
