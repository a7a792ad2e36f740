"""Ctrl-C while an entry script loads its libraries: one line and status 130.

Imported by the entry scripts before anything heavy, so it imports nothing but ``sys``.
"""

from __future__ import annotations

import sys

EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report it


def was_interrupted(error: BaseException | None) -> bool:
    """Whether ``error`` is a Ctrl-C, or was raised while handling one: an extension
    module interrupted mid-import (numba's) raises ImportError in its place."""
    while error is not None:
        if isinstance(error, KeyboardInterrupt):
            return True
        error = error.__context__
    return False


def exit_if_interrupted(error: BaseException) -> None:
    """Exit with one line and status 130 if ``error`` comes from a Ctrl-C; else return."""
    if was_interrupted(error):
        print("neuroarm: interrupted while starting; nothing was run", file=sys.stderr)
        sys.exit(EXIT_INTERRUPTED)
