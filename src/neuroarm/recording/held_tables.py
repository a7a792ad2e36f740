"""Task tables held once per content in a process, and kept across processes in a form
that unpickles fast.

A study reads each record several times. Unpickling a kept table takes ~2 ms, nearly all
of it its thousand ``target_xyz`` arrays; copying a held one ~0.15 ms. So a table is kept
(:mod:`neuroarm.recording.parsed_cache`) packed, its array column stacked into one array
(:func:`packed`), held unpacked in this process by its key, and each reader gets a copy
(:func:`copy_of`). A copy shares the cells' arrays, which are read-only, so no reader can
change another's.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd

from neuroarm.recording import parsed_cache

KIND = "tasks"  # <CACHE>/tasks/<key>.pkl
# at most this many tables are held (the one held longest leaves first); ~250 kB each,
# so every committed record fits
TABLES_HELD = 4096
Packed = tuple[pd.DataFrame, list[str], dict[str, np.ndarray]]
_TABLES: dict[str, pd.DataFrame] = {}


def holds(key: str) -> bool:
    """Whether the table kept by ``key`` is held in this process."""
    return key in _TABLES


def hold(key: str, parse: Callable[[], pd.DataFrame]) -> None:
    """Hold the table kept by ``key``: read from the cache, else ``parse()`` and keep it
    (``parse`` raising holds and keeps nothing)."""
    table = unpacked(parsed_cache.kept(KIND, key, lambda: packed(parse())))
    if len(_TABLES) >= TABLES_HELD:
        _TABLES.pop(next(iter(_TABLES)))
    _TABLES[key] = table


def copy_of(key: str) -> pd.DataFrame:
    """A copy of the held table ``key`` (KeyError where none is held)."""
    return _TABLES[key].copy()


def packed(tasks: pd.DataFrame) -> Packed:
    """``tasks`` as it is kept: each object column whose cells are arrays of one shape
    and dtype (``target_xyz``) as one stacked array; (the other columns, the column
    order, column -> stacked array)."""
    stacked = {}
    for column in [c for c in tasks.columns if tasks[c].dtype == object]:
        array = stacked_cells(tasks[column].tolist())
        if array is not None:
            stacked[column] = array
    return tasks.drop(columns=list(stacked)), list(tasks.columns), stacked


def stacked_cells(values: list[object]) -> np.ndarray | None:
    """A column's cells as one array (one row per cell) where every cell is an array of
    one shape and dtype (``target_xyz``); None otherwise (or for no cells)."""
    kinds = {(v.shape, v.dtype.str) if isinstance(v, np.ndarray) else None for v in values}
    if values and len(kinds) == 1 and None not in kinds:
        return np.stack(values)
    return None


def unpacked(kept: Packed) -> pd.DataFrame:
    """The table :func:`packed` kept, each stacked column's cells its rows again,
    read-only."""
    plain, order, stacked = kept
    columns = {}
    for column, array in stacked.items():
        array.flags.writeable = False
        columns[column] = pd.Series(list(array), index=plain.index, dtype=object)
    return plain.assign(**columns)[order] if stacked else plain
