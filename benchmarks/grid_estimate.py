"""How long ``make reproduce`` takes here: predicted from the step time, measured after.

    python benchmarks/grid_estimate.py                        # best-fit reading, seed 0
    python benchmarks/grid_estimate.py --reading spec --seeds 0 1 2
    python benchmarks/grid_estimate.py --ms-per-step 0.18     # skip the measurement
    python benchmarks/grid_estimate.py --precision 32         # the step timed at 32 bits

The grid is the runs of ``make reproduce`` (the four experiments of the Makefile's
EXPERIMENTS with their sweeps), each config counted once (a config that two
experiments share is run once and reused, ``neuroarm.recording.reuse``). For each run:

    predicted [s] = tasks x steps per task x time per step + start-up

- *tasks*: training cycles x targets + test tasks, from the composed config;
- *steps per task*: the mean of a stored run of the same config (any experiment, under
  ``--roots``), else the mean over all stored paper-scale runs (said so in its row);
- *time per step* [ms]: the closed loop's median step at each network size, measured
  here as a run steps it (``benchmarks/step_time.py``'s reach; ``--ms-per-step``
  instead skips it);
- *start-up*: the network build and the calibration of the stored runs (their mean).

Precision: ``--precision 32`` composes the grid at 32 bits (``adaptation.precision=32``,
its own run directories) and times the step at 32 bits; steps per task come from a
stored 32-bit run of the config, else from its 64-bit twin (the two precisions reach
alike: ``paper_figures/precision.md``).

Where a grid run is stored and finished under ``--results-root``, its measured wall time
stands beside the prediction (``reused`` where make reproduce linked a twin instead of
running it), and the last line gives the grid's measured span: the first run's start to
the last run's finish (``started_at`` / ``finished_at`` of metadata.json), which with
``hydra/launcher=joblib`` is less than the runs' summed wall time. Timed end to end: run
``make reproduce RESULTS=<an empty directory>`` on an idle machine, then this script
with ``--results-root`` that directory and ``--name grid_e2e`` (``grid_e2e_32`` with
``--precision 32``): ``benchmarks/targets.py`` judges the grid's time by that span.
Each measured row gives the record's own time per step and the CPU it was made on: a
grid made across machines or beside other work says so there. The table is written to
``benchmarks/results/<--name>.md`` (default ``grid_time``; ``--host`` for another
machine). Run it on an otherwise idle machine (the prediction's step time is measured
here).
"""

import argparse
import statistics
import sys
from datetime import datetime
from pathlib import Path

from hydra import compose, initialize_config_dir
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import DictConfig, OmegaConf

import neuroarm.config.schema  # noqa: F401  (registers the schemas)
from neuroarm.config.digest import outcome_digest
from neuroarm.config.validation import training_cycles
from neuroarm.recording.build import run_dir_of
from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import FINAL_STATUSES, load_tasks, read_metadata
from neuroarm.recording.reuse import stored_outcome
from neuroarm.sweep import sweep_points

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

ROOT = Path(__file__).resolve().parents[1]
CONF_DIR = str(ROOT / "conf")
EXPERIMENTS = (
    "fig2_ensemble_size",
    "fig3_learning_rate",
    "fig4_target_count",
    "fig5_training_variants",
)


def grid(reading: str, seeds: list[int], results_root: str, precision: int) -> list:
    """Every config of the grid once, in the order make reproduce runs them."""
    configs, seen = [], set()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        for experiment in EXPERIMENTS:
            base = [
                f"+experiment={experiment}",
                f"reading={reading}",
                f"results_root={results_root}",
                f"adaptation.precision={precision}",
            ]
            params = compose(
                "config", overrides=base, return_hydra_config=True
            ).hydra.sweeper.params
            sweep = [f"{k}={v}" for k, v in params.items()] + ["seed=" + ",".join(map(str, seeds))]
            for point in sweep_points(OverridesParser.create().parse_overrides(sweep)):
                cfg = compose("config", overrides=[*base, *point])
                digest = outcome_digest(cfg)
                if digest not in seen:
                    seen.add(digest)
                    configs.append(cfg)
    return configs


def stored_runs(roots: list[Path]) -> dict[str, dict]:
    """outcome digest -> mean steps per task, wall and start-up of stored finished runs."""
    stored = {}
    for root in roots:
        runs = find_runs(root)
        for run_dir in [] if runs.empty else runs.run_dir:
            metadata = read_metadata(run_dir)
            if metadata.get("status") not in FINAL_STATUSES or metadata.get("reused_from"):
                continue
            try:
                digest = stored_outcome(run_dir, metadata)
                steps = float(load_tasks(run_dir).steps.mean())
            except (OSError, ValueError):
                continue
            startup = metadata.get("network_build_s", 0.0) + (
                metadata.get("calibration") or {}
            ).get("wall_s", 0.0)
            stored[digest] = {
                "steps": steps,
                "wall_s": metadata.get("wall_s"),
                "startup_s": startup,
                "profile": metadata.get("profile"),
            }
    return stored


