"""Which published numbers the readings study's hold-out judges
(``src/neuroarm/studies/readings/readings_holdout_rule.md``), by id: the paper's report
marks each number ``fit``, ``hold-out`` or neither, and the hold-out judges these."""

from __future__ import annotations


def holdout_ids(target_counts: tuple[int, ...]) -> set[str]:
    """The ids of the published numbers the hold-out judges at ``target_counts``: Table 1's five
    numbers and the speed-up at each count, and Fig 2's deficit."""
    table1 = ("mean_test", "mean_train", "test_ci", "train_ci", "p_value")
    ids = {f"table1_{n}_{key}" for n in target_counts for key in table1}
    return ids | {f"speedup_5_6_9_{n}" for n in target_counts} | {"fewer_tasks_2500"}
