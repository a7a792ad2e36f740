"""A study's figures, drawn once per content and kept across processes.

Drawing is most of what ``make figures`` spends: laying out the ticks and text of some
sixty figures and writing each as PNG and PDF. A figure's files are a function of what it
is drawn from alone (the drawing function's arguments: frames, labels, numbers), of the
code that draws it, of matplotlib's style and of the libraries' versions. So
:func:`drawn` keeps each figure's bytes under
:data:`neuroarm.recording.parsed_cache.MEASURES` as one pickle named by the SHA-256 of all
of them (:func:`figure_key`), and writes the kept bytes where the same drawing is asked
for again. A changed frame, a changed title, an edited drawing module (or any module it
imports), another style or another matplotlib draws anew; nothing is invalidated by
hand, and the folder can be deleted at any time.

The kept bytes are the ones the drawing gave: Agg's PNG and a PDF without a creation
date are the same bytes for the same drawing, so a warm run writes what a cold one
writes (tested). A drawing function must draw from its arguments only; one that reads a
file would be kept by its arguments and not by the file, so the arguments' digest
(:func:`~neuroarm.studies.common.kept.content_digest`) refuses anything that is not data
(a path, a record's handle).
"""

from __future__ import annotations

import inspect
import json
import tempfile
from collections.abc import Callable
from functools import cache
from importlib.metadata import version
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.pyplot as plt

from neuroarm.recording import parsed_cache
from neuroarm.recording.atomic_files import write_bytes
from neuroarm.studies.common.kept import content_digest
from neuroarm.studies.sources import code_digests
from neuroarm.viz import figures

LIBRARIES = ("matplotlib", "seaborn", "numpy", "pandas", "pillow")
KIND = "figures"  # <MEASURES>/figures/<key>.pkl: format -> the file's bytes
# the style keys that do not change a file's bytes (which backend the process chose)
NOT_STYLE = ("backend", "backend_fallback", "interactive")


def drawn(
    out_dir: Path,
    name: str,
    draw: Callable[..., plt.Figure],
    *args: Any,
    formats: tuple[str, ...] = ("png", "pdf"),
    **kwargs: Any,
) -> list[Path]:
    """``draw(*args, **kwargs)`` saved as ``out_dir/name.<format>`` for each format
    (:func:`~neuroarm.viz.figures.save`), or the same files' bytes kept from an earlier
    drawing of the same content (:func:`figure_key`); the paths written."""
    key = figure_key(draw, args, kwargs, formats)
    files = parsed_cache.kept(
        KIND, key, lambda: _drawn_bytes(draw, args, kwargs, formats), root=parsed_cache.MEASURES
    )
    return [write_bytes(out_dir / f"{name}.{fmt}", files[fmt]) for fmt in formats]


def figure_key(
    draw: Callable[..., plt.Figure],
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
    formats: tuple[str, ...],
) -> str:
    """The SHA-256 of everything a figure's bytes depend on: the drawing function's name,
    the code of its module and of this one (each with every ``neuroarm`` module it
    imports: :func:`~neuroarm.studies.sources.code_digests`), matplotlib's style (its
    ``rcParams`` but the backend's), :data:`LIBRARIES`' versions, the formats and the
    arguments' content, each by its parameter's name (so a value passed by position or
    by name, or left to its default, is one drawing). TypeError where an argument is not
    data."""
    style = sorted((k, repr(v)) for k, v in matplotlib.rcParams.items() if k not in NOT_STYLE)
    bound = inspect.signature(draw).bind(*args, **kwargs)
    bound.apply_defaults()  # f(x, 2) and f(x, y=2) are one drawing
    return content_digest(
        KIND,
        f"{draw.__module__}.{draw.__qualname__}",
        _code(draw.__module__),
        _code(__name__),
        style,
        [f"{name}={version(name)}" for name in LIBRARIES],
        formats,
        dict(bound.arguments),
    )


@cache
def _code(module: str) -> str:
    """A module's code digests as one text, once per process (its source does not change
    while it runs)."""
    return json.dumps(code_digests(module), sort_keys=True)


def _drawn_bytes(
    draw: Callable[..., plt.Figure],
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
    formats: tuple[str, ...],
) -> dict[str, bytes]:
    """The figure drawn and saved in each format: format -> the file's bytes."""
    figure = draw(*args, **kwargs)
    with tempfile.TemporaryDirectory() as folder:
        paths = figures.save(figure, Path(folder), "figure", formats)
        return {path.suffix[1:]: path.read_bytes() for path in paths}
