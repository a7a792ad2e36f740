"""The README's and docs' generated blocks of the paper's comparison: the verdict counts
and the default run (:mod:`neuroarm.studies.common.blocks` lists every block; each
computes its text from paper_figures/, conf/ and the run records)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from neuroarm.config.compose import compose
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.settings import reading_folders

VERDICT_ORDER = (v.REPRODUCED, v.SEEDS_DISAGREE, v.DIRECTION, v.NOT_REPRODUCED, v.DIVERGED,
                 v.NOT_RUN)  # fmt: skip


def verdicts(root: Path) -> str:
    """Verdict counts of the 43 published numbers, per reading with a comparison, and
    how many of the judged numbers rest on one seed (a row without per-seed verdicts:
    ``comparison.csv``'s ``seeds`` is filled where a condition has several seeds)."""
    lines = ["| reading | " + " | ".join(VERDICT_ORDER) + " | partial or other | on one seed |",
             "|---" * (len(VERDICT_ORDER) + 3) + "|"]  # fmt: skip
    for key, folder in reading_folders(root).items():
        path = root / "paper_figures" / folder / "comparison.csv"
        if not path.exists():
            continue
        frame = pd.read_csv(path)
        verdicts = frame.verdict.fillna("")
        counts = verdicts.value_counts()
        other = int(len(verdicts) - counts.reindex(VERDICT_ORDER).fillna(0).sum())
        judged = ~verdicts.isin([v.NOT_RUN, ""]) & ~verdicts.str.startswith("partial")
        one_seed = int((judged & frame.seeds.fillna("").eq("")).sum())
        cells = [str(int(counts.get(verdict, 0))) for verdict in VERDICT_ORDER]
        lines.append(f"| `{key}` | " + " | ".join(cells) + f" | {other} | {one_seed} |")
    return "\n".join(lines) + "\n"


def default_run(root: Path) -> str:
    """Wall time and step time of the default config's committed record (Fig 2's 5000
    neurons at seed 0 is the default config), found by its digest."""
    cfg = compose("+experiment=fig2_ensemble_size", "n_neurons=5000", "seed=0")
    run_dir = root / "runs" / cfg.experiment_name / cfg.run_name
    if not (run_dir / "metadata.json").exists():
        return "No record of the default run yet.\n"
    meta = json.loads((run_dir / "metadata.json").read_text())
    if meta.get("status") != "complete":
        return f"No finished record of the default run yet (`{run_dir.relative_to(root)}`).\n"
    saturation = meta.get("input_saturation", {})
    clipped = (f", input clipped on {100 * saturation['input_clipped_fraction']:.1f}% of steps"
               if "input_clipped_fraction" in saturation else "")  # fmt: skip
    threads = f"{meta['threads']} thread" + ("s" if meta["threads"] != 1 else "")
    return (
        f"{meta['n_tasks']} tasks in {meta['wall_s'] / 60:.1f} min "
        f"({meta['ms_per_step']:.3f} ms per step, {threads}{clipped}; "
        f"`runs/fig2_ensemble_size/{run_dir.name}`).\n"
    )
