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
