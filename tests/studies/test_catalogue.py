"""runs/index.csv lists every committed run record as it is (regenerated, it is the same)."""

import io
import json
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.api import compose
from neuroarm.studies.common.catalogue import INDEX_FILE, catalogue

RUNS = Path(__file__).resolve().parents[2] / "runs"


def as_text(csv: str) -> pd.DataFrame:
    return pd.read_csv(io.StringIO(csv), dtype=str, keep_default_na=False)


def test_the_run_index_is_fresh_and_lists_every_record():
    stored = as_text((RUNS / INDEX_FILE).read_text())
    finished = [
        p for p in RUNS.glob("*/*/metadata.json") if '"status": "running"' not in p.read_text()
    ]
    assert len(stored) == len(finished), "python analysis/run_index.py rewrites it"
    pd.testing.assert_frame_equal(stored, as_text(catalogue(RUNS).to_csv(index=False)))


def test_a_record_says_what_it_is(tmp_path):
    cfg = compose("adaptation=none", "seed=3", results_root=str(tmp_path))
    run_dir = tmp_path / "x" / "pd"
    run_dir.mkdir(parents=True)
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    (run_dir / "metadata.json").write_text('{"status": "complete", "n_tasks": 4}')
    row = catalogue(tmp_path).iloc[0]
    assert (row.experiment, row.input_scaling, row.seed, row.status) == ("x", "none", 3, "complete")
    assert row.machine == "machine unknown" and row.saturation == "unmeasured"


def test_two_kinds_of_cpu_under_one_name_are_told_apart(tmp_path):
    cfg = compose("adaptation=none", results_root=str(tmp_path))
    run_dir = tmp_path / "x" / "pd"
    run_dir.mkdir(parents=True)
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    segments = [
        {"machine": {"cpu": "AMD EPYC", "isa_level": "x86-64-v4"}},
        {"machine": {"cpu": "AMD EPYC", "isa_level": "x86-64-v3"}},
        {"machine": {"cpu": "AMD EPYC", "isa_level": "x86-64-v3"}},
    ]
    meta = {"status": "complete", "n_tasks": 4, "segments": segments}
    (run_dir / "metadata.json").write_text(json.dumps(meta))
    row = catalogue(tmp_path).iloc[0]
    assert row.machine == "AMD EPYC (x86-64-v4); AMD EPYC (x86-64-v3)"


def _record(root: Path, experiment: str, meta: dict, cfg) -> None:
    run_dir = root / experiment / "run"
    run_dir.mkdir(parents=True)
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    (run_dir / "metadata.json").write_text(json.dumps({"status": "complete", **meta}))


PINNED = {"segments": [{"machine": {"cpu": "c", "blas_kernels": ["libopenblas: Haswell"]}}]}


def test_one_record_of_a_condition_and_the_others_name_it(tmp_path):
    """Four records of one condition: a reused one, two computed before the pin, one
    computed under it (finished last). The pinned one is the record, whatever its
    order; a fifth record of another condition is its own."""
    cfg = compose("adaptation=none", results_root=str(tmp_path))
    _record(tmp_path, "a_unpinned_first", {"finished_at": "2026-01-01"}, cfg)
    _record(tmp_path, "b_unpinned", {"finished_at": "2026-01-02"}, cfg)
    _record(
        tmp_path, "c_reused", {"finished_at": "2025-01-01", "reused_from": "x/y", **PINNED}, cfg
    )
    _record(tmp_path, "d_pinned_last", {"finished_at": "2026-06-01", **PINNED}, cfg)
    _record(
        tmp_path, "e_other", {"finished_at": "2026-01-01"}, compose("adaptation=none", "seed=9")
    )
    index = catalogue(tmp_path).set_index("experiment")
    assert index.copy_of.to_dict() == {
        "a_unpinned_first": "d_pinned_last/run", "b_unpinned": "d_pinned_last/run",
        "c_reused": "d_pinned_last/run", "d_pinned_last": "", "e_other": "",
    }  # fmt: skip
    assert index.outcome.nunique() == 2


def test_without_a_pinned_record_the_first_computed_one_is_the_record(tmp_path):
    cfg = compose("adaptation=none", results_root=str(tmp_path))
    _record(tmp_path, "late", {"finished_at": "2026-01-02"}, cfg)
    _record(tmp_path, "early", {"finished_at": "2026-01-01"}, cfg)
    _record(tmp_path, "reused", {"finished_at": "2025-01-01", "reused_from": "early/run"}, cfg)
    index = catalogue(tmp_path).set_index("experiment")
    assert index.copy_of.to_dict() == {"early": "", "late": "early/run", "reused": "early/run"}
