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

STARTING_LINE = "neuroarm: interrupted while starting; nothing was run\n"


# SIGTERM (what SLURM, timeout and kill send) is handled as Ctrl-C, with its own status
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def exit_status(signum: int) -> int:
    """128 + the signal's number, as shells report a process it ended (130, 143)."""
    return 128 + signum


def _leave(signum: int, frame: object) -> None:
    sys.stderr.write(STARTING_LINE)
    sys.stderr.flush()
    os._exit(exit_status(signum))  # no finalizers, no half-raised exceptions


def leave_at_ctrl_c() -> None:
    """From now on Ctrl-C (SIGINT) or SIGTERM prints one line and ends the process with
    status 130 or 143."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, _leave)


_interrupted: int | None = None  # the signal that raised KeyboardInterrupt in this process


def _interrupt(signum: int, frame: object) -> None:
    global _interrupted
    _interrupted = signum
    raise KeyboardInterrupt


def interrupted_status() -> int:
    """The exit status of the signal that interrupted this process (130 for none seen:
    a KeyboardInterrupt raised otherwise)."""
    return exit_status(_interrupted or signal.SIGINT)


def _quiet_after_interrupt(unraisable: object) -> None:
    """``sys.unraisablehook``: silent once a Ctrl-C has been raised, Python's otherwise.

    A ``KeyboardInterrupt`` raised inside a constructor (llvmlite's, while numba compiles
    the first step) leaves an object whose finalizer then fails, and Python prints that
    as "Exception ignored in ... Traceback" beside the one line the interrupt gives."""
    if _interrupted is None:
        sys.__unraisablehook__(unraisable)


def interrupt_at_ctrl_c() -> None:
    """From now on Ctrl-C raises ``KeyboardInterrupt`` again, as Python's default does;
    the finalizers it leaves half-built stay quiet (:func:`_quiet_after_interrupt`)."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, _interrupt)
    sys.unraisablehook = _quiet_after_interrupt


def leave_now(status: int) -> None:
    """End the process with ``status`` without the interpreter's finalizers, once what it
    wrote is flushed (the standard streams and logging's handlers).

    An interrupt can land while numba compiles (a run's first step) or while a library
    holds native state; the objects it leaves half-built are finalized at exit, and a
    finalizer that crashes turns a clean interrupt into SIGSEGV. Every record file was
    already written whole and fsynced by the time an interrupt reaches the entry point,
    so nothing is lost by skipping them."""
    import logging  # the standard library's; only when leaving

    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed or broken stream: nothing left to flush
            pass
    os._exit(status)


def was_interrupted(error: BaseException | None) -> bool:
    """Whether ``error`` is a Ctrl-C, or was raised while handling one: an extension
    module interrupted mid-import (numba's, imported lazily during a run) raises
    ImportError in its place."""
    while error is not None:
        if isinstance(error, KeyboardInterrupt):
            return True
        error = error.__context__
    return False
