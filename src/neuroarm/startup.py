"""Ctrl-C while an entry script starts: one line and status 130, whatever was loading.

Until the work begins (while the libraries load and Hydra composes the config) nothing
has run, so nothing is lost by leaving at once, and leaving at once is the only reliable
way out: a ``KeyboardInterrupt`` raised inside a library that is loading or composing
comes out as some other error or as noise at exit (a ``ctypes.ArgumentError`` from
OpenGL's loader, an ``ImportError`` from numba's extension modules, an OmegaConf
composition error from Hydra, a finalizer's "Exception ignored" from llvmlite).

So an entry script calls :func:`leave_at_ctrl_c` before it imports anything heavy, and
:func:`interrupt_at_ctrl_c` once its work begins, which gives Ctrl-C back to Python's
``KeyboardInterrupt`` so that a run stops between tasks and keeps the finished ones.

This module imports nothing but the standard library's lightest modules.
"""

from __future__ import annotations

import os
import signal
import sys

EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report it
STARTING_LINE = "neuroarm: interrupted while starting; nothing was run\n"


def _leave(signum: int, frame: object) -> None:
    sys.stderr.write(STARTING_LINE)
    sys.stderr.flush()
    os._exit(EXIT_INTERRUPTED)  # no finalizers, no half-raised exceptions


def leave_at_ctrl_c() -> None:
    """From now on Ctrl-C (SIGINT) prints one line and ends the process with status 130."""
    signal.signal(signal.SIGINT, _leave)


_interrupted = False  # a Ctrl-C has raised KeyboardInterrupt in this process


def _interrupt(signum: int, frame: object) -> None:
    global _interrupted
    _interrupted = True
    signal.default_int_handler(signum, frame)


def _quiet_after_interrupt(unraisable: object) -> None:
    """``sys.unraisablehook``: silent once a Ctrl-C has been raised, Python's otherwise.

    A ``KeyboardInterrupt`` raised inside a constructor (llvmlite's, while numba compiles
    the first step) leaves an object whose finalizer then fails, and Python prints that
    as "Exception ignored in ... Traceback" beside the one line the interrupt gives."""
    if not _interrupted:
        sys.__unraisablehook__(unraisable)


def interrupt_at_ctrl_c() -> None:
    """From now on Ctrl-C raises ``KeyboardInterrupt`` again, as Python's default does;
    the finalizers it leaves half-built stay quiet (:func:`_quiet_after_interrupt`)."""
    signal.signal(signal.SIGINT, _interrupt)
    sys.unraisablehook = _quiet_after_interrupt


def was_interrupted(error: BaseException | None) -> bool:
    """Whether ``error`` is a Ctrl-C, or was raised while handling one: an extension
    module interrupted mid-import (numba's, imported lazily during a run) raises
    ImportError in its place."""
    while error is not None:
        if isinstance(error, KeyboardInterrupt):
            return True
        error = error.__context__
    return False
