"""The analysis stage: runs per condition, statistics, verdicts, reports."""
