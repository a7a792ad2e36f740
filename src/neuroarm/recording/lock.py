"""One process per run directory: an advisory lock the kernel releases however it ends."""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path

LOCK_FILE = ".lock"


class RunInProgress(RuntimeError):
    """Another process is running this run (it holds the run directory's lock)."""


class NotWritable(RuntimeError):
    """The run directory cannot be written (a read-only results_root, a full disk)."""

    @staticmethod
    def line(error: OSError, key: str = "results_root") -> str:
        """One line naming what cannot be written, why, and the key that chooses it."""
        where = error.filename or f"a file under {key}"
        if error.errno in (errno.ENOTDIR, errno.EEXIST):
            where = _first_file_on(Path(where)) if error.filename else where
            return f"{where} is a file, not a directory; choose a {key} that is a directory"
        return f"{where} cannot be written ({error.strerror}); choose a {key} you can write to"


def _first_file_on(path: Path) -> Path:
    """The first folder of ``path``, from its root down, that exists and is not a
    directory (``path`` itself if there is none)."""
    for part in [*reversed(path.parents), path]:
        if part.exists() and not part.is_dir():
            return part
    return path


@contextlib.contextmanager
def run_lock(run_dir: Path) -> Iterator[None]:
    """Hold the run directory for this process, so two never write one run at once.

    An advisory ``flock`` on ``<run_dir>/.lock``; the kernel releases it when the holder
    exits, however it exits, so a killed run never leaves it locked.
    """
    run_dir = Path(run_dir)
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        lock = open(run_dir / LOCK_FILE, "a+", encoding="utf-8")  # closed by the with below
    except OSError as error:
        raise NotWritable(NotWritable.line(error)) from None
    with lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.seek(0)
            holder = lock.read().strip() or "unknown"
            raise RunInProgress(
                f"{run_dir} is being run by another process (pid {holder}); "
                "wait for it or stop it, then rerun to continue"
            ) from None
        lock.truncate(0)
        lock.write(str(os.getpid()))
        lock.flush()
        yield


def remove_if_free(run_dir: Path) -> bool:
    """Remove ``<run_dir>/.lock`` only while holding it: True if it is gone (or was never
    there), False if another process holds it (and so the run directory)."""
    path = Path(run_dir) / LOCK_FILE
    try:
        lock = open(path, "r+", encoding="utf-8")
    except FileNotFoundError:
        return True
    except OSError:
        return False
    with lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return False
        path.unlink(missing_ok=True)  # released as the file closes
    return True
