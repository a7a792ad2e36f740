"""The README's durations block, read from hand-written results files."""

import pytest
from conftest import ROOT

from neuroarm.benchmarking import durations

HEADER = """- machine: AMD EPYC 9B14, 2 cores, L1d 64 KiB, L2 2 MiB, 24 GiB
- date: 2026-12-25 12:00 UTC
- commit: abc1234
- numba threads: 2
- other processes' CPU use while measuring: {load}
- command: `python benchmarks/x.py`
"""
STEPS_TABLE = """
The README's commands, each one process.

| step | command | wall [s] |
|---|---|---:|
| the suite | `python -m pytest` | 612.4 |
| the smoke run | `python reproduce/run.py +experiment=smoke` | 41.2 |
| the small sweep | `python reproduce/run.py -m +experiment=smoke n_neurons=100,200` | 89.6 |
"""
FIGURES_TABLE = """
`make figures` as four processes.

| case | wall [s] | studies written |
|---|---:|---|
| cold: nothing cached, every study | 301.0 | 20 |
| nothing changed | 12.3 | 0 |
| one new record (`runs/causes/x`) | 95.0 | 2: causes, paper |

Each study written by itself, warm:

| study alone, warm | wall [s] |
|---|---:|
| precision | 7.0 |
"""


def write(root, load="0.4% of 2 cores over 9.0 min (idle)", figures_load=None):
    results = root / "benchmarks" / "results"
    results.mkdir(parents=True)
    (results / durations.READ).write_text(HEADER.format(load=load) + STEPS_TABLE)
    figures = HEADER.format(load=figures_load or load)
    (results / durations.FIGURES).write_text(figures + FIGURES_TABLE)


@pytest.mark.parametrize(("seconds", "said"), [
    (0.4, "0 s"), (89.4, "89 s"), (90.0, "1.5 min"), (612.4, "10.2 min"),
])  # fmt: skip
def test_a_duration_in_seconds_up_to_90_then_minutes(seconds, said):
    assert durations.duration(seconds) == said


def test_the_block_says_each_step_with_its_machine(tmp_path):
    write(tmp_path, figures_load="9.0% of 2 cores over 9.0 min (a busy machine)")
    assert durations.block(tmp_path) == (
        "On AMD EPYC 9B14, 2 cores, idle (commit abc1234): the suite 10.2 min, the smoke "
        "run 41 s, the small sweep 90 s (`benchmarks/results/readme_durations.md`). "
        "`make figures`' studies (`analysis/make_figures.py`, before the run index and the "
        "blocks) take 5.0 min from a clean checkout, 12 s when nothing changed, "
        "1.6 min after one new record (on AMD EPYC 9B14, 2 cores, a busy machine, commit "
        "abc1234; `benchmarks/results/figures_timings.md`).\n"
    )


def test_a_missing_results_file_names_the_script_to_run(tmp_path):
    (tmp_path / "benchmarks" / "results").mkdir(parents=True)
    assert durations.block(tmp_path) == (
        "Not measured yet: `python benchmarks/readme_durations.py` and `python "
        "benchmarks/figures_timings.py` on an idle machine measure it.\n"
    )


def test_every_timed_command_is_the_readmes():
    readme = (ROOT / "README.md").read_text()
    for _, command in durations.STEPS:
        assert f"    {command}" in readme, command
