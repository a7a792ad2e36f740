"""Rerun one record of every experiment in runs/ and compare each with its rerun.

python analysis/verify_sample.py [runs] [--log runs/verifications.csv]

The sample is :func:`neuroarm.recording.verify.sample`'s (each experiment's complete,
non-reused record with the fewest steps). Each record is verified by its own
``analysis/verify.py`` process (which pins that record's OpenBLAS kernels before numpy
loads), one after another; each verdict line is printed as it comes, then how many of
each verdict. Exit status 0 when every rerun is the same or within tolerance, 1 when any
differs, 7 when none differs but some are not comparable (a crashed rerun's own status
before 7), 4 for an unreadable record, 2 for a runs folder that is not a folder.
"""

import argparse
import subprocess
import sys
from collections import Counter
from pathlib import Path

from neuroarm.cli import EXIT_DAMAGED_RECORD, EXIT_INVALID_CONFIG
from neuroarm.recording.records import DamagedRecord
from neuroarm.recording.verify import DIFFER, EXIT_STATUS, NOT_COMPARABLE, sample

VERIFY = Path(__file__).resolve().parent / "verify.py"


def overall_status(statuses: Counter[int]) -> int:
    """The sample's exit status from its processes': 4 if a record was unreadable, else 1
    if a rerun differed, else a crashed process's own status, else 7 if any was not
    comparable, else 0."""
    differ, not_comparable = EXIT_STATUS[DIFFER], EXIT_STATUS[NOT_COMPARABLE]
    for code in (EXIT_DAMAGED_RECORD, differ):
        if statuses[code]:
            return code
    crashed = sorted(c for c in statuses if statuses[c] and c not in (0, not_comparable))
    if crashed:
        return crashed[0]
    return not_comparable if statuses[not_comparable] else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=Path, nargs="?", default=Path("runs"))
    parser.add_argument("--log", type=Path, help="a CSV every verdict is added to")
    args = parser.parse_args()
    if not args.runs.is_dir():
        print(f"neuroarm: verify-sample: {args.runs} is not a folder of records", file=sys.stderr)
        return EXIT_INVALID_CONFIG
    try:
        records = sample(args.runs)
    except DamagedRecord as error:
        print(f"neuroarm: verify-sample: {error}", file=sys.stderr)
        return EXIT_DAMAGED_RECORD
    print(f"verify-sample: {len(records)} records, one per experiment of {args.runs}", flush=True)
    statuses: Counter[int] = Counter()
    for place, record in enumerate(records, 1):
        print(f"verify ({place} of {len(records)}): {record}", flush=True)
        log = ["--log", str(args.log)] if args.log else []
        statuses[subprocess.run([sys.executable, str(VERIFY), str(record), *log]).returncode] += 1
    print(
        "verify-sample: " + ", ".join(f"{n} exited {code}" for code, n in sorted(statuses.items()))
    )
    return overall_status(statuses)


if __name__ == "__main__":
    sys.exit(main())
