"""A study's results kept by their inputs' content (neuroarm.studies.common.kept): the same
content gives the kept value, any change computes anew, and a cold cache computes the
same value."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from neuroarm.recording import parsed_cache
from neuroarm.studies.common import kept as module
from neuroarm.studies.common.kept import content_digest, kept

FRAME = pd.DataFrame({"x": [1.0, 2.0, 3.0], "run_dir": [Path("a"), Path("b"), Path("c")]})


@pytest.mark.parametrize(
    "changed",
    [
        FRAME.assign(x=[1.0, 2.0, 3.0000001]),  # a value
        FRAME.rename(columns={"x": "y"}),  # a column's name
        FRAME.astype({"x": "float32"}),  # a dtype
        FRAME.set_axis([0, 1, 5]),  # the index
        FRAME.assign(run_dir=[Path("a"), Path("b"), Path("d")]),  # an object column
        FRAME.iloc[::-1],  # the order
    ],
)
def test_any_change_of_a_frame_changes_its_digest(changed):
    assert content_digest(changed) != content_digest(FRAME)


def test_an_array_in_a_cell_counts_by_every_digit():
    # as text both read [0.12345679 0.  0.  ]: a digest of the text would call them equal
    a = pd.DataFrame({"xyz": [np.array([0.123456789, 0.0, 0.0])]})
    b = pd.DataFrame({"xyz": [np.array([0.123456788, 0.0, 0.0])]})
    assert str(a.xyz.iloc[0]) == str(b.xyz.iloc[0])
    assert content_digest(a) != content_digest(b)
    assert content_digest(a) == content_digest(a.copy())


def test_containers_count_by_their_items_and_non_data_is_refused():
    panels = [("A", FRAME), ("B", None)]
    assert content_digest(panels) == content_digest([("A", FRAME.copy()), ("B", None)])
    # a list's repr shows a long frame's first and last rows only: the change is inside
    long = pd.DataFrame({"x": np.arange(100.0)})
    inside = long.assign(x=long.x.where(long.index != 50, -1.0))
    assert repr([long]) == repr([inside])
    assert content_digest([long]) != content_digest([inside])
    assert content_digest(FRAME.x) != content_digest(FRAME.x.rename("y"))
    with pytest.raises(TypeError, match="PosixPath has no content digest"):
        content_digest(Path("runs/some_record"))  # a file's name, not what it holds
    with pytest.raises(TypeError, match="object has no content digest"):
        content_digest([object()])


def test_equal_content_gives_one_digest_and_kinds_stay_apart():
    assert content_digest(FRAME.copy()) == content_digest(FRAME)
    array = np.arange(4.0)
    assert content_digest(array.copy()) == content_digest(array)
    assert content_digest(array) != content_digest(array.astype(np.float32))
    assert content_digest(array) != content_digest(array.reshape(2, 2))
    assert content_digest({"a": 1}) != content_digest({"a": 2})


def test_a_result_is_computed_once_per_content_and_module_source(tmp_path, monkeypatch):
    monkeypatch.setattr(parsed_cache, "MEASURES", tmp_path / "measures")
    source = tmp_path / "study.py"
    source.write_text("x = 1\n")
    calls = []

    def compute():
        calls.append(1)
        return {"value": float(FRAME.x.sum())}

    first = kept("k", compute, (FRAME,), str(source), ("numpy",))
    assert kept("k", compute, (FRAME.copy(),), str(source), ("numpy",)) == first
    assert len(calls) == 1
    kept("k", compute, (FRAME.assign(x=0.0),), str(source), ("numpy",))
    assert len(calls) == 2
    source.write_text("x = 2\n")  # another version of the computing module
    module._code.cache_clear()
    kept("k", compute, (FRAME,), str(source), ("numpy",))
    assert len(calls) == 3
    monkeypatch.setattr(parsed_cache, "MEASURES", tmp_path / "cold")
    assert kept("k", compute, (FRAME,), str(source), ("numpy",)) == first
