"""Rerun a committed record and compare the rerun with it (src/neuroarm/data/verify_rule.md).

python analysis/verify.py runs/<experiment>/<run> [--scratch DIR] [--log runs/verifications.csv]

Exact (every task column but wall_s) where the package versions and machine match the
record's; by the rule's tolerance otherwise. One line of verdict; exit status 0 (same, or
within tolerance), 1 (they differ), 7 (not comparable), 4 (the record cannot be read).
``--log`` adds the verdict, with this machine and code, to a CSV (``make verify`` adds it
to ``runs/verifications.csv``, from which the docs say where a record reproduces).
"""

import argparse
import sys
import tempfile
from pathlib import Path

from neuroarm.startup import interrupt_at_ctrl_c, leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

from neuroarm.blas import use_kernels_of

# the rerun runs the record's OpenBLAS kernels (verify_rule.md); OpenBLAS reads them when
# numpy first loads, which the imports below do
if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
    use_kernels_of(Path(sys.argv[1]))

from neuroarm.cli import EXIT_DAMAGED_RECORD
from neuroarm.recording import provenance
from neuroarm.recording.build import run_dir_of
from neuroarm.recording.records import DamagedRecord
from neuroarm.recording.runner import run
from neuroarm.recording.verify import (
    append_verification,
    compare,
    rerun_config,
    same_setting,
    stored_setting,
)

MACHINE_CHECK = Path(__file__).resolve().parents[1] / "paper_figures" / "machine_check.csv"


def main() -> int:
    interrupt_at_ctrl_c()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("record", type=Path)
    parser.add_argument(
        "--scratch", type=Path, help="where the rerun goes (default: a new temp dir)"
    )
    parser.add_argument("--log", type=Path, help="a CSV the verdict is added to")
    args = parser.parse_args()
    try:
        stored = stored_setting(args.record)
    except DamagedRecord as error:
        print(f"neuroarm: verify: {error}", file=sys.stderr)
        return EXIT_DAMAGED_RECORD
    scratch = args.scratch or Path(tempfile.mkdtemp(prefix="neuroarm-verify-"))
    cfg = rerun_config(args.record, scratch)
    run(cfg)
    now = {"versions": provenance.package_versions(), "machine": provenance.machine()}
    verdict = compare(args.record, run_dir_of(cfg), same_setting(stored, now), MACHINE_CHECK)
    print(verdict.line(args.record))
    if args.log is not None:
        append_verification(args.log, args.record.resolve(), run_dir_of(cfg), verdict)
    return verdict.exit_status


if __name__ == "__main__":
    sys.exit(main())
