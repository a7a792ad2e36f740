# The paper's protocol (the-paper.md#task): every key at its declared default
# (neuroarm.task.schedule.PARAMS and neuroarm.task.loop.REACH_PARAMS: 20 training cycles
# over the targets, 1000 test tasks, a 2000-step timeout, a 2 cm reach criterion);
# docs/reference/configuration.md.
defaults:
  - base_task
  - _self_
name: paper
