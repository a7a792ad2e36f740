arm:
  name: jaco2
  model: jaco2
  ee_body: EE
  home_keyframe: home
  adapted_joints:
  - 0
  - 1
  - 2
  - 3
  - 4
  torque_limits:
  - 30.5
  - 30.5
  - 30.5
  - 6.8
  - 6.8
  - 6.8
  targets:
    perturbed_joints:
    - 0
    - 1
    - 2
    - 3
    - 4
    perturbation: 0.4
    limit_margin: 0.2
    z_min: 0.25
    radius_min: 0.25
    min_separation: 0.1
    max_draws: 100000
    box_half_width: null
  input_scaling:
    mode: joint_range
    velocity_bounds:
    - 3.0
    - 4.0
    - 3.0
    - 2.0
    - 3.0
    range_margin: 0.1
    means: null
    variances: null
    calibration_cycles: 1
    calibration_load: run
    n_std: 2.0
    min_variance: 0.001
load:
  name: extra_gravity
  factor: 4.0
controller:
  kp: 200.0
  kv: null
  vmax: 0.5
  null_kd: 10.0
adaptation:
  name: network
  integral: null
  backend: fused
  precision: 64
  input_map: sct
  threads: null
  n_ensembles: 5
  radius: null
  intercepts:
    left: 0.35
    mode: 0.45
    right: 0.55
  tau_input: 0.012
  tau_output: 0.2
  tau_training: 0.012
  pes_pre_synapse: 0.005
  pes_reference_neurons: null
  tau_rc: 0.02
  tau_ref: 0.002
task:
  name: paper
  train_phase: true
  train_cycles: 20
  n_test_tasks: 1000
  max_steps: 2000
  threshold: 0.02
  dwell_steps: 0
  train_learning_rate: 5.0e-05
  test_learning_rate: 5.0e-05
  target_seed: null
  train_order: cyclic
  test_targets: null
n_neurons: 5000
learning_rate: 5.0e-05
n_targets: 3
seed: 9
profile: paper
experiment_name: fig5_training_variants
results_root: runs
run_name: jaco2_extra_gravity_paper_n5000x5_lr5e-05_t3_s9_a0876147
force: false
reuse: true
allow_huge: false
progress: 'off'
record:
  trajectories:
    first: 2
    last: 2
  plots: false
checkpoint:
  every_tasks: 10
  resume: true
  allow_code_change: false
divergence:
  max_joint_speed: 50.0
  on_divergence: stop
guards:
  torque_limits: false
  training_signal_clip: null
