# neuroarm: one run of the paper's protocol. Every group holds one concern;
# `+experiment=<figure>` layers a figure's settings and its sweep on top.
defaults:
  - neuroarm_schema
  - arm: jaco2
  - load: extra_gravity
  - controller: osc
  - adaptation: default
  - task: paper
  - geometry: null    # optional target region (conf/geometry/), over arm.targets
  - reading: best_fit # which reading of the paper's silent choices (conf/reading/); spec: the spec's own
  - _self_
  # the run writes its own run.log, config.yaml and metadata.json, only once it starts,
  # so a refused or no-op run rewrites nothing: Hydra logs to the terminal alone
  - override hydra/job_logging: stdout

# Every key below the groups is at its declared default: each is declared once, with its
# rule and meaning, beside the object that takes it (the top-level keys, n_neurons,
# learning_rate, n_targets, seed, ..., in neuroarm.config.schema);
# docs/reference/configuration.md lists them all. A run's folder name ends in a digest of
# the run-defining config, so a changed setting never reuses a folder:
run_name: ${arm.name}_${load.name}_${task.name}_${adapter_label:}_t${n_targets}_s${seed}_${config_hash:}

hydra:
  callbacks:
    check_sweep:          # check every run of a sweep before the first one starts
      _target_: neuroarm.sweep.CheckSweep
    ctrl_c_stops_runs:    # from here on Ctrl-C stops a run between tasks (before: exits at once)
      _target_: neuroarm.cli.CtrlCStopsRuns
    sweep_summary:        # the points a sweep skipped because another process held them
      _target_: neuroarm.cli.SweepSummary
  run:
    dir: ${results_root}/${experiment_name}/${run_name}
  sweep:
    dir: ${results_root}/${experiment_name}
    subdir: ${run_name}
  output_subdir: null    # no .hydra/: config.yaml and metadata.json (with the overrides) record the run
  job:
    chdir: false
