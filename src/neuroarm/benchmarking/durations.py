"""How long the README's steps take, read from the committed benchmark results.

Two files of ``benchmarks/results/`` (each from its script, on an idle machine):
``readme_durations.md`` times the suite, the smoke run and the small sweep;
``figures_timings.md`` times ``make figures`` cold, when nothing changed and after one new
record. :func:`block` says both in one sentence for the README's ``durations`` block;
none of its numbers is typed.
"""

from __future__ import annotations

from pathlib import Path

from neuroarm.benchmarking.result_tables import LOAD, Result, number, parse

READ = "readme_durations.md"
FIGURES = "figures_timings.md"
# (the row of readme_durations.md's table, the README's command), in the README's order
STEPS = (
    ("the suite", "python -m pytest"),
    ("the smoke run", "python reproduce/run.py +experiment=smoke"),
    ("the small sweep", "python reproduce/run.py -m +experiment=smoke n_neurons=100,200"),
)
# (start of a row of figures_timings.md's first table, as the README names it)
FIGURES_CASES = (("cold", "from a clean checkout"), ("nothing changed", "when nothing changed"),
                 ("one new record", "after one new record"))  # fmt: skip


def duration(seconds: float) -> str:
    """Seconds as a reader says them: ``45 s`` up to 90 s, then ``1.6 min``."""
    return f"{seconds:.0f} s" if seconds < 90 else f"{seconds / 60:.1f} min"


def machine(result: Result) -> str:
    """The CPU and its cores from a results file's header, and whether it was idle:
    ``AMD EPYC 9B14, 2 cores, idle``."""
    cpu, cores = (part.strip() for part in result.header["machine"].split(",")[:2])
    load = "idle" if result.header.get(LOAD, "").endswith("(idle)") else "a busy machine"
    return f"{cpu}, {cores}, {load}"


def _wall(rows: list[dict[str, str]], first_column: str, start: str) -> float:
    for row in rows:
        if row[first_column].startswith(start):
            return number(row["wall [s]"])
    raise KeyError(f"no row starting {start!r}")


def block(root: Path) -> str:
    """The README's durations: each step's wall time, with the machine and the commit it
    was measured on, or what to run while a results file is missing."""
    results = root / "benchmarks" / "results"
    missing = [name for name in (READ, FIGURES) if not (results / name).exists()]
    if missing:
        scripts = " and ".join(f"`python benchmarks/{name.removesuffix('.md')}.py`"
                               for name in missing)  # fmt: skip
        return f"Not measured yet: {scripts} on an idle machine measure it.\n"
    steps, figures = (parse((results / name).read_text()) for name in (READ, FIGURES))
    (steps_table,) = steps.tables.values()
    said = ", ".join(f"{name} {duration(_wall(steps_table, 'step', name))}"
                     for name, _ in STEPS)  # fmt: skip
    cases = figures.tables[next(iter(figures.tables))]
    made = ", ".join(f"{duration(_wall(cases, 'case', row))} {name}"
                     for row, name in FIGURES_CASES)  # fmt: skip
    return (
        f"On {machine(steps)} (commit {steps.header['commit']}): {said} "
        f"(`benchmarks/results/{READ}`). `make figures`' studies "
        f"(`analysis/make_figures.py`, before the run index and the blocks) take {made} "
        f"(on {machine(figures)}, commit {figures.header['commit']}; "
        f"`benchmarks/results/{FIGURES}`).\n"
    )
