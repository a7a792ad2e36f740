"""The reaching task: targets, schedule, the closed loop, and the input-scaling fit."""
