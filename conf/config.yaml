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

# The keys the paper varies (the-paper.md#experiments).
n_neurons: 5000         # neurons per ensemble: the paper's "ensemble size"
learning_rate: 5.0e-5   # PES learning rate (phases may override: task.*_learning_rate)
n_targets: 3
seed: 0

profile: paper          # paper: the paper's scale; quick: the reduced grid of make reproduce-quick

# Where results go: <results_root>/<experiment_name>/<run_name>/ ; run_name ends in
# a digest of the run-defining config, so a changed setting never reuses a directory.
experiment_name: default
results_root: results
run_name: ${arm.name}_${load.name}_${task.name}_${adapter_label:}_t${n_targets}_s${seed}_${config_hash:}
force: false            # rerun even if a complete record of this config exists
reuse: true             # a finished run of the same config under another experiment is reused, not rerun
allow_huge: false       # true: start a run of more than runs.size.MAX_TASKS tasks (refused otherwise)
progress: auto          # auto: a bar in a terminal, one line per run otherwise | bar | off
record:
  trajectories:         # per-step trajectories (trajectories/) of these tasks per phase
    first: 2
    last: 2
  plots: true           # learning_curve.png and paths.png in the run directory
checkpoint:             # full simulation state in checkpoint.npz, so a killed run resumes
  every_tasks: 10       # and at every phase boundary
  resume: true          # false: a rerun of an unfinished run starts over
  allow_code_change: false  # true: resume under other code or package versions (each
                            # segment's code is recorded); false: such a resume is refused

# A task diverges when a joint speed exceeds max_joint_speed or a value turns
# non-finite (an early probe's lr 1e-3 runs did). It is recorded with the step it happened at.
divergence:
  max_joint_speed: 50.0 # rad/s (choice; the default run's stored reaches peak at 4 rad/s)
  on_divergence: stop   # stop: end the run, keeping every task | reset: arm back home, go on

guards:                 # change the dynamics, so all off by default
  torque_limits: false  # true: MuJoCo ctrlrange = ±arm.torque_limits
  training_signal_clip: null   # N m: clip each joint's training signal to ±this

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
