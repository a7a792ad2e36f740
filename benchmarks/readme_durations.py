"""How long the README's first steps take: the suite, the smoke run and the small sweep
(by hand, on an idle machine, never in CI).

    python benchmarks/readme_durations.py               # -> benchmarks/results/readme_durations.md
    python benchmarks/readme_durations.py --host zen5   # -> readme_durations.zen5.md

Each step is the README's own command, run as a process in a checkout of the commit at
hand (a git worktree in a temporary folder), with a fresh results root, numba's cache in
the temporary folder (cold: the first run compiles the fused kernel) and no
``PYTHONPATH`` beyond the checkout's ``src`` (the parsed-record cache, ``NEUROARM_CACHE``,
empty too). ``make figures``' times are
``figures_timings.py``'s. The steps and their rows are
:data:`neuroarm.benchmarking.durations.STEPS`, which the README's ``durations`` block
reads back.

Writes ``benchmarks/results/readme_durations.md`` (``--host``: ``.<host>.md``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder, head_checkout

from neuroarm.benchmarking.durations import STEPS


def timed(checkout: Path, work: Path, command: str) -> float:
    """Wall seconds of ``command`` run in ``checkout``; it must exit 0. The runs write to
    ``work/results`` and numba caches in ``work/numba``."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env |= {
        "PYTHONPATH": str(checkout / "src"),
        "NUMBA_CACHE_DIR": str(work / "numba"),
        "NEUROARM_CACHE": str(work / "cache"),
    }
    argv = [sys.executable, *command.split()[1:]]
    if "reproduce/run.py" in command:
        argv.append(f"results_root={work / 'results'}")
    started = time.perf_counter()
    done = subprocess.run(argv, cwd=checkout, env=env, capture_output=True, text=True)
    seconds = time.perf_counter() - started
    if done.returncode != 0:
        tail = (done.stdout + done.stderr)[-2000:]
        raise SystemExit(f"{command} failed ({done.returncode}):\n{tail}")
    return seconds


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host", help="write readme_durations.<host>.md")
    args = parser.parse_args()
    command = "python benchmarks/readme_durations.py " + " ".join(sys.argv[1:])
    recorder = Recorder("readme_durations", command.strip())
    rows = ["| step | command | wall [s] |", "|---|---|---:|"]
    with head_checkout("neuroarm-durations-") as (work, checkout):
        for name, step in STEPS:
            rows.append(f"| {name} | `{step}` | {timed(checkout, work, step):.1f} |")
    recorder.add(
        "The README's commands, each one process in a checkout of this commit (the runs "
        "into an empty results root, numba's cache empty at the start); each wall time "
        "includes the process's start.\n\n" + "\n".join(rows)
    )
    recorder.write(args.host)
    return 0


if __name__ == "__main__":
    sys.exit(main())
