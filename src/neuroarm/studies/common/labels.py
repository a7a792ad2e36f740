"""How a study's figures and tables name the readings (and the rest) its runs ran under."""

from __future__ import annotations

import pandas as pd

from neuroarm.studies.common.reading_names import map_of_reading
from neuroarm.viz.figures import values_label


def runs_label(frame: pd.DataFrame, columns: dict[str, str]) -> str:
    """What a study's runs (one row each in ``frame``) ran under, for a figure's title:
    :func:`values_label` of each column, under its name in ``columns``; ``reading`` is
    shown with its map (:func:`with_map`), ``precision`` in bits; "not run yet" for no
    runs."""
    if frame.empty:
        return "not run yet"
    shown = {"reading": with_map, "precision": "{} bits".format}
    return ", ".join(
        values_label(name, frame[column].map(shown.get(column, str)))
        for column, name in columns.items()
    )


def with_map(reading: str) -> str:
    """A reading's name with its input map always named (``... / map sct`` where the
    name leaves the spec's map out, :func:`map_of_reading`),
    so a legend tells the maps apart."""
    named = f"map {map_of_reading(reading)}"
    return reading if named in reading.split(" / ") else f"{reading} / {named}"
