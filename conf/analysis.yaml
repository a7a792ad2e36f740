# The analysis stage: python analysis/make_figures.py (or make figures)
defaults:
  - _self_
  - override hydra/job_logging: stdout

results_root: results     # where reproduce/run.py wrote its runs
out_dir: paper_figures
n_resamples: 9999         # bootstrap resamples per CI
seed: 0                   # seeds the bootstrap
rolling_window: 20        # tasks in the learning curves' rolling mean
margin: 0.15              # equivalence margin of every verdict on a mean or an interval's centre
outputs: [paper, readings]   # paper: Figs 1-5, Table 1, comparison; readings: the study's report
replace_with_empty: false # true: write "not run yet" outputs over a stored report when no run is found

hydra:
  run:
    dir: ${out_dir}
  output_subdir: null
  job:
    chdir: false

# The readings study (issue 13); its rule is src/neuroarm/data/readings_rule.md.
readings:
  results_root: runs      # the committed run records of the study (small files only)
  fit: [fig5a_all_timeouts, fig5b_test_timeouts, fig5c_test_mean, fig5d_train_mean,
        fig5d_test_mean, fig5d_p, lr_1e-3_steps, lr_1e-5_timeouts, lr_5e-5_under_1000]
  # the hold-out (src/neuroarm/data/readings_holdout_rule.md): Table 1 and the speed-up at
  # these target counts, and Fig 2's 2500 against 5000 neurons; it never chooses
  holdout_targets: [5, 9]
