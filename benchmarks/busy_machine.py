"""A run's step time alone, beside one busy process, and beside a second run (by hand).

    python benchmarks/busy_machine.py                 # 3 thread policies x 3 machines
    python benchmarks/busy_machine.py --repeats 5 --policies null 1
    python benchmarks/busy_machine.py --test-tasks 200 --name busy_machine_long   # longer runs

Each measurement is a real run (``reproduce/run.py``, the default reading and
conditions, 5 x 5000 neurons, 1 training cycle and ``--test-tasks`` test tasks, in a
temporary results root) in its own process; its time per step is the ``ms_per_step``
of its ``metadata.json`` (the reaches only, not the network's build). The machines:

- ``alone``: nothing else runs;
- ``busy``: beside one single-threaded busy loop (``python -c "while True: pass"``);
- ``second run``: beside a second run of the same policy (both are reported).

The thread policies are ``adaptation.threads`` values: ``null`` (all cores or 1,
chosen from the step times, ``neuroarm.adaptation.threads``), ``1``, ``2``. Reports
the median over ``--repeats`` of each cell and its ratio to ``threads=1`` alone, and
writes the table to ``benchmarks/results/busy_machine.md`` (``--name`` for another file,
``--host`` for another machine). A short run pays the thread chooser's first probes and
the compiled step's compilation over few steps (3 training tasks and 10 test tasks by
default); ``--test-tasks 200`` makes each run 203 tasks. Run it on an otherwise idle
machine: the busy process and the second run are its own, so the header's share of
other processes' CPU counts them (it names the machine busy by design).
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

ROOT = Path(__file__).resolve().parents[1]
MACHINES = ("alone", "busy", "second run")


def start_run(policy: str, results_root: Path, name: str, test_tasks: int) -> subprocess.Popen:
    command = [
        sys.executable, str(ROOT / "reproduce" / "run.py"), f"adaptation.threads={policy}",
        "task.train_cycles=1", f"task.n_test_tasks={test_tasks}", "record.plots=false",
        "progress=off", f"results_root={results_root}", f"run_name={name}",
    ]  # fmt: skip
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def ms_per_step(process: subprocess.Popen, run_dir: Path) -> float:
    _, stderr = process.communicate()
    if process.returncode != 0:
        raise RuntimeError(f"run failed: {stderr.strip()[-500:]}")
    return float(json.loads((run_dir / "metadata.json").read_text())["ms_per_step"])


def measure(policy: str, machine: str, test_tasks: int) -> list[float]:
    """ms per step of the run(s) of one cell."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        names = ["a", "b"] if machine == "second run" else ["a"]
        busy = None
        if machine == "busy":
            busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        try:
            runs = [start_run(policy, root, name, test_tasks) for name in names]
            return [ms_per_step(p, root / "default" / n) for p, n in zip(runs, names, strict=True)]
        finally:
            if busy is not None:
                busy.kill()
                busy.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policies", nargs="+", default=["null", "1", "2"])
    parser.add_argument("--machines", nargs="+", default=list(MACHINES), choices=MACHINES)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--test-tasks", type=int, default=10)
    parser.add_argument("--name", default="busy_machine", help="results file name")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder(args.name, "python benchmarks/busy_machine.py " + " ".join(sys.argv[1:]))
    results: dict[tuple[str, str], float] = {}
    for repeat in range(args.repeats):
        for machine in args.machines:
            for policy in args.policies:
                values = measure(policy, machine, args.test_tasks)
                results.setdefault((policy, machine), []).extend(values)
                print(f"repeat {repeat}: threads={policy}, {machine}: "
                      + ", ".join(f"{v:.3f}" for v in values) + " ms/step", flush=True)  # fmt: skip
    reference = statistics.median(results.get(("1", "alone"), [float("nan")]))
    lines = [
        f"### A run's time per step alone and beside other work: the default run, 1 training "
        f"cycle and {args.test_tasks} test tasks (ms per step, median of {args.repeats} "
        "runs per cell, ratio to threads=1 alone)",
        "",
        "| threads | " + " | ".join(args.machines) + " |",
        "|---|" + "---|" * len(args.machines),
    ]
    for policy in args.policies:
        cells = []
        for machine in args.machines:
            median = statistics.median(results[(policy, machine)])
            cells.append(f"{median:.3f} ({median / reference:.2f}x)")
        lines.append(f"| {policy} | " + " | ".join(cells) + " |")
    recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
