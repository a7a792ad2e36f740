"""Whether two runs computed the same tasks: their task tables compared value by value,
every column but the wall time (:func:`task_differences`; :mod:`neuroarm.recording.table_digest`
gives the same answer as one string per table)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd


def comparable(value: Any) -> Any:
    """A table cell as ``==`` compares it: a list or array as a tuple of its values."""
    return tuple(np.asarray(value).tolist()) if isinstance(value, (list, np.ndarray)) else value


TIMING_COLUMNS = ("wall_s",)  # the only task columns that depend on the machine's speed


def task_differences(ours: pd.DataFrame, theirs: pd.DataFrame) -> list[str]:
    """What differs between two runs' task tables, every column but the wall time, each
    value compared exactly (lists such as ``target_xyz`` element by element): one line
    per differing column with its first differing task, or the tables' shapes; empty
    when the two runs computed the same tasks."""
    columns = [c for c in ours.columns if c not in TIMING_COLUMNS]
    if list(ours.columns) != list(theirs.columns) or len(ours) != len(theirs):
        return [f"columns or lengths differ: {list(ours.columns)} x {len(ours)} against "
                f"{list(theirs.columns)} x {len(theirs)}"]  # fmt: skip
    found = []
    for column in columns:
        mine, other = ours[column].map(comparable), theirs[column].map(comparable)
        same = (mine == other) | (mine.isna() & other.isna())
        if not same.all():
            first = int(np.flatnonzero(~same.to_numpy())[0])
            found.append(f"{column}: {int((~same).sum())} tasks differ, the first task {first} "
                         f"({mine.iloc[first]} against {other.iloc[first]})")  # fmt: skip
    return found
