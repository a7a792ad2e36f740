"""One short string per task table, so two machines compare their tables without copying
them: :func:`tasks_digest`."""

from __future__ import annotations

import hashlib
import math
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.recording.same_tasks import TIMING_COLUMNS, comparable


def _exact_text(value: Any) -> str:
    """A cell as text that names its value exactly: floats in hexadecimal (every bit),
    lists element by element, NaN and missing values as ``nan``."""
    value = comparable(value)
    if isinstance(value, tuple):
        return "(" + ",".join(_exact_text(v) for v in value) + ")"
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (float, np.floating)):
        return "nan" if math.isnan(value) else float(value).hex()
    if value is None or value is pd.NA:
        return "nan"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    return str(value)


def tasks_digest(tasks: pd.DataFrame) -> str:
    """One SHA-256 of a task table, every column but the wall time, each value exactly.

    Two tables of the same code have the same digest exactly where
    :func:`task_differences` finds nothing, so two machines can compare their tables by
    one short string. The hashed text is ``column:value;value;...``, one line per column
    in the table's order (:func:`_exact_text`: a float in hexadecimal, so ``3`` and
    ``3.0`` differ, as the same code never writes both)."""
    lines = [
        f"{column}:" + ";".join(_exact_text(v) for v in tasks[column])
        for column in tasks.columns
        if column not in TIMING_COLUMNS
    ]
    return hashlib.sha256("\n".join(lines).encode()).hexdigest()
