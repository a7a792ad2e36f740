"""The docs cannot rot: generated blocks are fresh, the worked example runs, the README
stays short and the configuration reference covers every key."""

import os
import re
import shutil
import subprocess
import sys

import pandas as pd
import pytest
from conftest import ROOT

from neuroarm.config.reference import reference_markdown
from neuroarm.config.validation import KEYED_RULES
from neuroarm.studies import blocks

EXAMPLE = ROOT / "docs" / "tutorials" / "worked-example.md"


@pytest.mark.parametrize("path", blocks.documents(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_generated_block_is_fresh(path):
    assert blocks.stale(path) == [], "run make figures (or analysis/update_blocks.py)"


def test_a_changed_source_makes_its_block_stale(tmp_path):
    """A copy of the tree whose comparison lost a reproduced number: the README's verdict
    block no longer matches until it is regenerated."""
    (tmp_path / "paper_figures").mkdir()
    (tmp_path / "conf").mkdir()  # which folder holds which reading: conf/analysis.yaml
    shutil.copy(ROOT / "conf" / "analysis.yaml", tmp_path / "conf" / "analysis.yaml")
    source = (ROOT / "paper_figures" / "comparison.csv").read_text()
    lines = source.splitlines()
    changed = [
        lines[0],
        *[line.replace(",reproduced,", ",not reproduced,", 1) for line in lines[1:]],
    ]
    (tmp_path / "paper_figures" / "comparison.csv").write_text("\n".join(changed) + "\n")
    readme = tmp_path / "README.md"
    readme.write_text(blocks.rendered("<!-- block: verdicts -->\n<!-- end block -->\n", ROOT))
    assert blocks.stale(readme, tmp_path) == ["verdicts"]
    readme.write_text(blocks.rendered(readme.read_text(), tmp_path))
    assert blocks.stale(readme, tmp_path) == []


def test_the_verdicts_block_counts_the_numbers_judged_on_one_seed(tmp_path):
    """Hand-worked: of five rows, two judged on one seed (empty seeds), one judged on
    three, one not run yet and one partial; neither of the last two is counted."""
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "analysis.yaml").write_text("paper_readings: [only]\n")
    (tmp_path / "paper_figures").mkdir()
    pd.DataFrame(
        {
            "verdict": ["reproduced", "not reproduced", "reproduced", "not run yet",
                        "partial: 300 of 1120 tasks (seed 0)"],
            "seeds": ["", "", "2/3 reproduced", "", ""],
        }
    ).to_csv(tmp_path / "paper_figures" / "comparison.csv", index=False)  # fmt: skip
    row = blocks.BLOCKS["verdicts"](tmp_path).splitlines()[2]
    assert row == "| `only` | 2 | 0 | 0 | 1 | 0 | 1 | 1 | 2 |"


def test_the_prediction_block_counts_inside_and_names_outside(tmp_path):
    """Hand-worked: of five rows, two inside and one outside an interval; a p class (k of
    n on the published side) and a row with too few seeds have none. The earlier map's
    reading is left out; a reading with no interval says so."""
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "analysis.yaml").write_text(
        "paper_readings: {one: gravity x4 / mid, two: gravity x4 / spec,\n"
        "                 one_tfww: gravity x4 / mid / map tfww}\n"
    )
    figures = tmp_path / "paper_figures"
    for folder in ("", "reading_two", "reading_one_tfww"):
        (figures / folder).mkdir(parents=True, exist_ok=True)
    pd.DataFrame(
        {
            "where": ["Table 1", "Table 1", "Fig 2", "Table 1", "Fig 3"],
            "quantity": ["mean test", "p", "deficit [%]", "mean train", "mean"],
            "published": ["750", "<0.05", "10-15", "870", "1400"],
            "prediction": ["plausible draw (700.0-800.0, n=10)", "9 of 10 on the published side",
                           "not a plausible draw (-6.0-4.6, n=10)",
                           "uninformative (6 seeds) (300.0-1900.0, n=6)", "n < 3"],
        }
    ).to_csv(figures / "comparison.csv", index=False)  # fmt: skip
    few_seeds = {"where": ["Fig 3"], "quantity": ["mean"], "published": ["1400"],
                 "prediction": ["n < 3"]}  # fmt: skip
    pd.DataFrame(few_seeds).to_csv(figures / "reading_two" / "comparison.csv", index=False)
    (figures / "reading_one_tfww" / "comparison.csv").write_text("not read\n")
    assert blocks.BLOCKS["prediction"](tmp_path).splitlines() == [
        "- `one`: of the 3 numbers with an interval (6-10 seeds), 1 a plausible draw, "
        "1 uninformative; not a plausible draw: Fig 2: deficit [%], published 10-15, "
        "interval -6.0-4.6, n=10.",
        "- `two`: no number has a prediction interval yet.",
    ]


