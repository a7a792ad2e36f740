# The paper's claims and the comparison numbers each is judged on, as
# src/neuroarm/studies/paper/claims_rule.md fixes them (a test holds the two together).
# judged: the numbers its two verdicts are read from; shown: numbers it also has,
# shown and not judged; size: a claim of a direction and a size (holds, and larger).
- id: C1
  says: "Table 1: the mean test and training times per target count"
  judged: [table1_4_mean_test, table1_4_mean_train, table1_5_mean_test, table1_5_mean_train,
           table1_6_mean_test, table1_6_mean_train, table1_7_mean_test, table1_7_mean_train,
           table1_8_mean_test, table1_8_mean_train, table1_9_mean_test, table1_9_mean_train]
  shown: [table1_4_test_ci, table1_4_train_ci, table1_5_test_ci, table1_5_train_ci,
          table1_6_test_ci, table1_6_train_ci, table1_7_test_ci, table1_7_train_ci,
          table1_8_test_ci, table1_8_train_ci, table1_9_test_ci, table1_9_train_ci]
- id: C2
  says: '"with 5, 6 and 9 targets tasks complete ~15% faster in test than in training"'
  judged: [speedup_5_6_9_5, speedup_5_6_9_6, speedup_5_6_9_9]
  size: speedup
- id: C3
  says: "Table 1: the test and training times differ (p < 0.05) at 5, 6 and 9 targets, not (p > 0.05) at 4, 7 and 8"
  judged: [table1_4_p_value, table1_5_p_value, table1_6_p_value, table1_7_p_value,
           table1_8_p_value, table1_9_p_value]
- id: C4
  says: '"2500 neurons complete 10-15% fewer tasks than 5000"'
  judged: [fewer_tasks_2500]
  size: deficit
- id: C5
  says: "lr 1e-3: about 1400 steps per task"
  judged: [lr_1e-3_steps]
- id: C6
  says: "lr 1e-5: tasks not completed (the histogram peaks at 2000)"
  judged: [lr_1e-5_timeouts]
- id: C7
  says: "lr 5e-5: under 1000 steps"
  judged: [lr_5e-5_under_1000]
- id: C8
  says: "lr 0 throughout: every task at 2000 steps (Fig 5 A)"
  judged: [fig5a_all_timeouts]
- id: C9
  says: "lr 5e-5 in training, 0 in test: every test task at 2000 (Fig 5 B)"
  judged: [fig5b_test_timeouts]
- id: C10
  says: "Fig 5 D: training 560.63 and test 650.85 steps, t-test p = 0.011"
  judged: [fig5d_train_mean, fig5d_test_mean, fig5d_p]
- id: C11
  says: "Fig 5 C: with no training phase, 559.529 steps in test"
  judged: [fig5c_test_mean]
