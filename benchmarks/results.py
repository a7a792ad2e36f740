"""Where the benchmark scripts write what they measured: ``benchmarks/results/``.

Each benchmark writes one Markdown file, ``<name>.md``: a header naming the machine
(CPU model, cores, caches, memory), the date, the commit (and whether the tree was
dirty), numba's thread count and how much CPU other processes used while it measured
(from ``/proc/stat`` less the benchmark's own CPU time), then the benchmark's own
tables. The docs' speed page includes these files as they are (``docs/hooks.py``), so
every timing in the docs comes from a committed measurement;
a rerun on another machine writes ``<name>.<host>.md`` beside them with ``--host``.
"""

from __future__ import annotations

import contextlib
import datetime
import os
import platform
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import numba

RESULTS_DIR = Path(__file__).resolve().parent / "results"
REPOSITORY = Path(__file__).resolve().parents[1]


@contextlib.contextmanager
def head_checkout(prefix: str) -> Iterator[tuple[Path, Path]]:
    """(work, checkout): a new temporary folder ``work`` and, in it, a git worktree of
    the commit at hand (``work / "checkout"``, its committed records included); both
    removed on leaving, whatever happened inside."""
    work = Path(tempfile.mkdtemp(prefix=prefix))
    checkout = work / "checkout"
    subprocess.run(["git", "worktree", "add", "--detach", str(checkout), "HEAD"],
                   cwd=REPOSITORY, check=True, capture_output=True)  # fmt: skip
    try:
        yield work, checkout
    finally:
        subprocess.run(["git", "worktree", "remove", "--force", str(checkout)], cwd=REPOSITORY,
                       capture_output=True)  # fmt: skip
        shutil.rmtree(work, ignore_errors=True)


def _lscpu() -> dict[str, str]:
    try:
        text = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return {}
    fields = {}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        fields[key.strip()] = value.strip()
    return fields


def _git(*args: str) -> str:
    try:
        done = subprocess.run(
            ["git", *args], cwd=REPOSITORY, capture_output=True, text=True, check=True
        )
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return done.stdout.strip()


def _busy_seconds() -> float:
    """CPU seconds all processes have used since boot (``/proc/stat``'s first line)."""
    with open("/proc/stat") as stat:
        fields = stat.readline().split()[1:]
    user, nice, system, _idle, _iowait, irq, softirq, steal = (int(v) for v in fields[:8])
    return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")


def _own_seconds() -> float:
    """CPU seconds this process and its finished children have used."""
    times = os.times()
    return times.user + times.system + times.children_user + times.children_system


def _memory_gib() -> float:
    with open("/proc/meminfo") as meminfo:
        kib = int(meminfo.readline().split()[1])
    return kib / 2**20


class Recorder:
    """Collects a benchmark's tables and writes them with the machine's facts.

    Create it before measuring and call :meth:`write` after: the header gives the share
    of the machine's CPU time that other processes used in between, and names the
    machine busy above ``busy_share`` (then the numbers mean less).
    """

    def __init__(self, name: str, command: str, busy_share: float = 0.05) -> None:
        self.name = name
        self.command = command
        self.busy_share = busy_share
        self.started = datetime.datetime.now(datetime.UTC)
        self._clock = time.monotonic()
        self._busy, self._own = _busy_seconds(), _own_seconds()
        self.sections: list[str] = []

    def add(self, text: str) -> None:
        """One block of Markdown (a table with its caption), printed as it is added."""
        print(text, flush=True)
        self.sections.append(text.rstrip() + "\n")

    def header(self) -> str:
        cpu = _lscpu()
        elapsed = time.monotonic() - self._clock
        others = (_busy_seconds() - self._busy) - (_own_seconds() - self._own)
        share = max(others, 0.0) / (elapsed * (os.cpu_count() or 1))
        caches = ", ".join(
            f"{level} {cpu[key]}"
            for level, key in (("L1d", "L1d cache"), ("L2", "L2 cache"), ("L3", "L3 cache"))
            if key in cpu
        )
        # the measured code: the package and the scripts, not the results being written
        dirty = _git("status", "--porcelain", "--", "src", "benchmarks", ":!benchmarks/results")
        dirty = dirty not in ("", "unknown")
        lines = [
            f"- machine: {cpu.get('Model name', platform.processor())}, "
            f"{os.cpu_count()} cores, {caches}, {_memory_gib():.0f} GiB",
            f"- date: {self.started:%Y-%m-%d %H:%M} UTC",
            f"- commit: {_git('rev-parse', '--short', 'HEAD')}"
            + (" (with uncommitted changes)" if dirty else ""),
            f"- numba threads: {numba.get_num_threads()}",
            f"- other processes' CPU use while measuring: {100 * share:.1f}% of "
            f"{os.cpu_count()} cores over {elapsed / 60:.1f} min"
            + (" (a busy machine)" if share > self.busy_share else " (idle)"),
            f"- command: `{self.command}`",
        ]
        return "\n".join(lines) + "\n"

    def write(self, host: str | None = None) -> Path:
        RESULTS_DIR.mkdir(exist_ok=True)
        path = RESULTS_DIR / (f"{self.name}.{host}.md" if host else f"{self.name}.md")
        text = self.header() + "\n" + "\n".join(self.sections)
        path.write_text(text)
        print(f"wrote {path}")
        return path
