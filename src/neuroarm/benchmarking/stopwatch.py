"""Exclusive wall time of named functions, by wrapping them where their callers find them.

A :class:`Stopwatch` replaces each ``(owner, attribute)`` it is given (a module or a
class, and the function's name on it) by a wrapper that times every call. Calls nest:
when a timed function calls another timed one, the inner call's time counts for the
inner part only, so the parts' exclusive times add up to the outermost call's inclusive
time exactly:

    exclusive(f) = sum over calls of f of (inclusive time - inclusive time of the timed
                   calls made inside it)

A part named in ``whole`` is timed whole: the timed functions it calls are not timed
apart while it runs (a calibration's reaches belong to the calibration).

Wrapping changes no argument and no return value; it adds two ``perf_counter`` calls
per call (well under a microsecond), which is why only per-task and per-run functions
are timed, never a per-step one.
"""

from __future__ import annotations

import functools
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any


class Stopwatch:
    """Times the functions named by ``parts``: part name -> (owner, attribute name);
    the parts in ``whole`` include the timed calls they make. ``clock``: seconds, any
    monotonic clock (``time.perf_counter``)."""

    def __init__(
        self,
        parts: dict[str, tuple[Any, str]],
        whole: tuple[str, ...] = (),
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        unknown = set(whole) - set(parts)
        if unknown:
            raise ValueError(f"whole names parts that are not timed: {sorted(unknown)}")
        self.parts = parts
        self.whole = whole
        self.clock = clock
        self._inside_whole = 0  # open calls of whole parts
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self._inner: list[float] = []  # per open call: the time of timed calls inside it

    def _timed(self, part: str, function: Callable) -> Callable:
        is_whole = part in self.whole

        @functools.wraps(function)
        def timed(*args: Any, **kwargs: Any) -> Any:
            if self._inside_whole:
                return function(*args, **kwargs)
            self._inner.append(0.0)
            self._inside_whole += is_whole
            started = self.clock()
            try:
                return function(*args, **kwargs)
            finally:
                inclusive = self.clock() - started
                self._inside_whole -= is_whole
                inner = self._inner.pop()
                self.seconds[part] += inclusive - inner
                self.calls[part] += 1
                if self._inner:
                    self._inner[-1] += inclusive

        return timed

    @contextmanager
    def running(self) -> Iterator[Stopwatch]:
        """Every named function wrapped inside the block, restored after it."""
        originals = {part: getattr(owner, name) for part, (owner, name) in self.parts.items()}
        try:
            for part, (owner, name) in self.parts.items():
                setattr(owner, name, self._timed(part, originals[part]))
            yield self
        finally:
            for part, (owner, name) in self.parts.items():
                setattr(owner, name, originals[part])
