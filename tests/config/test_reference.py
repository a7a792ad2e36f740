"""The generated configuration reference: which comment belongs to which key."""

from neuroarm.config.reference import file_comments
from neuroarm.studies.common.analysis_reference import analysis_reference_markdown

YAML = """\
alpha: 1          # the first
                  # and its next line
beta: 2           # the second

# a block comment about gamma, not beta's
gamma:
  delta: 3        # nested
  # a block comment at delta's depth, not delta's
  epsilon: 4      # last
"""


def test_a_comment_continues_only_deeper_than_its_key_and_up_to_a_blank(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(YAML)
    assert file_comments(path, "g") == {
        "g.alpha": "the first and its next line",
        "g.beta": "the second",
        "g.gamma.delta": "nested",
        "g.gamma.epsilon": "last",
    }


def test_the_analysis_reference_has_one_row_per_key_of_the_yaml():
    rows = [line for line in analysis_reference_markdown().splitlines()[2:] if line]
    keys = [row.split("|")[1].strip().strip("`") for row in rows]
    # conf/analysis.yaml's leaves, read off the file by hand (the groups opened)
    assert keys == [
        "results_root", "out_dir", "n_resamples", "seed", "rolling_window", "margin",
        "outputs", "replace_with_empty", "skip_damaged", "jobs", "only_stale", "paper_readings",
        "readings.results_root", "readings.fit", "readings.holdout_targets",
        "controllers.results_root", "energy.synaptic_op_pj", "energy.synaptic_update_pj",
        "energy.neuron_update_pj", "energy.mac_pj", "energy.operand_load_pj",
    ]  # fmt: skip
