"""Time a real run part by part, beside the closed loop alone (by hand, never in CI).

    python benchmarks/real_run.py              # short runs cold and warm, the default run
    python benchmarks/real_run.py --no-default # only the short runs (a minute)
    python benchmarks/real_run.py --steps      # only where a step's time goes

Every run is a fresh process (:func:`neuroarm.benchmarking.run_parts.timed_process`)
writing into a scratch results root, so no committed record is reused. It measures:

- **Time to the first step**: a short run (the default network, 2 training cycles, 20
  test tasks) with numba's on-disk cache empty (``NUMBA_CACHE_DIR`` a new folder), then
  a second process on the same cache; each part before the first reach, and how many of
  neuroarm's compiled functions each process compiled (cache misses) or loaded (hits).
- **The default run part by part**, at 1 thread, at 2 threads and with the thread count
  chosen as it runs (``adaptation.threads=null``, the default), on the warm cache.
- **The gap**: each default run's ``ms_per_step`` against the closed loop alone at the
  same thread count (:func:`neuroarm.benchmarking.closed_loop.closed_loop_ms`, in its
  own process), and their ratio.
- **Where a step's time goes**, at 1 thread: the default run again with each per-step
  call timed (``per_step=True``) beside the closed loop's steps timed the same way
  (:func:`~neuroarm.benchmarking.closed_loop.closed_loop_parts`), in microseconds per
  step. Timing each call adds a few microseconds per step to both alike.

Writes ``benchmarks/results/real_run.md`` (``real_run_steps.md`` with ``--steps``). Run
it on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

from neuroarm.benchmarking.run_parts import last_line, timed_process, unaccounted

SHORT = ["task.train_cycles=2", "task.n_test_tasks=20", "record.plots=false", "progress=off"]
DEFAULT = ["record.plots=false", "progress=off"]
THREADS = {"1 thread": "1", "2 threads": "2", "chosen (default)": "null"}
BEFORE_FIRST_STEP = (
    *("start", "imports", "compose", "build", "calibration", "network build"),
    *("provenance", "record start", "lock check", "resume point", "compile"),
)
CLOSED_LOOP_PARTS = (
    "import json, sys\n"
    "from neuroarm.benchmarking.closed_loop import closed_loop_parts\n"
    "print(json.dumps(closed_loop_parts(sys.argv[1:], 1000, 5, 300)))\n"
)
CLOSED_LOOP = (
    "import json, sys\n"
    "from neuroarm.benchmarking.closed_loop import closed_loop_ms\n"
    "print(json.dumps(closed_loop_ms(sys.argv[1:], 1000, 5, 300)))\n"
)


def closed_loop_in_process(
    overrides: list[str], env: dict[str, str], code: str = CLOSED_LOOP
) -> float | dict[str, float]:
    """``code`` (:func:`closed_loop_ms` of ``overrides``) in a fresh process: its result."""
    return json.loads(last_line(code, overrides, env))


def first_step_table(cold: dict, warm: dict) -> str:
    lines = [
        "### Time to the first step [s]: a short run, numba's cache empty, then warm",
        "",
        "| part | cold cache | warm cache |",
        "|---|---|---|",
    ]
    for part in BEFORE_FIRST_STEP:
        lines.append(f"| {part} | {cold['parts'][part]:.3f} | {warm['parts'][part]:.3f} |")
    before = [sum(t["parts"][p] for p in BEFORE_FIRST_STEP) for t in (cold, warm)]
    lines.append(f"| **before the first step** | {before[0]:.3f} | {before[1]:.3f} |")
    for key in ("cache_misses", "cache_hits"):
        lines.append(f"| {key.replace('_', ' ')} | {cold['record'][key]} | {warm['record'][key]} |")
    return "\n".join(lines) + "\n"


def parts_table(timed: dict[str, dict]) -> str:
    names = list(timed)
    lines = [
        "### The default run part by part [s] (each part exclusive of the parts it calls)",
        "",
        "| part | " + " | ".join(names) + " |",
        "|---|" + "---|" * len(names),
    ]
    for part in next(iter(timed.values()))["parts"]:
        cells = " | ".join(f"{t['parts'][part]:.3f}" for t in timed.values())
        lines.append(f"| {part} | {cells} |")
    lines.append("| **whole** | " + " | ".join(f"{t['whole']:.3f}" for t in timed.values()) + " |")
    lines.append(
        "| unaccounted | "
        + " | ".join(f"{100 * unaccounted(t):.2f}%" for t in timed.values())
        + " |"
    )
    return "\n".join(lines) + "\n"


def gap_table(timed: dict[str, dict], loops: dict[str, float]) -> str:
    lines = [
        "### The gap: a real run's ms per step against the closed loop alone",
        "",
        "| threads | run: ms per step | steps | network steps at 1 / 2 threads "
        "| closed loop: ms per step | ratio |",
        "|---|---|---|---|---|---|",
    ]
    for name, t in timed.items():
        record = t["record"]
        at = record["network_steps_at_threads"] or {}
        lines.append(
            f"| {name} | {record['ms_per_step']:.4f} | {record['total_steps']} | "
            f"{at.get('1', 0)} / {at.get('2', 0)} | {loops[name]:.4f} | "
            f"{record['ms_per_step'] / loops[name]:.2f}x |"
        )
    return "\n".join(lines) + "\n"


def step_parts_table(run: dict, loop: dict[str, float]) -> str:
    """Microseconds per step of each per-step call, in a real run and in the loop alone."""
    steps = run["record"]["total_steps"]
    names = [*loop]
    lines = [
        "### Where a step's time goes at 1 thread [us per step] (each call timed)",
        "",
        "| part | real run | closed loop alone | difference |",
        "|---|---|---|---|",
    ]
    for name in names:
        ours = 1e6 * run["parts"].get(name, 0.0) / steps
        lines.append(f"| {name} | {ours:.2f} | {loop[name]:.2f} | {ours - loop[name]:+.2f} |")
    ours = sum(1e6 * run["parts"].get(name, 0.0) / steps for name in names)
    alone = sum(loop.values())
    lines.append(f"| **a step** | {ours:.2f} | {alone:.2f} | {ours - alone:+.2f} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-default", action="store_true", help="only the short runs")
    parser.add_argument("--steps", action="store_true", help="only where a step's time goes")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    name = "real_run_steps" if args.steps else "real_run"
    recorder = Recorder(name, "python benchmarks/real_run.py " + " ".join(sys.argv[1:]))
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as scratch:
        env = {"NUMBA_CACHE_DIR": cache}
        cold = timed_process(SHORT, Path(scratch) / "cold", env)  # also fills the cache
        if args.steps:
            overrides = [*DEFAULT, "adaptation.threads=1"]
            split = timed_process(overrides, Path(scratch) / "split", env, per_step=True)
            alone = closed_loop_in_process(overrides, env, CLOSED_LOOP_PARTS)
            recorder.add(step_parts_table(split, alone))
        else:
            warm = timed_process(SHORT, Path(scratch) / "warm", env)
            recorder.add(first_step_table(cold, warm))
        if not (args.no_default or args.steps):
            timed, loops = {}, {}
            for name, threads in THREADS.items():
                overrides = [*DEFAULT, f"adaptation.threads={threads}"]
                timed[name] = timed_process(overrides, Path(scratch) / threads, env)
                loops[name] = closed_loop_in_process(overrides, env)
            recorder.add(parts_table(timed))
            recorder.add(gap_table(timed, loops))
    recorder.write(args.host)


if __name__ == "__main__":
    main()
