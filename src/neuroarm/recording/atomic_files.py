"""Files written whole or not at all: each goes to ``<name>.tmp`` first and is renamed into
place, so a reader (or a kill mid-write) never sees half a file."""

from __future__ import annotations

from pathlib import Path

import pandas as pd


def write_text(path: Path, text: str) -> Path:
    """Write ``text`` so that a reader (or a kill) never sees half a file; return ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".tmp")
    partial.write_text(text)
    partial.replace(path)
    return path


def write_bytes(path: Path, content: bytes) -> Path:
    """Write ``content`` so that a reader (or a kill) never sees half a file; return ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".tmp")
    partial.write_bytes(content)
    partial.replace(path)
    return path


def write_parquet(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` so that a reader (or a kill) never sees half a file."""
    partial = Path(path).with_name(Path(path).name + ".tmp")
    frame.to_parquet(partial, index=False)
    partial.replace(path)
