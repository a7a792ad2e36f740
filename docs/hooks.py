"""mkdocs hooks: the generated pages and the figures, from their one source.

- ``<!-- generated: configuration -->`` in a page is replaced by the configuration
  reference computed from the schema, the rules and conf/ (neuroarm.config.reference),
  ``<!-- generated: analysis-configuration -->`` by that of conf/analysis.yaml
  (neuroarm.studies.common.analysis_reference);
- ``<!-- generated: benchmarks -->`` is replaced by every committed benchmark result,
  ``benchmarks/results/*.md`` (each names its machine, date, commit and load), so the
  speed tables are the measurements as written, never numbers typed into a page;
- paper_figures/*.png are added to the site under ``figures/`` (they are written by
  ``make figures`` and live outside docs/), so the results pages can show them.
"""

from __future__ import annotations

from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parents[1]
MARKER = "<!-- generated: configuration -->"
ANALYSIS_MARKER = "<!-- generated: analysis-configuration -->"
BENCHMARKS_MARKER = "<!-- generated: benchmarks -->"
BENCHMARK_TITLES = {
    "targets": "The speed targets against the measurements below",
    "roofline": "Roofline: this machine's limits and the network step against them",
    "kernel_passes": "The network step pass by pass, each against its share of the bound",
    "rare_pass": "The rare-neuron pass split: its gathering, its two functions and the rest",
    "step_time": "Step time: the network and the closed loop, nengo against fused",
    "loop_profile": "Where a closed-loop step's time goes (64 bits)",
    "loop_profile_32": "Where a closed-loop step's time goes (32 bits)",
    "busy_machine": "A run beside other work: thread policies alone, busy and shared",
    "busy_machine_long": "The same with longer runs (200 test tasks)",
    "lanes": "Runs per hour: two one-thread runs side by side, or one at a time",
    "grid_time": "A seed of the paper's grid end to end: predicted and measured",
    "grid_time_spec": "The same under the spec reading",
    "grid_time_32": "The best-fit grid at 32 bits",
    "grid_e2e": "A seed of the grid timed end to end (64 bits)",
    "grid_e2e_32": "A seed of the grid timed end to end (32 bits)",
}


def benchmarks_markdown(results: Path = ROOT / "benchmarks" / "results") -> str:
    """Every ``<name>.md`` and ``<name>.<host>.md`` in ``results`` under a heading.

    In BENCHMARK_TITLES' order (others after, sorted), each benchmark's file of the first
    machine before the files other machines wrote beside it (``--host``).
    """
    found = {path.stem: path for path in results.glob("*.md")}
    if not found:
        return "No benchmark result is committed yet (`benchmarks/results/` is empty).\n"
    rank = {name: index for index, name in enumerate(BENCHMARK_TITLES)}

    def order(stem: str) -> tuple[int, str, str]:
        name, _, host = stem.partition(".")
        return rank.get(name, len(rank)), name, host

    sections = []
    for stem in sorted(found, key=order):
        name, _, host = stem.partition(".")
        title = BENCHMARK_TITLES.get(name, f"`{name}`") + (f" (machine `{host}`)" if host else "")
        text = found[stem].read_text().replace("\n### ", "\n#### ")
        text = "#### " + text[4:] if text.startswith("### ") else text
        sections.append(f"### {title}\n\nFrom `benchmarks/results/{stem}.md`:\n\n{text}")
    return "\n".join(sections)


def on_files(files, config):
    for png in sorted((ROOT / "paper_figures").glob("*.png")):
        files.append(File.generated(config, f"figures/{png.name}", abs_src_path=str(png)))
    return files


def on_page_markdown(markdown, page, config, files):
    if MARKER in markdown:
        from neuroarm.config.reference import reference_markdown

        markdown = markdown.replace(MARKER, reference_markdown())
    if ANALYSIS_MARKER in markdown:
        from neuroarm.studies.common.analysis_reference import analysis_reference_markdown

        markdown = markdown.replace(ANALYSIS_MARKER, analysis_reference_markdown())
    if BENCHMARKS_MARKER in markdown:
        markdown = markdown.replace(BENCHMARKS_MARKER, benchmarks_markdown())
    return markdown
