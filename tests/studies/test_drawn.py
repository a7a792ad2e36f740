"""Figures kept by what they are drawn from (neuroarm.studies.common.drawn): a kept figure
is the same bytes as a fresh drawing, and a changed argument, style or drawing code
draws anew."""

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import pandas as pd
import pytest

from neuroarm.recording import parsed_cache
from neuroarm.studies.common import drawn as module
from neuroarm.studies.common.drawn import drawn
from neuroarm.viz import figures

CALLS: list[str] = []


def bars(frame: pd.DataFrame, title: str) -> plt.Figure:
    CALLS.append(title)
    figure, ax = plt.subplots(figsize=(3, 2))
    ax.bar(frame.name, frame.value)
    ax.set_title(title)
    return figure


FRAME = pd.DataFrame({"name": ["a", "b"], "value": [1.0, 2.0]})


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setattr(parsed_cache, "MEASURES", tmp_path / "measures")
    figures.set_style()
    CALLS.clear()


def test_a_kept_figure_is_the_bytes_of_a_fresh_drawing(tmp_path):
    fresh = figures.save(bars(FRAME, "t"), tmp_path / "fresh", "f")
    cold = drawn(tmp_path / "cold", "f", bars, FRAME, "t")
    warm = drawn(tmp_path / "warm", "f", bars, FRAME.copy(), title="t")
    assert CALLS == ["t", "t"]  # the fresh drawing and the cold one; the warm is kept
    for paths in (cold, warm):
        assert [p.name for p in paths] == ["f.png", "f.pdf"]
        assert [p.read_bytes() for p in paths] == [p.read_bytes() for p in fresh]


@pytest.mark.parametrize(
    "change",
    [
        lambda: (FRAME.assign(value=[1.0, 2.5]), "t"),  # a value drawn
        lambda: (FRAME, "another title"),  # a label
    ],
)
def test_a_changed_argument_draws_anew(tmp_path, change):
    drawn(tmp_path, "f", bars, FRAME, "t")
    drawn(tmp_path, "f", bars, *change())
    assert len(CALLS) == 2


def test_another_style_draws_anew(tmp_path):
    drawn(tmp_path, "f", bars, FRAME, "t", formats=("png",))
    with matplotlib.rc_context({"axes.grid": False, "font.size": 14}):
        drawn(tmp_path, "f", bars, FRAME, "t", formats=("png",))
    assert len(CALLS) == 2


def test_changed_drawing_code_draws_anew(tmp_path, monkeypatch):
    drawn(tmp_path, "f", bars, FRAME, "t", formats=("png",))
    real = module.code_digests
    edited = {"src/neuroarm/viz/figures.py": "another version"}
    monkeypatch.setattr(module, "code_digests", lambda name: {**real(name), **edited})
    module._code.cache_clear()
    try:
        drawn(tmp_path, "f", bars, FRAME, "t", formats=("png",))
    finally:
        module._code.cache_clear()
    assert len(CALLS) == 2


def test_a_drawing_from_a_file_is_refused_before_it_is_drawn(tmp_path):
    with pytest.raises(TypeError, match="PosixPath has no content digest"):
        drawn(tmp_path, "f", bars, Path("runs/some_record"), "t")
    assert CALLS == []
