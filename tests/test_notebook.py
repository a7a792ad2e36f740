"""The notebook tutorial cannot rot: every cell runs, in order, in a fresh kernel."""

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "docs" / "tutorials" / "first-record.ipynb"


@pytest.mark.learning
def test_the_notebook_tutorial_runs_from_a_fresh_kernel(tmp_path):
    """Executed in a folder that holds the committed ``runs/`` as the repository's root
    does; its small experiment writes two records under ``results/notebook``."""
    (tmp_path / "runs").symlink_to(ROOT / "runs")
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(
        notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": tmp_path}}
    ).execute()
    errors = [o for c in notebook.cells for o in c.get("outputs", []) if o.output_type == "error"]
    assert errors == []
    assert len(list((tmp_path / "results" / "notebook").glob("*/*/tasks.parquet"))) == 2
    last = notebook.cells[-2].outputs[0]["text"]
    assert last.startswith("same targets: True; tasks with the same steps: ")


def test_the_committed_notebook_holds_no_outputs():
    """Outputs are made by running it; a committed output would go stale unseen."""
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(notebook)
    code = [c for c in notebook.cells if c.cell_type == "code"]
    assert code and all(c.outputs == [] and c.execution_count is None for c in code)
