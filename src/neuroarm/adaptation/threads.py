"""How many threads the fused kernel uses, chosen from its own step times.

The kernel splits each step over its threads and waits for all of them at the step's
end. On an idle machine two threads halve the step; beside one busy process on two
cores, one of the two threads is often descheduled, and every step waits a scheduler
time slice for it, several times the one-thread step (``benchmarks/results/
busy_machine*.md`` has the measurements). No fixed count is right on both machines, so
:class:`ThreadChooser` measures: it runs blocks of steps, keeps each count's mean time
per step of its latest block, uses the faster count, and probes the other one short
block at a time at intervals that double (from ``first_interval`` blocks) while the
current choice keeps winning, up to ``max_interval`` blocks, so a steady machine pays
little for the probing. A probe is short and can be lucky (beside a busy loop, two
threads sometimes get both cores for a few ms), so a probe's win counts only once a
second short block at the new count confirms it; an unconfirmed win doubles the interval
like a loss. Without that, each lucky probe would reset the interval, and a run beside a
busy loop would keep probing. A machine that gets busy is noticed within a block (the
current count's own time rises), one that gets idle again at the next probe.

The thread count never changes a number: the kernel's blocks and their summation order
are fixed, whatever thread runs them (tested), so the choice is free to follow the
machine.
"""

from __future__ import annotations

import numba


class ThreadChooser:
    """Picks the thread count of each block of steps among ``counts``: blocks of
    ``block_steps`` at the current choice, probes of ``probe_steps`` at another count
    (short, so a probe of a much slower count costs little).

    Call :meth:`record` with each step's wall time [s]; it sets numba's thread count
    (``numba.set_num_threads``) for the steps that follow. ``steps_at`` counts the steps
    run at each count.
    """

    def __init__(
        self,
        counts: tuple[int, ...],
        block_steps: int = 500,
        probe_steps: int = 100,
        first_interval: int = 4,
        max_interval: int = 512,
    ) -> None:
        if not counts or min(counts) < 1:
            raise ValueError(f"ThreadChooser: counts must be >= 1, got {counts}")
        self.counts = tuple(sorted(set(counts), reverse=True))
        self.block_steps = block_steps
        self.probe_steps = probe_steps
        self.steps_at = dict.fromkeys(self.counts, 0)
        self.max_interval = max_interval
        self.step_s: dict[int, float] = {}  # each count's mean step time, latest block
        self.current = self.counts[0]
        self.best = self.current
        self.first_interval = first_interval
        self.interval = first_interval  # blocks between probes
        self._blocks_since_probe = 0
        self._confirming: int | None = None  # the interval before an unconfirmed win
        self._block_s = 0.0
        self._block_n = 0
        numba.set_num_threads(self.current)

    def count_untimed(self) -> None:
        """One step at the current count whose time says nothing of the count: the first
        call of a compiled function in a process compiles it or loads it from numba's
        cache (seconds, not a step). It is counted in ``steps_at``, not timed, so the
        first block does not mistake the compilation for the thread count's cost."""
        self.steps_at[self.current] += 1

    def record(self, seconds: float) -> None:
        """One step took ``seconds``; at a block's end, choose the next block's count."""
        self._block_s += seconds
        self._block_n += 1
        self.steps_at[self.current] += 1
        measured = len(self.step_s) == len(self.counts)
        full = measured and self.current == self.best and self._confirming is None
        if self._block_n < (self.block_steps if full else self.probe_steps):
            return
        self.step_s[self.current] = self._block_s / self._block_n
        self._block_s, self._block_n = 0.0, 0
        self._choose()

    def _choose(self) -> None:
        unmeasured = [c for c in self.counts if c not in self.step_s]
        if unmeasured:  # the first blocks: measure every count once
            self._switch(unmeasured[0])
            return
        fastest = min(self.counts, key=self.step_s.__getitem__)
        if self.current != self.best:  # a probe just ended
            if fastest != self.best:  # won: a second short block at the new count confirms it
                self._confirming = self.interval
            else:
                self.interval = min(2 * self.interval, self.max_interval)
        elif self._confirming is not None:  # the block confirming a probe's win ended
            confirmed = fastest == self.current
            doubled = min(2 * self._confirming, self.max_interval)
            self.interval = self.first_interval if confirmed else doubled
            self._confirming = None
        self.best = fastest
        self._blocks_since_probe += 1
        if self._blocks_since_probe >= self.interval and len(self.counts) > 1:
            self._blocks_since_probe = 0
            others = [c for c in self.counts if c != self.best]
            self._switch(min(others, key=self.step_s.__getitem__))
        else:
            self._switch(self.best)

    def _switch(self, count: int) -> None:
        if count != self.current:
            numba.set_num_threads(count)
            self.current = count
