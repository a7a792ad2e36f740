"""Where ``make figures``' time goes, study by study (by hand, never in CI).

    python benchmarks/figures_profile.py                          # every study, warm cache
    python benchmarks/figures_profile.py --studies learning paper --cold
    python benchmarks/figures_profile.py --host zen5              # -> figures_profile.zen5.md
    python benchmarks/figures_profile.py --stats /tmp/prof        # also /tmp/prof/<study>.prof

Each study is written once, one after another in this process, into a temporary folder
from the committed records (``runs/``), under :mod:`cProfile`. ``--cold`` starts from an
empty parse cache (:mod:`neuroarm.recording.parsed_cache`, in a temporary folder), as a clean
checkout does; without it the cache is whatever this machine holds (run once first to
fill it). Per study, the table splits its time into what a reader asks (by the
functions' cumulative time, so a part that calls another counts for both):

- reading: the record readers of :mod:`neuroarm.recording` (configs, task tables, metadata,
  the folder listings) and the parse cache;
- per-record measures: :mod:`neuroarm.studies.common.transitions` (the transitions and
  matched pairs each run's frame is cut into);
- resampling: scipy's bootstrap and statsmodels' fits;
- drawing and writing: matplotlib's ``savefig``;

and the damage scan every build starts with. Writes
``benchmarks/results/figures_profile.md`` (``--host``: ``.<host>.md``).
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import REPOSITORY, Recorder

# part -> the functions (file suffix, function name) whose cumulative time it is
PARTS = {
    "reading": [("recording/record_configs.py", "read_config"),
                ("recording/records.py", "load_tasks"),
                ("recording/records.py", "read_metadata"),
                ("recording/listing.py", "record_dirs")],
    "per-record measures": [("common/transitions.py", "transitions"),
                            ("common/transitions.py", "matched_pairs")],
    "resampling": [("scipy/stats/_resampling.py", "bootstrap"),
                   ("statsmodels/base/model.py", "fit"),
                   ("statsmodels/regression/linear_model.py", "fit")],
    "drawing and writing": [("matplotlib/figure.py", "savefig")],
}  # fmt: skip


def part_seconds(stats: pstats.Stats) -> dict[str, float]:
    """Cumulative seconds per part, summed over its functions (none of which calls
    another of the same part)."""
    found = dict.fromkeys(PARTS, 0.0)
    for (filename, _, name), (_, _, _, cumulative, _) in stats.stats.items():
        for part, functions in PARTS.items():
            if any(filename.endswith(suffix) and name == fn for suffix, fn in functions):
                found[part] += cumulative
    return found


def profile_study(study: str, settings_overrides: list[str]) -> tuple[float, pstats.Stats]:
    """One study written under cProfile: (wall seconds, its profile)."""
    from hydra import compose, initialize_config_dir

    from neuroarm.studies.common.settings import AnalysisSettings
    from neuroarm.studies.registry import build

    with initialize_config_dir(config_dir=str(REPOSITORY / "conf"), version_base="1.3"):
        cfg = compose("analysis", overrides=settings_overrides)
    with tempfile.TemporaryDirectory() as out:
        cfg.out_dir, cfg.outputs, cfg.jobs = out, [study], 1
        settings = AnalysisSettings.from_config(cfg)
        profiler = cProfile.Profile()
        started = time.perf_counter()
        profiler.runcall(build, settings)
        seconds = time.perf_counter() - started
    return seconds, pstats.Stats(profiler)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--studies", nargs="*", help="these studies only (default: every one)")
    parser.add_argument("--cold", action="store_true", help="from an empty parse cache")
    parser.add_argument("--host", help="write figures_profile.<host>.md")
    parser.add_argument("--stats", type=Path, help="save each study's profile as <study>.prof here")
    args = parser.parse_args()
    os.chdir(REPOSITORY)
    cache = tempfile.mkdtemp(prefix="neuroarm-cache-") if args.cold else None
    if cache:
        os.environ["NEUROARM_CACHE"] = cache  # before the readers are imported
    from neuroarm.recording.damage import damaged_records
    from neuroarm.studies.registry import STUDIES

    studies = args.studies or list(STUDIES)
    command = "python benchmarks/figures_profile.py " + " ".join(sys.argv[1:])
    recorder = Recorder("figures_profile", command.strip())
    started = time.perf_counter()
    damaged_records(Path("runs"))
    scan = time.perf_counter() - started
    rows = [
        "| study | wall [s] | " + " | ".join(f"{part} [s]" for part in PARTS) + " |",
        "|---|---:|" + "---:|" * len(PARTS),
    ]
    total = scan
    for study in studies:
        seconds, stats = profile_study(study, ["results_root=runs"])
        if args.stats:
            args.stats.mkdir(parents=True, exist_ok=True)
            stats.dump_stats(args.stats / f"{study}.prof")
        total += seconds
        parts = part_seconds(stats)
        rows.append(f"| {study} | {seconds:.1f} | "
                    + " | ".join(f"{parts[p]:.1f}" for p in PARTS) + " |")  # fmt: skip
    recorder.add(
        f"Each study alone, under cProfile (which slows Python code), from the committed "
        f"records, {'cold: an empty parse cache' if cache else 'with the parse cache as it was'}"
        f". The damage scan that starts a build took {scan:.1f} s; in all {total:.1f} s.\n\n"
        + "\n".join(rows)
    )
    recorder.write(args.host)
    return 0


if __name__ == "__main__":
    sys.exit(main())
