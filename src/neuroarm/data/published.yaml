# Every number Supic & Stewart (ICONS 2022) publish, as data (docs/explanation/the-paper.md#experiments).
# Steps are simulation steps of 1 ms; a timeout counts as 2000.
# `where` says where in the paper the number stands.

table1:
  where: Table 1
  columns: [targets, mean_test, mean_train, test_ci, train_ci, p_value]
  rows:
    - {targets: 4, mean_test: 757.324, mean_train: 714.071, test_ci: [743.93, 770.68], train_ci: [671.5, 756.64], p_value: ">0.05"}
    - {targets: 5, mean_test: 1207.44, mean_train: 1390.44, test_ci: [1152.44, 1262.44], train_ci: [1367.86, 1413.02], p_value: "<0.05"}
    - {targets: 6, mean_test: 777.754, mean_train: 893.96, test_ci: [764.12, 791.15], train_ci: [854.61, 853.07], p_value: "<0.05",
       flag: "training CI printed as 854.61-853.07: its upper bound is below the mean; kept as printed"}
    - {targets: 7, mean_test: 853.756, mean_train: 850.918, test_ci: [839.08, 868.74], train_ci: [818.59, 883.75], p_value: ">0.05"}
    - {targets: 8, mean_test: 753.157, mean_train: 760.505, test_ci: [740.15, 767.74], train_ci: [726.54, 794.69], p_value: ">0.05"}
    - {targets: 9, mean_test: 749.965, mean_train: 870.433, test_ci: [732.67, 767.19], train_ci: [839.79, 901.78], p_value: "<0.05"}

claims:
  - id: speedup_5_6_9
    where: text on Fig 4 / Table 1
    text: "with 5, 6 and 9 targets, tasks complete ~15% faster in test than in training"
    experiment: fig4_target_count
    kind: approx_speedup
    conditions: {n_targets: [5, 6, 9]}
    value: 15.0
  - id: fewer_tasks_2500
    where: text on Fig 2
    text: "2500 neurons complete 10-15% fewer tasks than 5000"
    experiment: fig2_ensemble_size
    kind: completion_deficit
    conditions: {n_neurons: [2500, 5000]}
    range: [10.0, 15.0]
  - id: lr_1e-3_steps
    where: text on Fig 3
    text: "learning rate 1e-3: about 1400 steps per task"
    experiment: fig3_learning_rate
    kind: approx_mean
    conditions: {learning_rate: 1.0e-3}
    value: 1400.0
  - id: lr_1e-5_timeouts
    where: text on Fig 3
    text: "learning rate 1e-5: tasks not completed (histogram peak at 2000)"
    experiment: fig3_learning_rate
    kind: mostly_timeouts
    conditions: {learning_rate: 1.0e-5}
  - id: lr_5e-5_under_1000
    where: text on Fig 3
    text: "learning rate 5e-5: under 1000 steps per task"
    experiment: fig3_learning_rate
    kind: mean_below
    conditions: {learning_rate: 5.0e-5}
    value: 1000.0
  - id: fig5a_all_timeouts
    where: text on Fig 5 A
    text: "learning rate 0 throughout: every task at 2000"
    experiment: fig5_training_variants
    kind: all_timeouts
    conditions: {task_name: no_learning}
  - id: fig5b_test_timeouts
    where: text on Fig 5 B
    text: "learning rate 0 in test after training: every test task at 2000"
    experiment: fig5_training_variants
    kind: all_timeouts
    conditions: {task_name: frozen_test}
    phase: test
  - id: fig5d_train_mean
    where: text on Fig 5 D
    text: "training then test: bootstrap mean of training 560.63"
    experiment: fig5_training_variants
    kind: mean
    conditions: {task_name: paper}
    phase: train
    value: 560.63
  - id: fig5d_test_mean
    where: text on Fig 5 D
    text: "training then test: bootstrap mean of test 650.85"
    experiment: fig5_training_variants
    kind: mean
    conditions: {task_name: paper}
    phase: test
    value: 650.85
  - id: fig5d_p
    where: text on Fig 5 D
    text: "training vs test t-test p = 0.011"
    experiment: fig5_training_variants
    kind: p_below
    conditions: {task_name: paper}
    value: 0.011
  - id: fig5c_test_mean
    where: text on Fig 5 C
    text: "no training phase: test mean 559.529"
    experiment: fig5_training_variants
    kind: mean
    conditions: {task_name: test_only}
    phase: test
    value: 559.529

context:
  - where: text on Fig 2
    text: "the 10000-neuron run (180 training + 1000 test tasks) took 12 hours on the authors' machine"
    experiment: fig2_ensemble_size
    conditions: {n_neurons: 10000}
    hours: 12.0