def at_64_bits(cfg: DictConfig) -> DictConfig:
    """``cfg`` with ``adaptation.precision=64``: its 64-bit twin."""
    twin = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    twin.adaptation.precision = 64
    return twin


def ms_per_step(sizes: set[tuple[int, int]], args) -> dict[tuple[int, int], float]:
    """The closed loop's median step [ms] per (ensembles, neurons), measured here as a
    run steps it (``step_time.closed_loop_times``: the fused reach, adaptive threads)."""
    if args.ms_per_step is not None:
        return dict.fromkeys(sizes, args.ms_per_step)
    from step_time import closed_loop_times

    timing = argparse.Namespace(warmup=300, steps=2000, repeats=5)
    measured = {}
    for n_ensembles, n_neurons in sorted(sizes):
        size = f"{n_ensembles}x{n_neurons}"
        step_ms = closed_loop_times(size, timing, args.precision, ("fused",))["fused"]
        measured[(n_ensembles, n_neurons)] = step_ms
        print(f"closed loop {size}: {step_ms:.3f} ms/step", flush=True)
    return measured


def record_machine(metadata: dict) -> str:
    """The CPU the record's first segment ran on (records before it named none)."""
    segments = metadata.get("segments") or [{}]
    return (segments[0].get("machine") or {}).get("cpu", "not recorded")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reading", default="best_fit", help="as make reproduce READING=")
    parser.add_argument("--seeds", nargs="+", type=int, default=[0])
    parser.add_argument("--results-root", default="results", help="where make reproduce writes")
    parser.add_argument("--roots", nargs="+", default=["results", "runs"], help="stored runs")
    parser.add_argument("--ms-per-step", type=float, default=None)
    parser.add_argument("--precision", type=int, default=64, choices=[64, 32])
    parser.add_argument("--name", default="grid_time", help="results file name")
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder(args.name, "python benchmarks/grid_estimate.py " + " ".join(sys.argv[1:]))
    configs = grid(args.reading, args.seeds, args.results_root, args.precision)
    stored = stored_runs([Path(r) for r in args.roots])
    paper = [s for s in stored.values() if s["profile"] == "paper"]
    fallback = statistics.mean(s["steps"] for s in paper) if paper else 2000.0
    startup = statistics.mean(s["startup_s"] for s in paper) if paper else 10.0
    speed = ms_per_step({(c.adaptation.n_ensembles, c.n_neurons) for c in configs}, args)
    lines = [
        f"### The grid of make reproduce, reading {args.reading}, seeds {args.seeds}, "
        f"{args.precision} bits: predicted from the step time measured here, beside the "
        f"records under {args.results_root}",
        "",
        "| run | tasks | steps per task | predicted [min] | measured [min] "
        "| measured ms per step | made on |",
        "|---|---|---|---|---|---|---|",
    ]
    total_predicted, total_measured, n_reused = 0.0, 0.0, 0
    started, finished = [], []
    for cfg in configs:
        tasks = training_cycles(cfg) * cfg.n_targets + cfg.task.n_test_tasks
        known = stored.get(outcome_digest(cfg)) or stored.get(outcome_digest(at_64_bits(cfg)))
        steps = known["steps"] if known else fallback
        source = f"{steps:.0f}" if known else f"{steps:.0f} (assumed: mean of stored runs)"
        ms = speed[(cfg.adaptation.n_ensembles, cfg.n_neurons)]
        predicted = tasks * steps * ms / 1000 + startup
        total_predicted += predicted
        run_dir = run_dir_of(cfg)
        measured, step_ms, machine = "", "", ""
        metadata = read_metadata(run_dir) if (run_dir / "metadata.json").exists() else {}
        if metadata.get("status") in FINAL_STATUSES:
            if metadata.get("reused_from"):
                measured = "reused"
                n_reused += 1
            elif metadata.get("wall_s"):
                measured = f"{metadata['wall_s'] / 60:.1f}"
                step_ms = f"{metadata['ms_per_step']:.3f}"
                machine = record_machine(metadata)
                total_measured += metadata["wall_s"]
                started.append(datetime.fromisoformat(metadata["started_at"]))
                finished.append(datetime.fromisoformat(metadata["finished_at"]))
        name = f"{cfg.experiment_name} {cfg.run_name.rsplit('_', 1)[0]}"
        lines.append(
            f"| {name} | {tasks} | {source} | {predicted / 60:.1f} | {measured} "
            f"| {step_ms} | {machine} |"
        )
    summary = (
        f"{len(configs)} runs (each config once): predicted {total_predicted / 3600:.2f} h "
        "serially here"
    )
    if started:
        span = (max(finished) - min(started)).total_seconds()
        summary += (
            f"; measured for the {len(started)} runs made: {total_measured / 3600:.2f} h summed, "
            f"{span / 3600:.2f} h ({span / 60:.1f} min) from the first start to the last finish"
        )
    if n_reused:  # each config is listed once, so these twins lie outside the grid
        summary += f"; {n_reused} reused a finished run of another experiment"
    lines += ["", summary + "."]
    recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