def test_an_unknown_block_is_an_error():
    with pytest.raises(KeyError, match="unknown generated block 'nope'"):
        blocks.rendered("<!-- block: nope -->\n<!-- end block -->\n")


def test_the_readme_is_short_and_shows_a_result_early():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 200
    first_block = next(i for i, line in enumerate(lines) if line.startswith("<!-- block:"))
    assert first_block < 40, "the first result within the first screen after set-up"
    named = [line.removeprefix("<!-- block: ").removesuffix(" -->") for line in lines
             if line.startswith("<!-- block:")]  # fmt: skip
    assert named[:4] == ["durations", "default-run", "answer", "claims"], (
        "the main job's durations, then the answer"
    )


def test_the_worked_example_runs(tmp_path, monkeypatch):
    """Every Python block of the worked example, in order, in one namespace, from a
    folder that has the committed runs/ (a link) and writes its own results/."""
    (tmp_path / "runs").symlink_to(ROOT / "runs")
    (tmp_path / "results").mkdir()
    monkeypatch.chdir(tmp_path)
    code = re.findall(r"```python\n(.*?)```", EXAMPLE.read_text(), flags=re.S)
    assert len(code) == 4
    namespace: dict = {}
    for block in code:
        exec(compile(block, str(EXAMPLE), "exec"), namespace)
    assert (tmp_path / "results" / "learning_curve.png").exists()
    assert namespace["verdict"].verdict


def test_the_configuration_reference_names_every_checked_key():
    page = reference_markdown()
    missing = [key for key in KEYED_RULES if f"`{key}`" not in page]
    assert missing == []


def test_no_doc_points_outside_the_repository():
    for path in blocks.documents():
        assert "../shared" not in path.read_text(), path


