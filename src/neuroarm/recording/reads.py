"""What a piece of analysis read of the run records, so that whether its outputs are still
what the records give can be told later without computing them again.

Inside ``with logged() as log:``, every record file read through :mod:`neuroarm.recording.records`
(a ``metadata.json``, ``config.yaml`` or task table) is noted with the SHA-256 of its bytes,
and every folder of records listed (the experiments under a results root, the runs of an
experiment) with the names it held. A new record in a listed folder, a removed one or an
edited file then changes what the log would hold; outside a ``logged`` block nothing is
noted. Logs nest: a file read inside two blocks is noted in both.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path


@dataclass(eq=False)  # logs are told apart by identity (nested ones may be equal)
class ReadLog:
    """``files``: path -> SHA-256 of its bytes; ``listings``: folder -> the sorted names of
    the folders it held. Paths are relative to the working directory where they lie under
    it (as ``make figures`` is run from the repository), else absolute."""

    files: dict[str, str] = field(default_factory=dict)
    listings: dict[str, list[str]] = field(default_factory=dict)

    def merged(self, other: ReadLog) -> ReadLog:
        return ReadLog({**self.files, **other.files}, {**self.listings, **other.listings})


_ACTIVE: list[ReadLog] = []


@contextmanager
def logged() -> Iterator[ReadLog]:
    """Note every record read and folder listed until the block ends."""
    log = ReadLog()
    _ACTIVE.append(log)
    try:
        yield log
    finally:
        _ACTIVE.remove(log)


def noting() -> bool:
    """Whether a :func:`logged` block is open (so a reader need not hash for nothing)."""
    return bool(_ACTIVE)


def note_file(path: Path, content: bytes | None = None, digest: str | None = None) -> None:
    """Note ``path`` as read; ``content`` (its bytes) or ``digest`` (their SHA-256), where
    the reader already holds them."""
    if not _ACTIVE:
        return
    name = shown(path)
    if all(name in log.files for log in _ACTIVE):
        return
    if digest is None:
        digest = hashlib.sha256(Path(path).read_bytes() if content is None else content).hexdigest()
    for log in _ACTIVE:
        log.files[name] = digest


def note_listing(folder: Path, names: Iterable[str]) -> None:
    """Note that ``folder`` was listed and held the folders ``names``."""
    if not _ACTIVE:
        return
    held = sorted(names)
    for log in _ACTIVE:
        log.listings[shown(folder)] = held


def shown(path: Path) -> str:
    """``path`` relative to the working directory where it lies under it, else absolute."""
    return _shown(str(path), os.getcwd())


@cache
def _shown(path: str, cwd: str) -> str:
    absolute = Path(os.path.abspath(os.path.join(cwd, path)))
    try:
        return absolute.relative_to(cwd).as_posix()
    except ValueError:
        return absolute.as_posix()


def listed(folder: Path) -> list[str]:
    """The names of the record folders ``folder`` holds now, as :func:`note_listing` notes
    them (hidden folders are never records)."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    return sorted(p.name for p in folder.iterdir() if p.is_dir() and not p.name.startswith("."))


def digest_now(path: Path) -> str:
    """The SHA-256 of ``path``'s bytes, hashed once per version of the file in a process
    (its size and modification time): a study reads most records several times.
    OSError where it cannot be read."""
    stat = os.stat(path)
    return _digest(os.path.abspath(path), stat.st_size, stat.st_mtime_ns)


@cache
def _digest(path: str, size: int, mtime_ns: int) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def digest_of(path: Path) -> str | None:
    """The SHA-256 of ``path``'s bytes now, or None where it is gone."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None
