# The analysis stage: python analysis/make_figures.py (or make figures)
defaults:
  - _self_
  - override hydra/job_logging: stdout

results_root: results     # where reproduce/run.py wrote its runs
out_dir: paper_figures
n_resamples: 9999         # bootstrap resamples per CI
seed: 0                   # seeds the bootstrap
rolling_window: 20        # tasks in the learning curves' rolling mean

hydra:
  run:
    dir: ${out_dir}
  output_subdir: null
  job:
    chdir: false