def _hooks():
    """docs/hooks.py, the mkdocs hook module (not a package: loaded from its file)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("docs_hooks", ROOT / "docs" / "hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_speed_page_shows_each_committed_benchmark_as_written(tmp_path):
    """Every results file appears whole (its header and table rows), known ones first
    under their titles; none committed says so instead of showing an empty section."""
    hooks = _hooks()
    assert "No benchmark result is committed" in hooks.benchmarks_markdown(tmp_path)
    (tmp_path / "zeta.md").write_text("- machine: X\n\n### A table\n\n| a |\n|---|\n| 1.5 |\n")
    (tmp_path / "roofline.md").write_text("- machine: Y\n\n| b |\n|---|\n| 2.5 |\n")
    page = hooks.benchmarks_markdown(tmp_path)
    assert page.index(hooks.BENCHMARK_TITLES["roofline"]) < page.index("`zeta`")
    for line in ("- machine: X", "| 1.5 |", "- machine: Y", "| 2.5 |", "#### A table"):
        assert line in page
    assert "\n### A table" not in page  # its headings sit under the file's own


def test_another_machines_benchmark_file_sits_after_the_first_machines(tmp_path):
    hooks = _hooks()
    for stem in ("loop_profile.xeon", "step_time", "roofline.xeon", "roofline"):
        (tmp_path / f"{stem}.md").write_text(f"- machine: {stem}\n")
    page = hooks.benchmarks_markdown(tmp_path)
    # BENCHMARK_TITLES' order: roofline, step_time, loop_profile; each machine's own first
    expected = ["roofline", "roofline.xeon", "step_time", "loop_profile.xeon"]
    places = [page.index(f"From `benchmarks/results/{stem}.md`") for stem in expected]
    assert places == sorted(places)
    assert hooks.BENCHMARK_TITLES["roofline"] + " (machine `xeon`)" in page


def test_the_speed_page_has_the_benchmarks_marker():
    page = (ROOT / "docs" / "explanation" / "speed-and-reliability.md").read_text()
    assert _hooks().BENCHMARKS_MARKER in page


def test_the_variance_block_judges_complete_readings_and_counts_the_others(tmp_path):
    """Hand-worked: 10 network runs at 0, 2, 0, 2, ... (s2 = 10/9) and 10 target sets at
    0, 4, 0, 4, ... (s2 = 40/9): ratio 4, F(0.975; 9, 9) = 4.026, so [0.99, 16.10] holds
    1 (neither); training means 10, 13, ... (s2 = 2.5) and 10, 11, ... (s2 = 2.5/9):
    ratio 1/9, [0.03, 0.45] lies below 1 (the network). The paper's Table 1 test CIs have
    half-widths 13.375, 55.0, 13.515, 14.83, 13.795 and 17.26: mean 21.3 steps."""
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "analysis.yaml").write_text("paper_readings: {best: one, other: two}\n")
    rows = []
    for i in range(10):
        rows.append(("one", "network varies", i, 0, 2 * (i % 2), 10 + 3 * (i % 2)))
        rows.append(("one", "targets vary", 0, i, 4 * (i % 2), 10 + (i % 2)))
    rows += [("two", "network varies", i, 0, i, i) for i in range(3)]
    rows += [("two", "targets vary", 0, 0, 0, 0)]
    figures = tmp_path / "paper_figures"
    figures.mkdir()
    columns = ["reading", "design", "seed", "target_seed", "test_mean", "train_mean"]
    pd.DataFrame(rows, columns=columns).to_csv(figures / "variance.csv", index=False)
    assert blocks.BLOCKS["variance"](tmp_path).splitlines() == [
        "- `best` (network varies 10 of 10, targets vary 10 of 10): test mean: s2 targets / "
        "s2 network 4.00 [0.99, 16.10], targets' share 0.80, neither shown to dominate; one "
        "new draw's sd 2 steps, 0.1 x the paper's mean CI half-width (21.3 steps); training "
        "mean: s2 targets / s2 network 0.11 [0.03, 0.45], targets' share 0.10, the network "
        "dominates; one new draw's sd 2 steps, 0.1 x the paper's mean CI half-width (21.3 "
        "steps).",
        "- `other`: network varies 3 of 10, targets vary 1 of 10; judged once both designs "
        "are complete.",
    ]
    (figures / "variance.csv").write_text("")
    assert blocks.BLOCKS["variance"](tmp_path) == "Variance components: not run yet.\n"


def test_every_figure_make_figures_writes_is_shown_on_the_site():
    """Each PNG in paper_figures/ (its top level: the default reading's) is embedded by
    some docs page, as ../figures/<name>.png."""
    pages = "\n".join(p.read_text() for p in (ROOT / "docs").rglob("*.md"))
    shown = set(re.findall(r"\.\./figures/([a-z0-9_]+\.png)", pages))
    written = {p.name for p in (ROOT / "paper_figures").glob("*.png")}
    assert written - shown == set()


def test_the_learning_block_shows_the_reference_maps_readings_only(tmp_path):
    (tmp_path / "paper_figures").mkdir()
    cells = {"paper-style speed-up [%]": "1.0 [0, 2]", "matched speed-up [%]": "2.0 [1, 3]",
             "split: rest [%]": "3.0 [2, 4]"}  # fmt: skip
    pd.DataFrame(
        [{"experiment": "fig4_target_count", "reading": name, "runs": 3, **cells}
         for name in ("gravity x4 / mid", "gravity x4 / mid / scaling calibrate / map tfww")]
        + [{"experiment": "fig2_ensemble_size", "reading": "gravity x4 / spec", "runs": 3, **cells}]
    ).to_csv(tmp_path / "paper_figures" / "learning.csv", index=False)  # fmt: skip
    assert blocks.BLOCKS["learning"](tmp_path).splitlines()[2:] == [
        "| gravity x4 / mid | 3 | 1.0 [0, 2] | 2.0 [1, 3] | 3.0 [2, 4] |"
    ]


def test_the_configuration_page_has_both_references():
    page = (ROOT / "docs" / "reference" / "configuration.md").read_text()
    hooks = _hooks()
    assert hooks.MARKER in page and hooks.ANALYSIS_MARKER in page
    rendered = hooks.on_page_markdown(page, None, None, None)
    assert "| `readings.holdout_targets` | tuple[int, ...] | `[5, 9]` |" in rendered
    assert "| `margin` | float | `0.15` | a fraction in (0, 1) |" in rendered


# a path in backticks: two or more names joined by "/" (placeholders <...> and globs
# aside); a module: neuroarm.<name>...
DOC_PATH = re.compile(r"`([A-Za-z0-9_.\-]+(?:/[A-Za-z0-9_.\-]+)+/?)`")
DOC_MODULE = re.compile(r"`(neuroarm(?:\.[A-Za-z_][A-Za-z0-9_]*)+)`")
MADE_BY_RUNS = ("results/", "/tmp/")  # written by the commands the docs show, not committed


def _named_object_exists(dotted: str) -> bool:
    """Whether ``neuroarm.a.b.c`` names a module, or an attribute of the longest module
    prefix that imports."""
    import importlib

    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            found = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for name in parts[cut:]:
            if not hasattr(found, name):
                return False
            found = getattr(found, name)
        return True
    return False


def stale_names(pages) -> list[str]:
    """``page:line: name`` for every backticked path that is not in the checkout (from its
    root, src/, src/neuroarm/ or the page's folder) and every neuroarm name that does
    not import."""
    stale = []
    for page in pages:
        for number, line in enumerate(page.read_text().splitlines(), start=1):
            shown = page.relative_to(ROOT) if page.is_relative_to(ROOT) else page.name
            where = f"{shown}:{number}"
            for path in DOC_PATH.findall(line):
                if path.startswith(MADE_BY_RUNS):
                    continue
                places = (ROOT, ROOT / "src", ROOT / "src" / "neuroarm", page.parent)
                if not any((place / path).exists() for place in places):
                    stale.append(f"{where}: {path}")
            stale += [
                f"{where}: {n}" for n in DOC_MODULE.findall(line) if not _named_object_exists(n)
            ]
    return stale


def test_every_path_and_module_the_docs_name_exists():
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    assert stale_names(pages) == []


def test_a_moved_path_or_module_is_found(tmp_path):
    """By hand: a page naming a test file that moved and a module that does not exist."""
    page = tmp_path / "stale.md"
    page.write_text(
        "see `tests/adaptation/test_kernel_passes.py` and `neuroarm.recording.nowhere`, "
        "not `tests/benchmarking/test_kernel_passes.py` or `neuroarm.recording.listing.find_runs`\n"
    )
    assert stale_names([page]) == [
        "stale.md:1: tests/adaptation/test_kernel_passes.py",
        "stale.md:1: neuroarm.recording.nowhere",
    ]


def test_the_site_renders_the_notebook_and_leaves_the_hooks_out(tmp_path):
    """Built as CI builds it: the notebook tutorial is a page, not a raw JSON file, and
    docs/hooks.py is the build's code, not a file of the site."""
    site = tmp_path / "site"
    built = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT, capture_output=True, text=True, check=False, timeout=600,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )  # fmt: skip
    assert built.returncode == 0, built.stderr[-2000:]
    page = (site / "tutorials" / "first-record" / "index.html").read_text()
    assert "from neuroarm.api import run" in page.replace("&quot;", '"')
    assert not list(site.rglob("hooks.py"))
