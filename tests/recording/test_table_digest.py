"""The task table's digest: one string that two machines compare instead of two tables."""

import hashlib

import numpy as np
import pandas as pd

from neuroarm.recording.same_tasks import task_differences
from neuroarm.recording.table_digest import tasks_digest


def _table(final_error: float = 0.015, wall_s: float = 1.5) -> pd.DataFrame:
    return pd.DataFrame({
        "phase": ["train", "test"],
        "task": [0, 1],
        "target_xyz": [[0.5, 0.25, 1.0], [0.125, 0.5, 0.75]],
        "reached": [True, False],
        "final_error": [final_error, np.nan],
        "wall_s": [wall_s, 2.0],
    })  # fmt: skip


def test_the_digest_is_the_hash_of_the_table_written_out_by_hand():
    text = "\n".join([
        "phase:train;test",
        "task:0;1",
        "target_xyz:(0x1.0000000000000p-1,0x1.0000000000000p-2,0x1.0000000000000p+0);"
        "(0x1.0000000000000p-3,0x1.0000000000000p-1,0x1.8000000000000p-1)",
        "reached:True;False",
        f"final_error:{(0.015).hex()};nan",
    ])  # fmt: skip
    assert tasks_digest(_table()) == hashlib.sha256(text.encode()).hexdigest()


def test_the_wall_time_does_not_count_and_the_last_bit_does():
    table = _table()
    assert tasks_digest(_table(wall_s=99.0)) == tasks_digest(table)
    one_ulp = np.nextafter(0.015, 1.0)
    moved = _table(final_error=one_ulp)
    assert task_differences(table, moved)  # the two tables differ ...
    assert tasks_digest(moved) != tasks_digest(table)  # ... and so do their digests
