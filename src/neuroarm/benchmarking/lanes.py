"""Runs per hour on this machine: two one-thread runs side by side, or one run at a time.

A sweep can use the machine's cores two ways: as lanes (``hydra/launcher=joblib
hydra.launcher.n_jobs=2 adaptation.threads=1``: two runs at once, each on one core), or
as threads (the basic launcher: one run at a time, its network on ``adaptation.threads``
threads, ``null`` = all cores or 1, whichever steps faster). Which gives more finished
runs per hour depends on the machine, so it is measured:

    runs per hour of a block = runs in the block / (its last finish - its first start) [h]

A *block* is ``n`` whole runs, each a fresh ``reproduce/run.py`` process (imports, build,
calibration and every task included, as a sweep runs them), all in a new results root so
none is reused. The two modes run the same seeds in turn, block by block; the thread
count does not change a run's results (``config/digest.py``), so the two modes of one
block compute the same tasks and differ only in how the cores are used.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

LANES = "two lanes (1 thread each)"
ONE_AT_A_TIME = "one at a time (threads null)"
MODES = (LANES, ONE_AT_A_TIME)


@dataclass(frozen=True)
class Block:
    """One block's measurement: the mode, its seeds and its span [s]."""

    mode: str
    seeds: tuple[int, ...]
    span_s: float

    @property
    def runs_per_hour(self) -> float:
        """Finished runs per hour: ``len(seeds) / span_s * 3600``."""
        return len(self.seeds) / self.span_s * 3600.0


def _run(
    script: Path, seed: int, root: Path, threads: str, overrides: list[str]
) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(script), f"seed={seed}", f"results_root={root}",
         "record.plots=false", "progress=off", f"adaptation.threads={threads}", *overrides],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def _finish(process: subprocess.Popen) -> None:
    _, errors = process.communicate()
    if process.returncode != 0:
        raise RuntimeError(f"a benchmark run failed ({process.returncode}): {errors.strip()}")


def run_block(
    script: Path, mode: str, seeds: tuple[int, ...], root: Path, overrides: list[str]
) -> Block:
    """Run ``seeds`` (one run each of ``script``, ``reproduce/run.py``, into ``root``) in
    ``mode`` and time the block.

    Lanes: two processes at a time, each taking the next seed as soon as its last run
    ends. One at a time: each run after the last."""
    start = time.monotonic()
    if mode == ONE_AT_A_TIME:
        for seed in seeds:
            _finish(_run(script, seed, root, "null", overrides))
    elif mode == LANES:
        waiting, running = list(seeds), []
        while waiting or running:
            while waiting and len(running) < 2:
                running.append(_run(script, waiting.pop(0), root, "1", overrides))
            time.sleep(0.2)
            for process in [p for p in running if p.poll() is not None]:
                running.remove(process)
                _finish(process)
    else:
        raise ValueError(f"mode {mode!r}: one of {MODES}")
    return Block(mode, seeds, time.monotonic() - start)


def lanes_table(blocks: list[Block]) -> str:
    """The blocks as a Markdown table, then each mode's median runs per hour and the
    lanes' median over one-at-a-time's (a ratio above 1: the lanes finish more runs)."""
    lines = [
        "| block | mode | seeds | span [min] | runs per hour |",
        "|---|---|---|---|---|",
    ]
    for k, block in enumerate(blocks):
        seeds = ", ".join(str(s) for s in block.seeds)
        lines.append(f"| {k} | {block.mode} | {seeds} | {block.span_s / 60:.2f} | "
                     f"{block.runs_per_hour:.1f} |")  # fmt: skip
    medians = {
        mode: statistics.median(b.runs_per_hour for b in blocks if b.mode == mode)
        for mode in MODES
        if any(b.mode == mode for b in blocks)
    }
    lines.append("")
    for mode, median in medians.items():
        lines.append(f"- {mode}: median {median:.1f} runs per hour")
    if len(medians) == len(MODES):
        ratio = medians[LANES] / medians[ONE_AT_A_TIME]
        faster = LANES if ratio > 1 else ONE_AT_A_TIME
        lines.append(f"- two lanes against one at a time: {ratio:.2f}x; faster here: {faster}")
    return "\n".join(lines) + "\n"
