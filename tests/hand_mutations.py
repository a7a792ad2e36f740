"""Issue 25's hand mutations, reapplied: each one-line bug of the issue's table is written
into a scratch copy of ``src/`` and the tests that bear on it run against that copy; a
mutation the tests do not fail on is a gap. Not part of the suite (minutes; ``make
mutation`` is its automatic counterpart): run it by hand after changing a rule,

    python tests/hand_mutations.py            # every mutation
    python tests/hand_mutations.py welch fmt  # those whose name contains a word

It prints one line per mutation (``caught`` or ``SURVIVED``, the seconds its tests took)
and exits 1 if any survived. The working tree is never touched: the copy is imported
through ``PYTHONPATH``, which comes before the editable install on ``sys.path``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VERDICT_TESTS = ("tests/studies/test_verdict_rules.py", "tests/studies/test_comparison_rows.py")
STATS_TESTS = ("tests/studies/test_paper.py", "tests/studies/test_verdict_rules.py")
READINGS_TESTS = ("tests/studies/test_readings.py",)
CONFIG_TESTS = ("tests/config/test_compose.py",)
FUSED_TESTS = ("tests/adaptation/test_fused.py",)


@dataclass(frozen=True)
class Mutation:
    """Replace ``old`` (which must occur exactly once) by ``new`` in ``path``."""

    name: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]


V, C, S, R = (
    f"src/neuroarm/studies/{m}.py"
    for m in ("common/verdicts", "paper/comparison", "common/stats", "readings/measure")
)
MUTATIONS = [
    Mutation("every-task-at-2000 threshold 0.99 -> 0.9", V,
             "elif fraction >= 0.99:", "elif fraction >= 0.9:", VERDICT_TESTS),
    Mutation("~15%-faster window 5 -> 10 points", V,
             "abs(s.value - value) <= 5.0", "abs(s.value - value) <= 10.0", VERDICT_TESTS),
    Mutation("under-N-steps judged on the mean, not the CI", V,
             "if estimate.high < value:", "if estimate.value < value:", VERDICT_TESTS),
    Mutation("equivalence margin 0.15 -> 0.10", V,
             "DEFAULT_MARGIN = 0.15", "DEFAULT_MARGIN = 0.10", VERDICT_TESTS),
    Mutation("seeds-disagree <= -> <", C,
             "2 * n_reproduced <= n_seeds", "2 * n_reproduced < n_seeds", VERDICT_TESTS),
    Mutation("p printed with one decimal (fmt_p)", V,
             'f"{p:.3g}"', 'f"{p:.1f}"', (*VERDICT_TESTS, "tests/studies/test_paper.py")),
    Mutation("welch: Student's t instead of Welch's", S,
             "test, equal_var=False)", "test, equal_var=True)", STATS_TESTS),
    Mutation("mean CI at 50%", S,
             "        np.mean,\n        confidence_level=CONFIDENCE,",
             "        np.mean,\n        confidence_level=0.5,", STATS_TESTS),
    Mutation("speed-up CI at 50%", S,
             "/ a.mean(axis=axis),\n        confidence_level=CONFIDENCE,",
             "/ a.mean(axis=axis),\n        confidence_level=0.5,", STATS_TESTS),
    Mutation("readings score counts direction only", R,
             "sum(verdict == v.REPRODUCED for verdict in verdicts)",
             "sum(verdict in (v.REPRODUCED, v.DIRECTION) for verdict in verdicts)", READINGS_TESTS),
    Mutation("readings: partial counted as measured", R,
             'verdict != v.NOT_RUN and not verdict.startswith("partial")',
             "verdict != v.NOT_RUN", READINGS_TESTS),
    Mutation("readings tie-break dropped", R,
             'rows.sort_values(["score", "tie-break"], ascending=[False, True], kind="stable")',
             'rows.sort_values(["score"], ascending=[False], kind="stable")', READINGS_TESTS),
    Mutation("readings tie-break without abs", R,
             "abs(math.log(ours / pub))", "math.log(ours / pub)", READINGS_TESTS),
    Mutation("fused subnormal flush at 1e-200", "src/neuroarm/adaptation/fused.py",
             "np.finfo(dtype).tiny, PRE_TINY", "1e-200, PRE_TINY", FUSED_TESTS),
    Mutation("total_steps restarts at 0 on resume", "src/neuroarm/recording/execute.py",
             "self.steps = resumed.total_steps if resumed else 0", "self.steps = 0",
             ("tests/recording/test_resume.py",)),
    Mutation("tau_input unchecked", "src/neuroarm/config/validation.py",
             '("tau_input", "tau_output", "tau_training")', '("tau_output", "tau_training")',
             CONFIG_TESTS),
    Mutation("tau_output unchecked", "src/neuroarm/config/validation.py",
             '("tau_input", "tau_output", "tau_training")', '("tau_input", "tau_training")',
             CONFIG_TESTS),
    Mutation("tau_training unchecked", "src/neuroarm/config/validation.py",
             '("tau_input", "tau_output", "tau_training")', '("tau_input", "tau_output")',
             CONFIG_TESTS),
    Mutation("integral gains accepted without adaptation=integral",
             "src/neuroarm/config/validation.py",
             "            gains is None,\n", "            True,\n", CONFIG_TESTS),
]  # fmt: skip


def run_tests(src: Path, tests: tuple[str, ...]) -> bool:
    """True if the tests pass with ``src`` (a copy of src/) imported as neuroarm."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    command = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
               "-m", "not reports", *tests]  # fmt: skip
    return subprocess.run(command, cwd=ROOT, env=env, capture_output=True).returncode == 0


def imported_from(src: Path) -> Path:
    """Where ``import neuroarm`` resolves with ``src`` on PYTHONPATH."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = subprocess.run([sys.executable, "-c", "import neuroarm; print(neuroarm.__file__)"],
                         env=env, capture_output=True, text=True, check=True)  # fmt: skip
    return Path(out.stdout.strip()).resolve()


def main(words: list[str]) -> int:
    chosen = [m for m in MUTATIONS if not words or any(w in m.name for w in words)]
    with tempfile.TemporaryDirectory() as scratch:
        src = Path(scratch) / "src"
        shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
        if not imported_from(src).is_relative_to(src.resolve()):
            print("the scratch copy is not what imports as neuroarm", file=sys.stderr)
            return 2
        every_test = tuple(sorted({t for m in chosen for t in m.tests}))
        if not run_tests(src, every_test):
            print("the tests fail without any mutation: fix them first", file=sys.stderr)
            return 2
        survived = 0
        for mutation in chosen:
            target = src / Path(mutation.path).relative_to("src")
            original = target.read_text()
            if original.count(mutation.old) != 1:
                print(f"{mutation.name}: its line is not in {mutation.path} exactly once")
                return 2
            target.write_text(original.replace(mutation.old, mutation.new))
            start = time.perf_counter()
            passed = run_tests(src, mutation.tests)
            target.write_text(original)
            survived += passed
            verdict = "SURVIVED" if passed else "caught"
            print(f"{verdict:8s} {time.perf_counter() - start:6.1f} s  {mutation.name}", flush=True)
    print(f"{len(chosen) - survived} of {len(chosen)} caught")
    return 1 if survived else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
