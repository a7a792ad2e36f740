# The analysis stage: python analysis/make_figures.py (or make figures)
defaults:
  - analysis_schema   # the types (neuroarm.studies.common.settings.AnalysisSettings)
  - _self_
  - override hydra/job_logging: stdout

results_root: results     # where reproduce/run.py wrote its runs
out_dir: paper_figures    # where the figures, tables and reports are written
n_resamples: 9999         # bootstrap resamples per CI
seed: 0                   # seeds the bootstrap
rolling_window: 20        # tasks in the learning curves' rolling mean
margin: 0.15              # equivalence margin of every verdict on a mean or an interval's centre
outputs: [paper, readings, controllers, precision, learning, input_map, input_scaling, variance, default_reading, pretraining, target_sets, distance, pes_scaling, causes]   # paper: Figs 1-5,
                          # Table 1, comparison; readings: the study's report; controllers:
                          # PD / integral / SNN; precision: 32 bits against 64; learning:
                          # transient, geometry and the rest (learning.md); input_map:
                          # sct against tfww by the input-map rule (input_map.md);
                          # input_scaling: joint_range against calibrate by its rule;
                          # variance: targets against network (variance.md); default_reading:
                          # the default reading decided on seeds 3-9 (default_reading.md); pretraining:
                          # the pre-training strategies (pretraining.md); target_sets: what
                          # makes a target set learn faster (target_sets.md); distance: the
                          # distance law of causes_rule.md (distance_law.md); pes_scaling:
                          # the PES-scaling side test (pes_scaling.md); causes: the
                          # causes study, H1-H5 (causes.md)
replace_with_empty: false # true: write "not run yet" outputs over a stored report when no run is found
skip_damaged: false       # true: leave damaged run records out (each logged); false: refuse, status 4
jobs: 2                   # studies written side by side, each in its own process (1: one after another; the same bytes)
only_stale: true          # true: write only the studies whose stored files are not what they would write now (their sources files tell); false: every study of outputs

# the readings the paper's outputs are made for, each by its name in the readings study;
# a run counts for the reading its stored config is under. The first writes
# paper_figures/ itself, each other paper_figures/reading_<key>/.
# A reading's name carries every factor where it differs from the default: the records
# of the calibrated, clipped input are "... / scaling calibrate", and those made before
# the input map was corrected to the reference's (sct) are also "... / map tfww".
paper_readings:           # reading key: its name (as above)
  best_fit: gravity x4 / mid
  spec: gravity x4 / spec
  best_fit_calibrate: gravity x4 / mid / scaling calibrate
  spec_calibrate: gravity x4 / spec / scaling calibrate
  best_fit_tfww: gravity x4 / mid / scaling calibrate / map tfww
  spec_tfww: gravity x4 / spec / scaling calibrate / map tfww

hydra:
  callbacks:
    ctrl_c_stops_runs:    # from here on Ctrl-C raises KeyboardInterrupt (before: exits at once)
      _target_: neuroarm.cli.CtrlCStopsRuns
  run:
    dir: ${out_dir}
  output_subdir: null
  job:
    chdir: false

# The readings study; its rule is src/neuroarm/studies/readings/readings_rule.md.
readings:
  results_root: runs      # the committed run records of the study (small files only)
  fit: [fig5a_all_timeouts, fig5b_test_timeouts, fig5c_test_mean, fig5d_train_mean,
        fig5d_test_mean, fig5d_p, lr_1e-3_steps, lr_1e-5_timeouts, lr_5e-5_under_1000]  # the claims its rule fits
  # the hold-out (src/neuroarm/studies/readings/readings_holdout_rule.md): Table 1 and the speed-up at
  # these target counts, and Fig 2's 2500 against 5000 neurons; it never chooses
  holdout_targets: [5, 9]  # Table 1's target counts in the hold-out

# The controller comparison: runs of +experiment=controllers under this root.
controllers:
  results_root: ${results_root}  # where the runs of +experiment=controllers are
# Energy per control step: an ESTIMATE from the activity counts (neuroarm/studies/controllers/energy.py).
# Every constant is a published per-operation energy [pJ]; change them here.
energy:
  # Intel Loihi (14 nm): Davies et al. 2018, "Loihi: A Neuromorphic Manycore Processor with
  # On-Chip Learning", IEEE Micro 38(1):82-99, Table 2 (pre-silicon values)
  synaptic_op_pj: 23.6      # "energy per synaptic spike op (min)": one spike into one decoded output
  synaptic_update_pj: 120.0 # "energy per synaptic update (pairwise STDP)": stands for one PES weight update
  neuron_update_pj: 81.0    # "energy per neuron update (active)": every LIF neuron, every step
  # a CPU-class core, 45 nm at 0.9 V: M. Horowitz, "Computing's energy problem (and what we
  # can do about it)", ISSCC 2014, pp. 10-14
  mac_pj: 4.6               # 32-bit float multiply 3.7 pJ + add 0.9 pJ
  operand_load_pj: 5.0      # one 32-bit operand from an 8 kB cache: half of its 10 pJ per 64-bit access
