"""How long ``make figures`` takes in the four cases a researcher meets (by hand, never
in CI).

    python benchmarks/figures_timings.py               # -> benchmarks/results/figures_timings.md
    python benchmarks/figures_timings.py --host zen5   # -> figures_timings.zen5.md
    python benchmarks/figures_timings.py --outputs precision learning   # those studies only

It runs in a checkout of the commit at hand (a git worktree in a temporary folder, with
the committed records of ``runs/``), into a fresh output folder and with an empty cache
(``NEUROARM_CACHE`` in a temporary folder), each case as its own
``python analysis/make_figures.py results_root=runs`` process, as ``make figures`` runs it
(two studies at a time, the default ``jobs``):

1. cold: every study written with nothing cached, one record held back (a clean
   checkout's first ``make figures``);
2. nothing changed: the same command again (every study fresh, none written);
3. one new record: the held-back record (the newest of ``runs/causes``) put back, so
   only the studies that list its folder are written;
4. one study alone, warm: each study by itself (``outputs=[study] only_stale=false``).

Writes ``benchmarks/results/figures_timings.md`` (``--host``: ``.<host>.md``).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import REPOSITORY, Recorder, head_checkout

HELD_BACK_FROM = "causes"  # the experiment whose newest record is held back, then added
WRITTEN = re.compile(r"(\w+): \d+ files in [\d.]+ s")  # the registry's line per study written


def make_figures(
    checkout: Path, cache: Path, out: Path, *overrides: str
) -> tuple[float, list[str]]:
    """One ``make_figures.py`` process in ``checkout``: (wall seconds, the studies it wrote)."""
    env = {**os.environ, "NEUROARM_CACHE": str(cache), "PYTHONPATH": str(checkout / "src")}
    command = [sys.executable, "analysis/make_figures.py", "results_root=runs",
               f"out_dir={out}", *overrides]  # fmt: skip
    started = time.perf_counter()
    done = subprocess.run(command, cwd=checkout, env=env, capture_output=True, text=True)
    seconds = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr[-2000:]}")
    return seconds, WRITTEN.findall(done.stdout + done.stderr)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--outputs", nargs="*", help="these studies only (default: every one)")
    parser.add_argument("--host", help="write figures_timings.<host>.md")
    args = parser.parse_args()
    sys.path.insert(0, str(REPOSITORY / "src"))
    from neuroarm.studies.registry import STUDIES

    studies = args.outputs or list(STUDIES)
    chosen = [f"outputs=[{','.join(studies)}]"] if args.outputs else []
    command = "python benchmarks/figures_timings.py " + " ".join(sys.argv[1:])
    recorder = Recorder("figures_timings", command.strip())
    with head_checkout("neuroarm-timings-") as (work, checkout):
        cache, out = work / "cache", work / "figures"
        newest = sorted((checkout / "runs" / HELD_BACK_FROM).iterdir())[-1]
        held = work / newest.name
        shutil.move(newest, held)
        rows = ["| case | wall [s] | studies written |", "|---|---:|---|"]
        cases = [("cold: nothing cached, every study", []), ("nothing changed", [])]
        for case, extra in cases:
            seconds, written = make_figures(checkout, cache, out, *chosen, *extra)
            rows.append(f"| {case} | {seconds:.1f} | {len(written)} |")
        shutil.move(held, newest)
        seconds, written = make_figures(checkout, cache, out, *chosen)
        rows.append(f"| one new record (`runs/{HELD_BACK_FROM}/{newest.name}`) | {seconds:.1f} "
                    f"| {len(written)}: {', '.join(written)} |")  # fmt: skip
        alone = ["| study alone, warm | wall [s] |", "|---|---:|"]
        for study in studies:
            seconds, _ = make_figures(checkout, cache, out, f"outputs=[{study}]",
                                      "only_stale=false", "jobs=1")  # fmt: skip
            alone.append(f"| {study} | {seconds:.1f} |")
    recorder.add(
        "`make figures` as four processes in a checkout of this commit, from its committed "
        f"records ({'studies ' + ', '.join(studies) if args.outputs else 'every study'}), "
        "two studies at a time; each wall time includes the process's start (imports).\n\n"
        + "\n".join(rows)
    )
    recorder.add("Each study written by itself, warm (one process each, `only_stale=false`):\n\n"
                 + "\n".join(alone))  # fmt: skip
    recorder.write(args.host)
    return 0


if __name__ == "__main__":
    sys.exit(main())
