"""mkdocs hooks: the generated pages and the figures, from their one source.

- ``<!-- generated: configuration -->`` in a page is replaced by the configuration
  reference computed from the schema, the rules and conf/ (neuroarm.config.reference);
- paper_figures/*.png are added to the site under ``figures/`` (they are written by
  ``make figures`` and live outside docs/), so the results pages can show them.
"""

from __future__ import annotations

from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parents[1]
MARKER = "<!-- generated: configuration -->"


def on_files(files, config):
    for png in sorted((ROOT / "paper_figures").glob("*.png")):
        files.append(File.generated(config, f"figures/{png.name}", abs_src_path=str(png)))
    return files


def on_page_markdown(markdown, page, config, files):
    if MARKER in markdown:
        from neuroarm.config.reference import reference_markdown

        markdown = markdown.replace(MARKER, reference_markdown())
    return markdown
