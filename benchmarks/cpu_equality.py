"""Where the last bits of a run differ between CPU kinds, emulated on one machine (by hand).

    python benchmarks/cpu_equality.py            # the first 100 tasks under each setting
    python benchmarks/cpu_equality.py --tasks 40 # fewer tasks (a quicker look)

A run's numbers can depend on the CPU through the code chosen for it at run time:

- numba compiles every kernel for the host CPU (``NUMBA_CPU_NAME``/``NUMBA_CPU_FEATURES``
  unset), so an AVX-512 machine runs other instructions than an AVX2 one;
- numpy dispatches its loops to the widest instruction set the CPU has
  (``NPY_DISABLE_CPU_FEATURES`` turns sets off);
- OpenBLAS, which numpy and scipy ship and which the compiled OSC's ``inv`` and ``@``
  call through scipy, picks its kernels by CPU (``OPENBLAS_CORETYPE`` forces a kind);
- MuJoCo is one compiled binary per version, with no dispatch of its own.

Each setting below runs the default config's first ``--tasks`` tasks (60 training tasks,
then test tasks) in a fresh process, with its own numba cache, and compares its task
table with the host's (every column but ``wall_s``,
:func:`neuroarm.recording.records.task_differences`). A setting that emulates another CPU
and changes a bit shows that the records of two such machines differ; a pinned setting
that gives the same table wherever it runs is what makes records equal across CPUs.
Beside it, the closed loop's step time under each setting
(:func:`neuroarm.benchmarking.closed_loop.closed_loop_ms`, 1000 steps x 5, median of
``--processes`` processes) gives what a setting costs. Writes
``benchmarks/results/cpu_equality.md``. Run it on an otherwise idle machine.

Across machines: each row gives its table's digest
(:func:`neuroarm.recording.table_digest.tasks_digest`), so the pinned row's digest in two
machines' files (``--host``) says whether two real CPU kinds computed the same tasks.
A setting that needs AVX-512 is not run on a CPU without it (its row says so): OpenBLAS
would run instructions the CPU does not have.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

from neuroarm.benchmarking.run_parts import last_line
from neuroarm.blas import cpu_flags
from neuroarm.recording.records import load_tasks
from neuroarm.recording.same_tasks import task_differences
from neuroarm.recording.table_digest import tasks_digest

# numpy's dispatched sets above x86-64-v3 (numpy 2's names): off, numpy runs the loops an
# AVX2 machine runs
NUMPY_V3 = "X86_V4 AVX512_ICL AVX512_SPR"
# every setting but the last leaves OpenBLAS its own choice unless it names the kernels
# (neuroarm.blas would otherwise pin them); the last is neuroarm's default
OWN = {"NEUROARM_BLAS_PIN": "0"}
SETTINGS = {
    "host (no setting)": OWN,
    "numba for haswell (AVX2)": OWN | {"NUMBA_CPU_NAME": "haswell"},
    "numba generic": OWN | {"NUMBA_CPU_NAME": "generic"},
    "numpy without AVX-512": OWN | {"NPY_DISABLE_CPU_FEATURES": NUMPY_V3},
    "OpenBLAS's Haswell kernels": {"OPENBLAS_CORETYPE": "Haswell"},
    "OpenBLAS's Zen kernels": {"OPENBLAS_CORETYPE": "Zen"},
    "OpenBLAS's Sapphire Rapids kernels": {"OPENBLAS_CORETYPE": "SapphireRapids"},
    "neuroarm's default (the pin)": {},
}
NEEDS_AVX512 = {"numpy without AVX-512", "OpenBLAS's Sapphire Rapids kernels"}
RUN = (
    "import sys\n"
    "from neuroarm.api import run\n"
    "print(run(*sys.argv[2:], results_root=sys.argv[1]))\n"
)
LOOP = (
    "import json, sys\n"
    "from neuroarm.benchmarking.closed_loop import closed_loop_ms\n"
    "print(json.dumps(closed_loop_ms(sys.argv[1:], 1000, 5, 300)))\n"
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", type=int, default=100, help="the default run's first tasks")
    parser.add_argument("--processes", type=int, default=3, help="closed-loop timings each")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder(
        "cpu_equality", "python benchmarks/cpu_equality.py " + " ".join(sys.argv[1:])
    )
    overrides = [f"task.n_test_tasks={args.tasks - 60}", "record.plots=false", "progress=off"]
    settings = SETTINGS
    if "avx512f" not in (cpu_flags() or set()):
        settings = {name: env for name, env in SETTINGS.items() if name not in NEEDS_AVX512}
    tables, times = {}, {}
    with tempfile.TemporaryDirectory() as scratch:
        for k, (name, env) in enumerate(settings.items()):
            env = {**env, "NUMBA_CACHE_DIR": f"{scratch}/numba{k}"}
            run_dir = last_line(RUN, [f"{scratch}/runs{k}", *overrides], env)
            tables[name] = load_tasks(Path(run_dir))
            loop = [float(last_line(LOOP, [], env)) for _ in range(args.processes)]
            times[name] = statistics.median(loop)
    host = next(iter(SETTINGS))
    lines = [
        f"### The default run's first {args.tasks} tasks under each setting",
        "",
        "| setting | environment | same task table as the host | first differing column "
        "| the same table as | table digest (first 16) | closed loop: ms per step "
        "| against the host |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k, (name, env) in enumerate(settings.items()):
        differences = task_differences(tables[host], tables[name])
        words = " ".join(f"`{key}={value}`" for key, value in env.items()) or "none"
        first = differences[0].split(" (")[0] if differences else "none"
        twin = next(
            other for other in list(settings)[: k + 1]
            if not task_differences(tables[other], tables[name])
        )  # fmt: skip
        lines.append(
            f"| {name} | {words} | {'yes' if not differences else 'no'} | {first} | "
            f"{twin if twin != name else '(itself)'} | `{tasks_digest(tables[name])[:16]}` | "
            f"{times[name]:.4f} | "
            f"{times[name] / times[host]:.3f}x |"
        )
    for name in [name for name in SETTINGS if name not in settings]:
        lines.append(f"| {name} | not run: this CPU has no AVX-512 | | | | | | |")
    recorder.add("\n".join(lines) + "\n")
    recorder.add(
        "Task tables: "
        + json.dumps({name: len(table) for name, table in tables.items()})
        + " tasks each.\n"
    )
    recorder.write(args.host)


if __name__ == "__main__":
    main()
