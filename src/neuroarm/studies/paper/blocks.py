"""The README's and docs' generated blocks of the paper's comparison: the answer and the
claim table (from claims.md), the verdict counts and the default run
(:mod:`neuroarm.studies.blocks` lists every block; each computes its text from
paper_figures/, conf/ and the run records)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.blas import recorded_kernels
from neuroarm.config.compose import compose
from neuroarm.config.digest import outcome_digest
from neuroarm.recording.records import read_metadata
from neuroarm.recording.verify import AGREE, BEYOND, DIFFER, NOT_COMPARABLE, SAME, VERIFICATIONS
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.catalogue import INDEX_FILE
from neuroarm.studies.common.settings import reading_folders
from neuroarm.studies.paper import claims_page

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
    """The record of the default config's condition (``runs/index.csv``: the row of its
    outcome digest with an empty ``copy_of``): its wall and step time, the machine and
    BLAS setting it was made under, and the CPU kinds on which ``make verify``
    reproduced it (``runs/verifications.csv``)."""
    index = pd.read_csv(root / "runs" / INDEX_FILE, dtype=str, keep_default_na=False)
    condition = index[index.outcome == outcome_digest(compose())[:12]]
    chosen = condition[condition.copy_of == ""]
    if chosen.empty:
        return "No record of the default run yet.\n"
    row = chosen.iloc[0]
    name = f"{row.experiment}/{row.run_name}"
    record = root / "runs" / name
    meta = read_metadata(record)
    saturation = meta.get("input_saturation", {})
    clipped = (f", input clipped on {100 * saturation['input_clipped_fraction']:.1f}% of steps"
               if "input_clipped_fraction" in saturation else "")  # fmt: skip
    if clipped and "angle_clipped_fraction" in saturation:  # the rest clip a joint velocity
        clipped += f" (angles {100 * saturation['angle_clipped_fraction']:.1f}%)"
    threads = f"{meta['threads']} thread" + ("s" if meta["threads"] != 1 else "")
    pin = (
        " under the BLAS pin" if recorded_kernels(root / "runs" / name) else " before the BLAS pin"
    )
    return (
        f"{meta['n_tasks']} tasks in {meta['wall_s'] / 60:.1f} min "
        f"({meta['ms_per_step']:.3f} ms per step, {threads}{clipped}; `runs/{name}`, made "
        f"on {row.machine}{pin}; the {len(condition) - 1} other records of this condition "
        f"name it in `runs/index.csv`'s `copy_of`). {_verified(root, name)}\n"
    )


VERIFIED_AS = {SAME: "reproduced it exactly", AGREE: "agreed with it within tolerance",
               DIFFER: "differed from it", BEYOND: "differed from it beyond tolerance",
               NOT_COMPARABLE: "could not compare with it"}  # fmt: skip


def _verified(root: Path, name: str) -> str:
    """Where ``make verify`` reran the record ``name`` and what it found, by CPU kind."""
    log = root / "runs" / VERIFICATIONS
    rows = pd.read_csv(log, dtype=str, keep_default_na=False) if log.exists() else None
    if rows is None or not (rows.record == name).any():
        return "`make verify` has not yet rerun it on any CPU kind."
    found = []
    for verdict, group in rows[rows.record == name].groupby("verdict", sort=False):
        kinds = sorted({f"{r.cpu} ({r.isa_level})" for r in group.itertuples()})
        reruns = f"{len(group)} rerun" + ("s" if len(group) != 1 else "")
        found.append(f"{VERIFIED_AS[verdict]} on {', '.join(kinds)} ({reruns})")
    return (f"`make verify` {'; it '.join(found)}; on any other CPU kind it is not yet "
            "verified.")  # fmt: skip


CLAIMS_FILE = "claims.md"  # claims_page.markdown_text or waiting_markdown, in paper_figures/


def _claims_lines(root: Path) -> list[str]:
    return (root / "paper_figures" / CLAIMS_FILE).read_text().splitlines()


def answer(root: Path) -> str:
    """The README's answer to "did the paper reproduce?": the overall paragraph of
    ``claims.md`` (:func:`~neuroarm.studies.paper.claim_table.overall`), the first
    paragraph after the line that names the reading and the rule, with the ten-seed
    runs' progress line where claims.md has one; before the claims rule applies, that
    line itself, which says how many runs it waits for."""
    paragraphs = [line for line in _claims_lines(root)[1:] if line.strip()]
    said = paragraphs[0]
    if claims_page.NOT_APPLIED in said or len(paragraphs) < 2:
        return said + "\n"
    progress = [p for p in paragraphs[2:3] if p.startswith(claims_page.TEN_SEEDS_OPENING)]
    return "\n\n".join([paragraphs[1], *progress]) + "\n"


def claims(root: Path) -> str:
    """The claim table of ``claims.md``, as it stands there (none before the rule applies:
    then one line that says so)."""
    table = [line for line in _claims_lines(root) if line.startswith("|")]
    if not table:
        return "The claim table follows once the claims rule applies.\n"
    return "\n".join(table) + "\n"
